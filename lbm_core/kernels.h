#pragma once
// Per-block kernels. Pure functions of a Block plus parameters; the steppers call them in order.

#include "block.h"

#include <array>

namespace lbfs {

struct KernelParams {
  double omega_plus = 1.0;     // 1/tau
  double omega_minus = 1.0;    // TRT antisymmetric rate (= omega_plus for BGK)
  double force[3] = {0, 0, 0}; // rho0 * g
  double rho_gas = 1.0;
  bool thurey_exchange = true; // modified mass exchange for lonely interface cells
  bool fill_weighted_gravity = false;
};

struct KernelStats {
  double liquid_mass = 0.0;       // sum of rho over liquid cells (post-stream)
  double interface_mass = 0.0;    // sum of m over interface cells after mass exchange
  double umax2 = 0.0;             // max |u|^2 over fluid cells
  long long n_interface = 0;
  // Gauge momentum-exchange force on each box face (-x,+x,-y,+y,-z,+z), 3 components each.
  std::array<double, 18> face_force{};
  std::array<double, 3> obstacle_force{};    // on static kObstacle cells
  bool non_finite = false;
  void add(const KernelStats &o);
};

// Fused pull-stream + collide from the current grid into the next (the other shift of the same
// array, Block::pdf; planes in the order Block::pdf_ascending gives) for all interior cells;
// interface cells also exchange mass (Koerner, with Thuerey's table), reconstruct links from gas,
// and store rho and u in Block::macro. Wall, obstacle and moving-solid links bounce back.
// Cells with a direct-forcing slot (Block::df_slot != 0) add the particles' reaction to their
// force and store rho and the particle-free velocity in the slot (Block::df_pool).
// Box-wall ghost cells are first prefilled with the populations their neighbours pull.
// Reads: pdf (with ghosts), flags, fill (with ghosts), node_force, solid_velocity, df_slot/df_pool.
// Writes: pdf_next (interior), mass and macro (interface cells), df_pool moments (forced cells),
// pdf slots of box-wall ghosts, solid_force where allocated (Fluid::record_solid_force; atomic
// adds, ghost solid nodes included: reverse_add(kSolidForce) afterwards).
KernelStats stream_collide(Block &b, const KernelParams &p);

// Two time steps in place on the current grid (no second grid, 19 streams per sweep instead of
// 38), for the case pair_step_applies() accepts: one block, periodic in every
// direction, every interior cell liquid, no node force, direct forcing or moving solids, double
// storage. The
// result equals two calls of stream_collide (each followed by a PDF exchange) bit for bit; the
// grid holds the standard post-collision state afterwards, and the ghosts are unspecified (exchange
// before anything reads them). Returns the second step's stats, *first (optional) the first's.
bool pair_step_applies(const Block &b);
KernelStats stream_collide_pair(Block &b, const KernelParams &p, KernelStats *first = nullptr);

// Sets kNoGasNb / kNoLiquidNb on interior interface cells from the neighbours' types.
// active_rows (optional, one byte per interior row y + e.y z): rows without interface cells
// may be marked 0 and are skipped.
void mark_interface_neighbourhood(Block &b, const unsigned char *active_rows = nullptr);

}    // namespace lbfs
