#pragma once
// The fluid: parameters, the blocks of this process and their halo exchange, initialisation,
// per-cell read access and diagnostics. Time stepping lives in the steppers
// (liquid_stepper.h, free_surface_stepper.h).

#include "block.h"
#include "halo_exchange.h"
#include "types.h"

#include <Eigen/Core>

#include <array>
#include <functional>
#include <memory>
#include <vector>

namespace lbfs {

// Small vectors (gravity, velocities, forces): Eigen's, zero unless set.
using Vec3 = Eigen::Vector3d;

enum class Collision { kBgk, kTrt };

struct FluidParams {
  double tau = 0.6;                    // BGK / TRT symmetric relaxation time, nu = (tau - 1/2)/3
  Collision collision = Collision::kTrt;
  double trt_magic = 0.25;             // Lambda of TRT; 1/4 puts bounce-back walls half-way
  Vec3 gravity = Vec3::Zero();         // body force density rho0*g in liquid and interface cells
  // Koerner's weighting of gravity by the fill level in interface cells (default). It makes the
  // statics exact: hydrostatic pressure follows the fill level (bottom force rho0 g (h + phi)),
  // Archimedes forces on bodies piercing the surface are right. Its cost: the PDFs of an
  // interface cell carry the full cell momentum, so thin liquid (a small drop) accelerates
  // below g (R = 10 drop: see docs/lbm_core.md). Off: every fluid cell feels rho0 g, free fall
  // is exact, but the pressure level ignores phi (bottom force rho0 g (h + 1)).
  bool fill_weighted_gravity = true;
  double rho0 = 1.0;                   // reference liquid density
  double rho_gas = 1.0;                // atmosphere density for gas-side reconstruction
  double max_velocity = 0.25;          // |u| above this stops the run (Mach ~ 0.43)
  // PDF storage (Block::set_pdf_precision). Float halves the PDFs' memory and traffic; it stores
  // f_i - w_i, so it resolves departures from unit density (rho0 far from 1 loses digits).
  PdfPrecision precision = PdfPrecision::kDouble;
  void validate() const;               // throws lbfs::Error naming the bad parameter
  double viscosity() const { return (tau - 0.5) / 3.0; }
  double gravity_weight(bool interface, double fill) const
  {
    return interface && fill_weighted_gravity ? (fill < 0.0 ? 0.0 : (fill > 1.0 ? 1.0 : fill)) : 1.0;
  }
};

// What a cell starts as. fill is used for interface cells only (mass = fill * rho).
struct CellInit {
  std::uint8_t type = kLiquid;
  double rho = 1.0;
  Vec3 u = Vec3::Zero();
  double fill = 1.0;
};

// Macroscopic state of one cell (u is the physical, force-corrected velocity).
struct CellSample {
  std::uint8_t type = kGas;
  double rho = 0.0, fill = 0.0, mass = 0.0;
  Vec3 u = Vec3::Zero();
};

class Fluid {
 public:
  Fluid(const DomainSpec &domain, const FluidParams &params, std::unique_ptr<HaloExchange> halo);
  // All blocks in this process: parts.x * parts.y * parts.z sub-domains (LocalHaloExchange).
  static std::unique_ptr<Fluid> make_local(const DomainSpec &domain, const FluidParams &params,
                                           Int3 parts = {1, 1, 1});

  const DomainSpec &domain() const { return domain_; }
  const FluidParams &params() const { return params_; }
  HaloExchange &halo() { return *halo_; }
  std::vector<Block> &blocks() { return halo_->blocks(); }
  const std::vector<Block> &blocks() const { return halo_->blocks(); }

  // Sets every interior cell from init(global cell), initialises PDFs to equilibrium, closes
  // the interface layer (gas cells touching liquid become empty interface cells) and fills
  // all ghost layers. Wall ghosts get the face types of the DomainSpec.
  void initialize(const std::function<CellInit(Int3)> &init);

  // Per-node external force (lattice units, force per cell); the coupling writes it between
  // steps through Block::node_force and it is applied unweighted through the Guo term.
  void enable_node_force();
  // Direct forcing inside the kernel: allocates Block::df_slot (df_pool grows with the nodes).
  void enable_direct_forcing();
  // Moving bounce-back solids: allocates Block::solid_velocity.
  void enable_moving_solids();
  // Tests: each stream-collide also records the momentum exchange of every moving-solid node in
  // Block::solid_force (zeroed, accumulated, ghost images reverse-added), an independent check
  // of MovingSpheres' loads. Off by default: nothing in a run reads it.
  void record_solid_force();
  bool records_solid_force() const { return records_solid_force_; }

  // Reads a cell of this process by global coordinates (throws if not owned here).
  bool owns(Int3 g) const;
  CellSample sample(Int3 g) const;
  CellSample sample(const Block &b, std::size_t n) const;
  // Calls fn(global cell, sample) for every interior cell of this process.
  void for_each_cell(const std::function<void(Int3, const CellSample &)> &fn) const;

  // Sum over liquid rho + interface mass + the excess pool, over all processes.
  double total_mass();
  double excess_pool() const { return pool_; }
  void add_to_excess_pool(double m) { pool_ += m; }    // process-local part of the pool
  double &pool_ref() { return pool_; }

  // Scans interior fluid cells; throws UnstableError naming the first non-finite or too fast
  // cell (global coordinates, type, rho, u).
  void check_state() const;

 private:
  void set_wall_ghosts(Block &b);
  DomainSpec domain_;
  FluidParams params_;
  std::unique_ptr<HaloExchange> halo_;
  bool has_moving_solids_ = false;
  bool records_solid_force_ = false;
  double pool_ = 0.0;
};

}    // namespace lbfs
