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
// u_f is the velocity the collision would see without the particles: the node's pre-collision
// moments and external force as the stream-collide kernel itself pulls them (gas links
// reconstructed, solid links bounced back, gravity and node_force F/2 shift). The coupling is
// therefore applied inside the kernel, in the same sweep that computes those moments:
//   before_stream  finds the nodes of every particle, gives each covered cell a slot
//                  (Block::df_slot, df_pool) and writes there A = sum of w and B = sum of
//                  w u_p(r) over the particles covering it;
//   the kernel     computes u_f, adds the reaction -rho (A u_f - B) through the Guo term and
//                  stores rho and u_f in the slot;
//   after_stream   sums each particle's w rho (u_f - u_p) and torques from those moments.
// The collision then sees (u_f + u_p)/2 at a node of one particle, and the node's post-collision
// momentum is rho u_p (dead-beat for every mode). Using instead the previous step's velocity
// (one step lag) is unstable: a streaming mode that reverses momentum grows by ~-2 per step
// (measured: a fixed sphere blew up within 20 steps). Doing it in the kernel reads the node's
// PDFs once (a separate gather pass re-read 19 PDF rows per node from memory: 40 % of the
// coupled benchmark) and needs no copy of the kernel's link rules here.
//
// Storage: only the forced nodes hold data (a 4-byte slot index per cell, a 32-byte slot per
// node that the kernel overwrites with its moments, each particle's nodes as row spans of 8 bytes
// per row), not 64 bytes for every cell.
// Threads (OpenMP): row spans are found in parallel over particles; slots, A and B are written in
// parallel over disjoint slabs of cells, each cell's contributions added in particle order
// (overlapping particles included); loads are summed per particle by one thread in a fixed
// order (block, image, z, y, x). Results are bitwise independent of the thread count.
//
// Fluid slaved inside a particle (fluid.md 7). sum F_node alone is not the fluid's force on the
// particle: the interior fluid follows the particle, so its weight is carried by the fluid's own
// pressure (buoyancy never reaches the particle) and its inertia is added to the particle's.
// The interior-fluid balance of Uhlmann (2005) / Kempe & Froehlich (2012),
//     F_p = sum F_node + d/dt int_{V_p} rho u dV - rho0 V_p g,
// is provided in two parts the caller adds:
//   interior_loads()  sum over the nodes of w rho (u_p(r) - u_p^prev(r)): the momentum the slaved
//                     interior fluid had to be given this step (set_previous_motion()). Taken at
//                     the nodes of this step with the step's own u_p, it cancels the interior
//                     inertia inside sum F_node in the same step (no explicit lag, so stable for
//                     any density ratio, unlike the rigid-body form with du_p/dt of old steps);
//   immersion()       per-particle node sums from which buoyancy_load() gives -rho0 V_imm g with
//                     V_imm = V_p (sum w)/(nodes): exactly V_p when immersed, the fill-weighted
//                     immersed part at the surface (sum over ranks first).

// A named coupling (coupling.h): give it to the stepper after MovingSpheres when both are used
// (it changes cell types). loads() are those of the last completed step. Only interior nodes of
// each block contribute, so the caller sums loads() over processes.

#include "coupling.h"
#include "fluid.h"
#include "particles_types.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace lbfs {

struct DirectForcingOptions {
  bool weight_interface_by_fill = true;    // false: interface nodes weigh 1 like liquid
};

// Node sums of one particle on this process (sum over processes before buoyancy_load()).
struct SphereImmersion {
  double weight = 0.0;    // sum of node weights w (gas and solid nodes: 0)
  double nodes = 0.0;     // nodes inside the sphere, of any type
  Eigen::Vector3d weighted_r = Eigen::Vector3d::Zero();    // sum of w r (r: node position
                                                           // relative to the centre)
  Eigen::Vector3d r = Eigen::Vector3d::Zero();             // sum of r over all nodes inside
};

// First moment of one particle's node forces, S(a, b) = -sum_nodes r_a F_b (lattice units;
// r: node position relative to the centre, F: the node's force on the particle, the same
// sum F_node as loads().force, without interior_loads() or buoyancy). Its symmetric part is the
// hydrodynamic stresslet (compressive-positive: a uniform pressure p > 0 on a sphere of radius a
// gives S = +p (4/3) pi a^3 I), its antisymmetric part the torque: S(a, b) - S(b, a) =
// -eps_abc torque_c. Only interior nodes count: sum over processes like loads().
struct SphereStresslet {
  Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
};

// Archimedes' force and torque on a sphere of volume `volume` (lattice units), in a liquid of
// density rho0 under gravity g: -rho0 V (W/N) g, acting at the immersed part's centroid relative
// to the lattice sphere's own (so a fully immersed sphere gets exactly no torque).
SphereLoad buoyancy_load(const SphereImmersion &im, double volume, double rho0, const Eigen::Vector3d &g);

struct DirectForcingStats {
  long long nodes_liquid = 0, nodes_interface = 0, nodes_skipped = 0;
  long long particles_outside_liquid = 0;    // on this process (a particle split over ranks
                                             // may count on several: OR outside_liquid())
};

class DirectForcing : public Coupling {
 public:
  // Enables Block::df_slot / df_pool on the fluid. One DirectForcing per fluid: it owns them
  // (each call clears the slots of its previous call).
  explicit DirectForcing(Fluid &fluid, DirectForcingOptions options = {});

  void set_particles(const SphereState *p, std::size_t n);    // copied
  void set_particles(const std::vector<SphereState> &p) { set_particles(p.data(), p.size()); }
  // Velocities (v, omega) of the same particles at the previous step, in the same order; call
  // after set_particles() for interior_loads() (set_particles() forgets them: zero loads).
  void set_previous_motion(const SphereState *p, std::size_t n);
  void set_previous_motion(const std::vector<SphereState> &p) { set_previous_motion(p.data(), p.size()); }
  void before_stream(Fluid &fluid) override;
  void after_stream(Fluid &fluid) override;
  bool has_after_stream() const override { return true; }
  const char *name() const override { return "direct forcing"; }
  const char *reads() const override { return "particles, flags, fill (before); df_pool moments (after)"; }
  const char *writes() const override { return "df_slot, df_pool (before); loads, interior loads, immersion (after)"; }

  // Loads of the last step; throws if before_stream ran without its after_stream.
  const std::vector<SphereLoad> &loads() const;
  // Stresslets of the last step (SphereStresslet), from the same node forces as loads().
  const std::vector<SphereStresslet> &stresslets() const;
  // Interior-fluid momentum change of the last step (zero without set_previous_motion()).
  const std::vector<SphereLoad> &interior_loads() const { return interior_; }
  const std::vector<SphereImmersion> &immersion() const { return immersion_; }
  const std::vector<unsigned char> &outside_liquid() const { return outside_; }
  const DirectForcingStats &stats() const { return stats_; }
  // Bytes the direct forcing holds (capacities): Block::df_slot and df_pool of fluid's blocks,
  // and its own per-particle spans and shared-node lists.
  std::size_t bytes(const Fluid &fluid) const;

 private:
  // One image of a particle on one block: its centre, cell box, the pool slot of its first node
  // and where its row spans start (ParticleNodes::spans).
  struct ImageBox {
    double cen[3];
    int lo[3], hi[3];
    std::size_t first, rows;
  };
  // The nodes of one particle on one block, as row spans: nodes are those of the voxelisation
  // (|r|^2 < a^2, of any cell type), in visiting order (image, z, y, x); node j of the particle
  // owns pool slot first + j. cmin, cmax: the range of their cell indices.
  struct ParticleNodes {
    std::vector<ImageBox> boxes;
    std::vector<int> spans;    // per row of every box (z, then y): first and last x (last < first: none)
    std::size_t nodes = 0, cmin = 0, cmax = 0;
  };
  // A node whose moments or weight are not in its own slot the plain way: a node of a cell that
  // several particles cover (w: the node's weight, slot: the slot the kernel used for the cell).
  struct Shared {
    std::size_t node;
    double w;
    std::size_t slot;
  };
  // The weight w of a particle node in cell c of type ty: 1 in liquid, the fill level clamped to
  // [0, 1] in interface (1 without weight_interface_by_fill), 0 in gas and solid (not forced).
  // One rule for the slots (before the kernel) and the loads (after it: the kernel changes
  // neither type nor fill).
  double node_weight(const Block &b, std::size_t c, std::uint8_t ty) const
  {
    if (ty == kLiquid) return 1.0;
    if (ty != kInterface) return 0.0;
    return opt_.weight_interface_by_fill ? std::clamp(b.fill[c], 0.0, 1.0) : 1.0;
  }
  void span_particle(const Fluid &fluid, std::size_t k);
  void split_cells(std::size_t bi, std::size_t n, std::size_t nt);
  void fill_block(Block &b, std::size_t bi);
  void sum_loads(const Fluid &fluid, std::size_t k);
  template <bool Interior>
  void sum_loads_impl(const Fluid &fluid, std::size_t k);

  DirectForcingOptions opt_;
  std::vector<SphereState> parts_;
  std::vector<SphereLoad> loads_, interior_;
  std::vector<SphereStresslet> stresslets_;
  std::vector<SphereState> prev_;    // empty: no interior loads
  std::vector<SphereImmersion> immersion_;
  std::vector<unsigned char> outside_;
  // nodes_[bi * n + k]: this call's nodes of particle k on block bi; old_ the previous call's,
  // whose slots this call clears. Capacities are kept between calls.
  std::vector<ParticleNodes> nodes_, old_;
  // shared_[bi]: the shared nodes of block bi, by node slot; per-thread lists while filling.
  std::vector<std::vector<Shared>> shared_, shared_thread_;
  std::vector<std::vector<unsigned char>> outside_thread_;
  std::vector<std::size_t> split_;    // threads' cell ranges in fill_block (split_cells())
  std::vector<std::pair<std::size_t, std::size_t>> mids_;    // scratch of split_cells()
  std::size_t nblocks_ = 0;
  bool pending_ = false;    // before_stream done, after_stream not yet
  DirectForcingStats stats_;
};

}    // namespace lbfs
