// Float PDF storage (FluidParams::precision, Block::set_pdf_precision): the same physics as
// double to the resolution of a float departure f_i - w_i, mass still conserved, half the
// PDF memory. Double is the reference everywhere; the analytic references are those of the
// double tests (test_single_phase.cpp, test_free_surface.cpp).

#include "fs_scenarios.h"
#include "lbm_core/liquid_stepper.h"

#include <gtest/gtest.h>

#include <cstdio>

namespace lbfs {
namespace {

using test::box;

TEST(FloatPdfs, HoldHalfThePdfMemory)
{
  // 19 x (ncells + shift) values of 4 instead of 8 bytes; everything else unchanged.
  FluidParams p;
  auto d = Fluid::make_local(box(20, 12, 9, FaceType::kNoSlip, FaceType::kPeriodic, FaceType::kNoSlip), p);
  p.precision = PdfPrecision::kFloat;
  auto f = Fluid::make_local(box(20, 12, 9, FaceType::kNoSlip, FaceType::kPeriodic, FaceType::kNoSlip), p);
  auto pdf_bytes = [](const Block &b) {
    for (const auto &e : b.bytes_by_field())
      if (std::string(e.first) == "pdf") return e.second;
    return std::size_t(0);
  };
  const Block &bd = d->blocks()[0], &bf = f->blocks()[0];
  EXPECT_EQ(bf.pdf_precision(), PdfPrecision::kFloat);
  EXPECT_EQ(pdf_bytes(bd), (d3q19::kQ * bd.ncells() + bd.pdf_shift()) * sizeof(double));
  EXPECT_EQ(2 * pdf_bytes(bf), pdf_bytes(bd));
  EXPECT_EQ(bf.pdf(), nullptr);    // the double-only raw view says so instead of aliasing floats
}

TEST(FloatPdfs, StoreTheDepartureFromTheWeights)
{
  // A value near w_i keeps float's relative precision in its departure: 1/18 + 1e-9 is held
  // to ~1e-16 (a float of the value itself would lose everything below 3e-9).
  FluidParams p;
  p.precision = PdfPrecision::kFloat;
  auto f = Fluid::make_local(box(4, 4, 4, FaceType::kPeriodic, FaceType::kPeriodic, FaceType::kPeriodic), p);
  Block &b = f->blocks()[0];
  const std::size_t c = b.index(1, 2, 3);
  b.f(3, c) = d3q19::kW[3] + 1e-9;
  EXPECT_NEAR(b.f(3, c) - d3q19::kW[3], 1e-9, 1e-9 * 1e-7);    // float: 2^-24 relative
  b.f(3, c) += 2e-9;
  EXPECT_NEAR(b.f(3, c) - d3q19::kW[3], 3e-9, 3e-9 * 1e-7);
}

// The Poiseuille channel of test_single_phase.cpp (TRT, Lambda = 3/16: the wall exactly
// half-way, so double leaves only round-off, < 1e-9).
double poiseuille_error(PdfPrecision prec)
{
  FluidParams p;
  p.tau = 0.8;
  p.trt_magic = 3.0 / 16.0;
  p.precision = prec;
  const int h = 16;
  const double umax = 0.01, nu = p.viscosity();
  p.gravity = {8.0 * nu * umax / (h * h), 0.0, 0.0};
  auto fluid = Fluid::make_local(box(2, 1, h, FaceType::kPeriodic, FaceType::kPeriodic, FaceType::kNoSlip), p);
  fluid->initialize([](Int3) { return CellInit{}; });
  LiquidStepper st(*fluid);
  const int steps = static_cast<int>(6.0 * h * h / nu);
  for (int s = 0; s < steps; ++s) st.step();
  double num = 0.0, den = 0.0;
  for (int z = 0; z < h; ++z) {
    const double zeta = z + 0.5, exact = p.gravity[0] / (2.0 * nu) * zeta * (h - zeta);
    const double u = fluid->sample({0, 0, z}).u[0];
    num += (u - exact) * (u - exact);
    den += exact * exact;
  }
  return std::sqrt(num / den);
}

TEST(FloatPdfs, PoiseuilleProfileToFloatResolution)
{
  // The departures are ~w 3 c.u ~ 2e-3; a float holds them to 2^-24 ~ 6e-8 relative, ~1e-10.
  // At steady state the rounding repeats every step, a persistent forcing of that size,
  // integrated over the channel's diffusion time H^2/(pi^2 nu) ~ 260 steps: ~3e-8 against a
  // mean velocity of ~7e-3, 4e-6 relative. 1e-5 bounds it, 100 times below the O(1/H^2) wall
  // error of the default Lambda = 1/4 (~1e-3 at H = 16).
  const double ed = poiseuille_error(PdfPrecision::kDouble), ef = poiseuille_error(PdfPrecision::kFloat);
  std::printf("[ measured ] Poiseuille H=16 L=3/16: rel L2 error double %.2e, float %.2e\n", ed, ef);
  EXPECT_LT(ed, 1e-9);
  EXPECT_LT(ef, 1e-5);
}

// Worst-case relative mass drift of float storage after `steps` steps (SloshingConservesMass).
double float_mass_bound(int steps) { return steps * 0x1p-25 * 1e-2; }

struct SloshRun {
  double drift = 0.0, mass = 0.0;
  long long conversions = 0;
};
SloshRun slosh(PdfPrecision prec, int steps)
{
  FluidParams p;
  p.tau = 0.53;
  p.gravity = {0.0, 0.0, -2e-4};
  p.precision = prec;
  auto fluid = Fluid::make_local(box(32, 6, 24, FaceType::kNoSlip, FaceType::kFreeSlip, FaceType::kNoSlip), p);
  fluid->initialize([&](Int3 c) {
    CellInit ci;
    ci.type = c.z < 8 + 0.4 * (c.x - 16) ? kLiquid : kGas;
    return ci;
  });
  FreeSurfaceStepper st(*fluid);
  const double m0 = st.initial_mass();
  SloshRun r;
  for (int s = 0; s < steps; ++s) {
    st.step();
    r.drift = std::max(r.drift, std::abs(st.stats().mass - m0) / m0);
    r.conversions += st.stats().conversions;
  }
  r.mass = fluid->total_mass();
  return r;
}

TEST(FloatPdfs, SloshingConservesMass)
{
  // The sloshing tank of Sloshing.MassInvariantToRoundOff (walls, free slip, conversions every
  // step). Mass exchange reads the same stored values on both sides of a link (antisymmetric
  // exactly) and the rest population takes the others' rounding, so a cell's stored sum is off
  // by the rounding of one departure, |f_0 - w_0| <= 1e-2 here (rho within 3 %, u^2 < 0.01):
  // at most 2^-25 x 1e-2 per cell and step. A quasi-steady cell rounds the same way step after
  // step, so the bound is the worst case, every rounding of one sign: steps x 2^-25 x 1e-2
  // relative (6e-7 for 2000 steps; double: 1e-13).
  const SloshRun d = slosh(PdfPrecision::kDouble, 2000), f = slosh(PdfPrecision::kFloat, 2000);
  std::printf("[ measured ] sloshing 2000 steps: max rel mass drift double %.2e (%lld conversions), float %.2e (%lld)\n",
              d.drift, d.conversions, f.drift, f.conversions);
  EXPECT_GT(f.conversions, 100);
  EXPECT_LT(d.drift, 1e-13);
  EXPECT_LT(f.drift, float_mass_bound(2000));
}

TEST(FloatPdfs, DamBreakFrontAsInDouble)
{
  // The dam break of DamBreak.MartinMoyceCoarse: float must meet the same 10 % against Martin &
  // Moyce and follow the double front to a cell (1/a = 0.0625 in Z) at every sample.
  const auto d = test::dam_break(16, 0.501, 0.05, 3.05);
  const auto f = test::dam_break(16, 0.501, 0.05, 3.05, {1, 1, 1}, PdfPrecision::kFloat);
  ASSERT_EQ(d.t.size(), f.t.size());
  double worst_mm = 0.0, worst_dz = 0.0;
  for (std::size_t k = 0; k < f.t.size(); ++k) {
    worst_dz = std::max(worst_dz, std::abs(f.z[k] - d.z[k]));
    if (f.t[k] < 1.0 || f.t[k] > 3.0) continue;
    worst_mm = std::max(worst_mm, std::abs(f.z[k] / test::martin_moyce_z(f.t[k]) - 1.0));
  }
  std::printf("[ measured ] dam break float: worst |Z/Z_MM - 1| %.3f, max |Z_float - Z_double| %.2e, mass drift %.2e (double %.2e)\n",
              worst_mm, worst_dz, f.mass_drift, d.mass_drift);
  EXPECT_LT(worst_mm, 0.10);
  EXPECT_LT(worst_dz, 1.0 / 16);
  EXPECT_LT(f.mass_drift, float_mass_bound(f.steps));    // as SloshingConservesMass
}

}    // namespace
}    // namespace lbfs
