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

void LiquidStepper::advance(int nsteps)
{
  std::vector<Block> &blocks = fluid_.blocks();
  const bool pairs = !hooks_.before_stream && !hooks_.after_stream && blocks.size() == 1 &&
                     nsteps >= 2 && pair_step_applies(blocks[0]);
  int done = 0;
  if (pairs) {
    kp_ = make_kernel_params(fluid_.params(), false);
    for (; done + 2 <= nsteps; done += 2) {
      KernelStats first;
      const KernelStats second = stream_collide_pair(blocks[0], kp_, &first);
      step_stats(fluid_, first);    // checks the intermediate step as well
      stats_ = step_stats(fluid_, second);
      step_ += 2;
      stats_.step = step_;
    }
    if (done > 0) fluid_.halo().exchange_streamed_pdfs();    // ghosts for the next pull
  }
  for (; done < nsteps; ++done) step();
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
