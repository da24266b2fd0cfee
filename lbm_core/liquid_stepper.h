#pragma once
// Time step of a box without free surface (all fluid cells liquid): one fused stream-collide
// sweep and one PDF halo exchange.

#include "stepper_common.h"

namespace lbfs {

class LiquidStepper {
 public:
  explicit LiquidStepper(Fluid &fluid, StepHooks hooks = {});
  void step();
  const StepStats &stats() const { return stats_; }

 private:
  Fluid &fluid_;
  StepHooks hooks_;
  KernelParams kp_;
  StepStats stats_;
  long long step_ = 0;
};

}    // namespace lbfs
