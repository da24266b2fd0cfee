#pragma once
// Time step of a box without free surface (all fluid cells liquid): the couplings' sweeps
// around one fused stream-collide sweep, then one PDF halo exchange (schedule() lists them).

#include "stepper_common.h"

#include <memory>

namespace lbfs {

class LiquidStepper {
 public:
  LiquidStepper(Fluid &fluid, Couplings couplings);
  explicit LiquidStepper(Fluid &fluid, StepHooks hooks = {});
  void step();
  std::string schedule() const { return describe_sweeps(sweeps_); }
  // nsteps steps. Without hooks, on one all-periodic block of plain liquid without node forces
  // (pair_step_applies), pairs of steps run in place (stream_collide_pair: half the memory
  // streams, bitwise the same result as step() twice); otherwise, and for an odd last step,
  // it calls step(). stats() are those of the last step.
  void advance(int nsteps);
  const StepStats &stats() const { return stats_; }

 private:
  void build_sweeps();
  Fluid &fluid_;
  std::unique_ptr<HookCoupling> hooks_;
  Couplings couplings_;
  std::vector<Sweep> sweeps_;
  KernelParams kp_;
  StepStats stats_;
  long long step_ = 0;
};

}    // namespace lbfs
