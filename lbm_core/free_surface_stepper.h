#pragma once
// The free-surface time step (Koerner et al. 2005 mass tracking with Thuerey's refinements).
// step() runs one ordered list of named sweeps (build_sweeps(), printed by schedule()): the
// particle couplings' sweeps, stream-collide, then the free-surface stages; each says what it
// reads and writes and which halo exchanges follow it. See docs/lbm_core.md for the data flow.

#include "stepper_common.h"

#include <memory>
#include <string>
#include <utility>
#include <vector>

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
  // couplings: named particle couplings in the order their sweeps run (not owned).
  FreeSurfaceStepper(Fluid &fluid, FreeSurfaceOptions options, Couplings couplings);
  FreeSurfaceStepper(Fluid &fluid, FreeSurfaceOptions options = {}, StepHooks hooks = {});
  void step();
  // The sweeps of step() in order, one line each (name | reads | writes | exchange after).
  std::string schedule() const { return describe_sweeps(sweeps_); }
  const StepStats &stats() const { return stats_; }
  double initial_mass() const { return mass0_; }
  // Takes the current total mass as the reference of the invariant (after a restart).
  void reset_mass_reference() { mass0_ = fluid_.total_mass(); }
  // Wall time spent in each sweep of step() (the order of schedule()), its exchanges included,
  // since construction or reset_timing(); on this process.
  std::vector<std::pair<std::string, double>> sweep_times() const;
  void reset_timing() { seconds_.assign(sweeps_.size(), 0.0); }

 private:
  void build_sweeps();
  void stream_collide_sweep();
  void pool_and_fill_sweep();
  // act: per interior row (y + e.y z) of the block, 1 if stages 2-7 may touch it this step.
  void mark_conversions(Block &b, const unsigned char *act);
  void resolve_conflicts(Block &b);
  void close_layer(Block &b);
  double compute_excess(Block &b, const unsigned char *act);
  void gather_excess(Block &b, const unsigned char *act);
  long long apply_conversions(Block &b, const unsigned char *act);
  void finish_fill(Block &b, double share, const unsigned char *act);

  Fluid &fluid_;
  FreeSurfaceOptions opt_;
  std::unique_ptr<HookCoupling> hooks_;    // StepHooks given to the constructor, if any
  Couplings couplings_;
  std::vector<Sweep> sweeps_;
  std::vector<double> seconds_;    // per sweep
  bool normal_weighted_ = true;
  double pooled_ = 0.0;    // this step: excess mass sent to the pool (stage 5)
  long long conv_ = 0;     // this step: conversions on this process (stage 6)
  StepStats stats_;
  double mass0_ = 0.0;
  long long step_ = 0;
  std::vector<std::vector<unsigned char>> active_;    // per block
};

}    // namespace lbfs
