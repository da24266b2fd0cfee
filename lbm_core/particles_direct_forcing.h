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
  DirectForcingOptions opt_;
  std::vector<SphereState> parts_;
  std::vector<SphereLoad> loads_;
  std::vector<unsigned char> outside_;
  std::vector<std::vector<Entry>> entries_;    // per block
  std::vector<std::vector<std::size_t>> written_;    // per block: nodes written last call
  DirectForcingStats stats_;
};

}    // namespace lbfs
