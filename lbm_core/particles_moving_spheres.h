#pragma once
// Moving rigid spheres by moving bounce-back (Ladd 1994) with mass-conserving re-voxelisation.
//
// A named coupling of the time step (coupling.h): give it to the stepper, or call
// before_stream() from a StepHooks::before_stream. Each call
//   1. re-voxelises every sphere on every block of this process (interior and ghost cells):
//      nodes r with |r - x| < radius (or, with constant_volume, the round(4/3 pi R^3) nodes
//      nearest x) become kMovingSolid with solid_velocity = v + omega x (r - x);
//   2. moves mass so that the invariant M = sum_liquid rho + sum_interface m + pool is unchanged
//      (cover: the cell's mass goes to the pool; uncover: the new cell's mass comes from the pool;
//      Ladd term: the mass it will inject into liquid cells in the coming stream is taken from
//      the pool in advance) -- see docs/lbm_core_particles.md for the proof;
//   3. computes, from the same post-collision PDFs the coming stream will bounce back, the
//      gauge momentum-exchange force and torque on each sphere (link-wise, torque about the centre
//      with the link mid-point as lever arm), plus the momentum of the cells covered (given to
//      the body) and uncovered (taken from it) in step 2, so fluid + bodies conserve momentum. Only links whose fluid cell is an interior cell of a
//      block count, so summing loads() over all processes counts every link exactly once.
// Sphere i of set_spheres() keeps its identity between calls (index = identity).

#include "coupling.h"
#include "fluid.h"
#include "particles_types.h"

#include <cstddef>
#include <vector>

namespace lbfs {

struct MovingSphereOptions {
  // Fill level given to an uncovered cell that becomes an interface cell (its mass phi*rho comes
  // from the pool). 0 matches the stepper's own refilling of new interface cells.
  double uncovered_interface_fill = 0.0;
  // Constant lattice volume: a sphere covers the N0 = round(4/3 pi R^3) lattice nodes nearest
  // its centre (|r - x| < r*(x), r* between the N0-th and (N0+1)-th node distance) instead of
  // the nodes with |r - x| < R, so every step covers as many cells as it uncovers (docs/
  // lbm_core_particles.md, "Constant lattice volume").
  bool constant_volume = false;
  // The load of the links and the swept momentum reach loads() through a first-order release
  // over T = load_release_steps steps: x is held, and each step hands held/T to the body
  // (y_n = y_(n-1) + (x_n - y_(n-1))/T; 1: at once). The implicit Ladd correction is not held.
  // Fluid + bodies + held() is conserved.
  double load_release_steps = 1.0;
  // An uncovered fluid cell starts as f^eq(rho, u_body) plus the mean non-equilibrium part
  // f - f^eq(rho_nb, u_nb) of its old fluid neighbours (non-equilibrium extrapolation), instead
  // of f^eq alone, so that it does not start without the stress of the flow around it.
  bool refill_nonequilibrium = false;
  void validate() const;
};

// What the last call did on this process (interior cells only).
struct MovingSphereStats {
  long long covered = 0, uncovered = 0, links = 0;
  long long uncovered_liquid = 0, uncovered_interface = 0, uncovered_gas = 0;
  double covered_mass = 0.0;      // put into the pool
  double uncovered_mass = 0.0;    // taken from the pool
  double ladd_mass = 0.0;         // mass the coming stream's Ladd terms add to liquid cells
};

// The body's response for the implicit Ladd term (set_response()): the fluid step sees the body
// moving at u* = u + h M^-1 (F_other + F(u*)), with F(u*) = F_e - K u* linear in the body's
// velocity through the Ladd term (docs/lbm_core_particles.md, "Implicit Ladd term").
struct SphereResponse {
  double mass = 0.0;       // lattice mass; <= 0: explicit (the fluid sees the v, omega given)
  double inertia = 0.0;    // moment of inertia about the centre (lattice units)
  double force[3] = {0.0, 0.0, 0.0}, torque[3] = {0.0, 0.0, 0.0};    // other loads, this step
  double h = 0.5;          // fraction of the step's impulse in u* (velocity Verlet: 1/2)
};

class MovingSpheres : public Coupling {
 public:
  // Enables Block::solid_velocity / solid_force on the fluid.
  explicit MovingSpheres(Fluid &fluid, MovingSphereOptions options = {});

  // The spheres for the next before_stream() (copied). The count may not change later.
  void set_spheres(const SphereState *spheres, std::size_t n);
  void set_spheres(const std::vector<SphereState> &s) { set_spheres(s.data(), s.size()); }

  // Initial voxelisation (call once, before the stepper is constructed): covered fluid is
  // discarded without touching the pool, as if the sphere had been there from the start.
  void place(Fluid &fluid);
  // The coupling sweep, before stream-collide. Collective over processes (halo exchanges).
  void before_stream(Fluid &fluid) override;
  const char *name() const override { return "moving bounce-back"; }
  const char *reads() const override { return "spheres, pdf, flags, fill, mass"; }
  const char *writes() const override
  {
    return "flags (solid cells), solid_velocity, pdf/mass of covered and uncovered cells, pool, "
           "loads";
  }

  // Load on each sphere from this process's blocks, for the stream that follows the last
  // before_stream() (the caller sums over processes).
  const std::vector<SphereLoad> &loads() const { return loads_; }
  // Momentum of the cells covered (+) and uncovered (-) by the last before_stream() (this
  // process's interior cells; part of the load released through loads()).
  const std::vector<SphereLoad> &swept() const { return exchange_; }
  // Load not yet released to each sphere (load_release_steps > 1), on this process.
  const std::vector<SphereLoad> &held() const { return held_; }
  void set_held(const std::vector<SphereLoad> &h);    // a restart: one entry per sphere
  // Implicit Ladd term for the next before_stream() calls (one entry per sphere, or empty for
  // explicit). Needs one reduction over processes per step.
  void set_response(const std::vector<SphereResponse> &r) { response_ = r; }
  // The spheres as the last before_stream() used them: v, omega are u* where implicit.
  const std::vector<SphereState> &motion() const { return spheres_; }
  const MovingSphereStats &stats() const { return stats_; }
  // Interior solid cells of sphere k on this process (its lattice volume, summed over ranks).
  long long solid_cells(std::size_t k) const;
  std::size_t size() const { return spheres_.size(); }

 private:
  struct CellLoad {    // links of one solid cell, summed by one thread
    double force[3] = {0, 0, 0}, torque[3] = {0, 0, 0};
    double ladd = 0.0;
    long long links = 0;
    double k[36] = {};    // Ladd load per unit (v, omega): -k (v, omega) (implicit only)
    double l[6] = {};     // Ladd mass into liquid cells per unit (v, omega)
  };
  struct SolidCell {    // a cell of a body: its index and local coordinates (no division per use)
    std::size_t c;
    Int3 l;
  };
  struct BlockState {
    // Per cell, held only on the rows the bodies touch (row_field.h; -1 elsewhere):
    BasicRowField<int> owner{-1};    // sphere covering the cell (-1: none), ghosts included
    BasicRowField<int> next{-1};     // scratch for the new voxelisation
    std::vector<SolidCell> cells, next_cells;
    // Scratch of compute_loads(), per entry of cells: its links, and their loads where it has any
    // (most cells of a body are inside it, without links: their 400-byte entry is not written).
    std::vector<CellLoad> partial;
    std::vector<int> links;
  };
  void revoxelise(Fluid &fluid, bool conserve);
  void compute_loads(Fluid &fluid);
  void voxelise_block(const Block &b, BlockState &s);
  void body_velocity(const Block &b, Int3 l, int k, double u[3]) const;
  void add_exchange(const Block &b, Int3 l, int k, const double j[3], double scale);
  template <class Owner>
  void set_body_velocities(Block &b, const std::vector<SolidCell> &list, Owner owner);
  double solve_implicit(Fluid &fluid, const std::vector<double> &kl);

  MovingSphereOptions opt_;
  std::vector<SphereState> spheres_;
  std::vector<BlockState> state_;
  std::vector<SphereLoad> loads_;
  std::vector<SphereLoad> exchange_;    // momentum of covered/uncovered cells, this call
  std::vector<SphereLoad> held_;        // load not yet released (load_release_steps)
  std::vector<SphereResponse> response_;
  std::vector<double> cover_r2_;    // squared covering radius of each sphere, this call
  std::vector<double> vel_;         // scratch of set_body_velocities(): 3 per cell
  std::vector<int> vel_owner_;
  MovingSphereStats stats_;
};

}    // namespace lbfs
