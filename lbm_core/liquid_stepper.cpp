#include "liquid_stepper.h"

namespace lbfs {

LiquidStepper::LiquidStepper(Fluid &fluid, StepHooks hooks) : fluid_(fluid), hooks_(std::move(hooks))
{
  long long n_if = 0;
  for (const Block &b : fluid.blocks())
    for (std::size_t c = 0; c < b.ncells(); ++c) n_if += b.type(c) == kInterface;
  if (fluid.halo().sum(n_if) > 0)
    throw Error("lbfs::LiquidStepper: the fluid has interface cells; use FreeSurfaceStepper");
}

void LiquidStepper::step()
{
  kp_ = make_kernel_params(fluid_.params(), false);    // gravity may have changed
  if (hooks_.before_stream) hooks_.before_stream(fluid_);
  // Stream-collide. Reads pdf+ghosts, flags; writes the next grid (then swapped in).
  stats_ = stream_collide_all(fluid_, kp_);
  if (hooks_.after_stream) hooks_.after_stream(fluid_);
  // Ghost PDFs for the next pull. Without hooks nothing but that pull reads ghost PDFs, so only
  // the directions it streams are exchanged (5 of 19 per face); a hook may read them all.
  if (hooks_.before_stream || hooks_.after_stream)
    fluid_.halo().exchange(Field::kPdf);
  else
    fluid_.halo().exchange_streamed_pdfs();
  stats_.step = ++step_;
}

}    // namespace lbfs
