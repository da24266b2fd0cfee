#pragma once
// Time step of a box without free surface (all fluid cells liquid): one fused stream-collide
// sweep and one PDF halo exchange.

#include "stepper_common.h"

namespace lbfs {

class LiquidStepper {
 public:
  explicit LiquidStepper(Fluid &fluid, StepHooks hooks = {});
  void step();
  // nsteps steps. Without hooks, on one all-periodic block of plain liquid without node forces
  // (pair_step_applies), pairs of steps run in place (stream_collide_pair: half the memory
  // streams, bitwise the same result as step() twice); otherwise, and for an odd last step,
  // it calls step(). stats() are those of the last step.
  void advance(int nsteps);
  const StepStats &stats() const { return stats_; }

 private:
  Fluid &fluid_;
  StepHooks hooks_;
  KernelParams kp_;
  StepStats stats_;
  long long step_ = 0;
};

}    // namespace lbfs
