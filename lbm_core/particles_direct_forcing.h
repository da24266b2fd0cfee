#pragma once
// Direct forcing (simplified immersed boundary) for many small suspended spheres (fluid.md 7,
// the seed paper's Appendix A): for every lattice node r inside particle p,
//     F_node = w(r) rho(r) (u_f(r) - u_p - omega_p x (r - R_p)),
// the particle receives sum F_node and sum (r - R_p) x F_node, the fluid receives -F_node through
// the per-node Guo force field (Block::node_force).
//
// Near the free surface (the paper requires all particle nodes to be liquid; we do not abort):
//   liquid node     w = 1;
//   interface node  w = fill level phi clamped to [0, 1] (the node holds phi of a cell of fluid);
//   gas or solid    skipped (w = 0): there is no fluid to push.
// Particles with at least one skipped or interface node are flagged (outside_liquid()) and
// counted in stats().particles_outside_liquid, so the caller can report them.
//
// u_f is the velocity the coming collision would see without the particle: the node's
// pre-collision moments, pulled from the neighbours' post-collision PDFs exactly as stream_collide
// will pull them (links from solid or gas approximated by bounce-back), plus the gravity F/2
// shift. The collision then sees (u_f + u_p)/2 and the node's post-collision momentum is
// rho u_p (dead-beat for every mode). Using instead the previous step's post-collision velocity
// (one step lag) is unstable: a streaming mode that reverses momentum grows by ~-2 per step
// (measured: a fixed sphere blew up within 20 steps).
//
// Threads (OpenMP): the nodes are gathered in parallel over particles, each particle's nodes
// summed by one thread in a fixed order, so loads() are bitwise the same for every thread
// count; the reaction is scattered in parallel over disjoint slabs of cells, each cell's
// contributions added in particle order (overlapping particles included), so node_force is
// bitwise independent of the thread count too.
//
// Use as StepHooks::before_stream (after MovingSpheres::before_stream when both are used).
// Only interior nodes of each block contribute, so the caller sums loads() over processes.

#include "fluid.h"
#include "particles_types.h"

#include <cstddef>
#include <vector>

namespace lbfs {

struct DirectForcingOptions {
  bool weight_interface_by_fill = true;    // false: interface nodes weigh 1 like liquid
  // true: this stage owns Block::node_force; each call removes its previous contribution from
  // the nodes it wrote and writes the new one. false: it only adds (the caller clears).
  bool owns_node_force = true;
};

struct DirectForcingStats {
  long long nodes_liquid = 0, nodes_interface = 0, nodes_skipped = 0;
  long long particles_outside_liquid = 0;    // on this process (a particle split over ranks
                                             // may count on several: OR outside_liquid())
};

class DirectForcing {
 public:
  // Enables Block::node_force on the fluid.
  explicit DirectForcing(Fluid &fluid, DirectForcingOptions options = {});

  void set_particles(const SphereState *p, std::size_t n);    // copied
  void set_particles(const std::vector<SphereState> &p) { set_particles(p.data(), p.size()); }
  void before_stream(Fluid &fluid);

  const std::vector<SphereLoad> &loads() const { return loads_; }
  const std::vector<unsigned char> &outside_liquid() const { return outside_; }
  const DirectForcingStats &stats() const { return stats_; }

 private:
  struct Entry {
    std::size_t cell;
    double f[3];    // force on the particle (the fluid gets minus this)
  };
  // The nodes of one particle on one block, in visiting order (image, z, y, x), and the range
  // of their cell indices (for the slab-parallel scatter).
  struct NodeList {
    std::vector<Entry> e;
    std::size_t cmin = 0, cmax = 0;
  };
  void gather_particle(Fluid &fluid, std::size_t k, DirectForcingStats &st);
  void scatter_block(Block &b, std::size_t bi);

  DirectForcingOptions opt_;
  std::vector<SphereState> parts_;
  std::vector<SphereLoad> loads_;
  std::vector<unsigned char> outside_;
  // lists_[bi * n + k]: this call's nodes of particle k on block bi; old_ the previous call's
  // (old_n_ particles), whose node forces this call removes. Capacities are kept between calls.
  std::vector<NodeList> lists_, old_;
  std::size_t old_n_ = 0, last_n_ = 0, nblocks_ = 0;
  DirectForcingStats stats_;
};

}    // namespace lbfs
