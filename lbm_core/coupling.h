#pragma once
// The time step as an ordered list of named sweeps, and the particle couplings that add their
// sweeps to it (docs/lbm_core.md, "The time step").

#include "fluid.h"

#include <functional>
#include <string>
#include <vector>

namespace lbfs {

// A particle coupling of the time step, by name (moving bounce-back, direct forcing, ...).
// The steppers run every coupling's before_stream, in the order given, right before the
// stream-collide sweep and every after_stream right after it:
//  before_stream: after the previous step's halo exchange: re-voxelise moving solids (cell
//    types, solid_velocity, cover/uncover with mass from/to the pool via
//    Fluid::add_to_excess_pool), write node_force / df_slot, df_pool. Must leave ghosts consistent
//    (exchange what it changes: kFlags, kSolidVelocity, kNodeForce, kPdf of uncovered cells).
//  after_stream: right after stream-collide (e.g. sum the particle loads from its moments).
class Coupling {
 public:
  virtual ~Coupling() = default;
  virtual const char *name() const = 0;
  // What the coupling's sweeps read and write, for the printed schedule.
  virtual const char *reads() const { return ""; }
  virtual const char *writes() const { return ""; }
  virtual void before_stream(Fluid &) {}
  virtual void after_stream(Fluid &) {}
  virtual bool has_after_stream() const { return false; }
};
using Couplings = std::vector<Coupling *>;

// Plain functions as a coupling (tests and small drivers): same positions in the step.
struct StepHooks {
  std::function<void(Fluid &)> before_stream;
  std::function<void(Fluid &)> after_stream;
};

class HookCoupling : public Coupling {
 public:
  explicit HookCoupling(StepHooks hooks) : hooks_(std::move(hooks)) {}
  const char *name() const override { return "hooks"; }
  void before_stream(Fluid &f) override
  {
    if (hooks_.before_stream) hooks_.before_stream(f);
  }
  void after_stream(Fluid &f) override
  {
    if (hooks_.after_stream) hooks_.after_stream(f);
  }
  bool has_after_stream() const override { return static_cast<bool>(hooks_.after_stream); }
  bool empty() const { return !hooks_.before_stream && !hooks_.after_stream; }

 private:
  StepHooks hooks_;
};

// One named sweep of a time step: what it reads and writes and the halo exchanges that follow
// it. A stepper's step() runs its list top to bottom (waLBerla's time loop).
struct Sweep {
  std::string name, reads, writes;
  std::function<void()> run;
  std::vector<Field> exchange_after;
};
// Runs the sweeps in order, each followed by its exchanges; seconds (optional, one per sweep)
// accumulates each sweep's wall time, its exchanges included.
void run_sweeps(const std::vector<Sweep> &sweeps, HaloExchange &halo, double *seconds = nullptr);
// The list as a table (name | reads | writes | exchange after), one line per sweep.
std::string describe_sweeps(const std::vector<Sweep> &sweeps);

}    // namespace lbfs
