#pragma once
// The free-surface time step (Koerner et al. 2005 mass tracking with Thuerey's refinements).
// step() lists the stages in order; each stage says what it reads and writes and which halo
// exchange follows it. See docs/lbm_core.md for the data flow.

#include "stepper_common.h"

#include <string>

namespace lbfs {

struct FreeSurfaceOptions {
  double conversion_eps = 1e-3;     // hysteresis: phi > 1+eps -> liquid, phi < -eps -> gas
  bool forced_conversion = true;    // no gas neighbour -> liquid, no liquid neighbour -> gas
  bool thurey_exchange = true;      // modified mass exchange for lonely interface cells
  // Excess-mass model, by name: "even" (equal shares to the interface neighbours) or
  // "normal-weighted" (shares ~ n.c towards gas for filled cells, towards liquid for emptied).
  std::string excess_model = "normal-weighted";
  // > 0: step() throws lbfs::Error when |M - M0| > mass_tolerance * M0 (M0: mass at
  // construction or at reset_mass_reference()). Off by default because coupling code may
  // legitimately replace the state (restart) after the stepper is built.
  double mass_tolerance = 0.0;
  void validate() const;
};

class FreeSurfaceStepper {
 public:
  FreeSurfaceStepper(Fluid &fluid, FreeSurfaceOptions options = {}, StepHooks hooks = {});
  void step();
  const StepStats &stats() const { return stats_; }
  double initial_mass() const { return mass0_; }
  // Takes the current total mass as the reference of the invariant (after a restart).
  void reset_mass_reference() { mass0_ = fluid_.total_mass(); }

 private:
  void mark_conversions(Block &b);
  void resolve_conflicts(Block &b);
  void close_layer(Block &b);
  double compute_excess(Block &b);
  void gather_excess(Block &b);
  long long apply_conversions(Block &b);
  void finish_fill(Block &b, double share);

  Fluid &fluid_;
  FreeSurfaceOptions opt_;
  StepHooks hooks_;
  bool normal_weighted_ = true;
  StepStats stats_;
  double mass0_ = 0.0;
  long long step_ = 0;
};

}    // namespace lbfs
