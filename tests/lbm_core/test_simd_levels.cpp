// The stream-collide kernels of every SIMD level this CPU runs (lbm_core/simd.h) give the
// same fields bit for bit: each vector lane and each scalar tail runs the same operations in
// the same order, without FMA contraction, so the vector width must not change any value.
// Expectation: the baseline (SSE2) copy's result; the levels are forced with simd::set_level.
#include "lbm_core/free_surface_stepper.h"
#include "lbm_core/liquid_stepper.h"
#include "lbm_core/simd.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace lbfs {
namespace {

using Fields = std::vector<std::vector<double>>;

// what the blocks hold after the run (PDFs of both grids, fill, mass, macro, flags, the
// direct-forcing moments of the forced cells)
Fields fields_of(Fluid &fluid)
{
  Fields out;
  for (Block &b : fluid.blocks()) {
    const std::size_t n = d3q19::kQ * b.ncells();
    if (b.pdf_precision() == PdfPrecision::kFloat) {    // each float exactly as a double
      out.emplace_back(b.pdf_data<float>(), b.pdf_data<float>() + n);
      out.emplace_back(b.pdf_next_data<float>(), b.pdf_next_data<float>() + n);
    } else {
      out.emplace_back(b.pdf_data<double>(), b.pdf_data<double>() + n);
      out.emplace_back(b.pdf_next_data<double>(), b.pdf_next_data<double>() + n);
    }
    for (const std::vector<double> *v : {&b.fill, &b.mass}) out.push_back(*v);
    std::vector<double> macro(4 * b.ncells());    // the sparse moments, every cell
    for (std::size_t c = 0; c < b.ncells(); ++c)
      for (int k = 0; k < 4; ++k) macro[4 * c + k] = b.macro.get(k, c);
    out.push_back(macro);
    // the moments of the forced cells (their df_pool slots)
    std::vector<double> dfm(4 * b.ncells(), 0.0);
    for (std::size_t c = 0; c < b.ncells(); ++c)
      if (const double *q = b.df_node(c))
        for (int k = 0; k < 4; ++k) dfm[4 * c + k] = q[k];    // rho, u_f over A, B
    out.push_back(dfm);
    std::vector<double> fl(b.flags.begin(), b.flags.end());
    out.push_back(fl);
  }
  return out;
}

// A sloshing tank with an odd x extent (partial vectors at every width), no-slip and
// free-slip walls, a node force on part of the liquid and direct forcing on a few cells.
Fields tank_run(PdfPrecision precision = PdfPrecision::kDouble)
{
  FluidParams p;
  p.precision = precision;
  p.tau = 0.58;
  p.gravity = {0.0, 0.0, -1e-4};
  auto fluid = Fluid::make_local(test::box(37, 7, 22, FaceType::kNoSlip, FaceType::kFreeSlip,
                                           FaceType::kNoSlip),
                                 p);
  fluid->enable_node_force();
  fluid->enable_direct_forcing();
  fluid->initialize([](Int3 c) {
    CellInit ci;
    ci.type = (c.z < 12 + c.x / 6 - (c.y % 3)) ? kLiquid : kGas;
    return ci;
  });
  for (Block &b : fluid->blocks()) {
    const std::size_t n = b.ncells();
    for (std::size_t c = 0; c < n; ++c) {
      b.node_force[c] = 1e-5 * static_cast<double>(c % 7);
      b.node_force[2 * n + c] = -2e-6 * static_cast<double>(c % 5);
      if (c % 11 == 3) {    // a slot of its own: A, B
        b.df_slot[c] = static_cast<std::int32_t>(b.df_pool.size() / Block::kDfSlot + 1);
        b.df_pool.insert(b.df_pool.end(), {0.25 + 0.05 * static_cast<double>(c % 3), 1e-3, 0.0, -2e-3});
      }
    }
  }
  // The kernel overwrites A, B with its moments: set them again before every step, as
  // DirectForcing would.
  std::vector<std::vector<double>> coef;
  for (const Block &b : fluid->blocks()) coef.push_back(b.df_pool);
  FreeSurfaceStepper st(*fluid);
  for (int s = 0; s < 40; ++s) {
    for (std::size_t bi = 0; bi < coef.size(); ++bi) fluid->blocks()[bi].df_pool = coef[bi];
    st.step();
  }
  return fields_of(*fluid);
}

// A periodic liquid box: LiquidStepper::advance's in-place step pairs.
Fields periodic_run()
{
  FluidParams p;
  p.tau = 0.7;
  auto fluid = Fluid::make_local(test::box(21, 10, 9, FaceType::kPeriodic, FaceType::kPeriodic,
                                           FaceType::kPeriodic),
                                 p);
  fluid->initialize([](Int3 c) {
    CellInit ci;
    ci.type = kLiquid;
    ci.rho = 1.0 + 1e-3 * ((c.x * 7 + c.y * 3 + c.z) % 13);
    ci.u = {1e-3 * (c.z % 5), -2e-3 * (c.x % 3), 0.0};
    return ci;
  });
  LiquidStepper st(*fluid);
  st.advance(24);
  return fields_of(*fluid);
}

void expect_same_bits(const Fields &a, const Fields &b, const char *what)
{
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].size(), b[k].size()) << what << " field " << k;
    if (a[k].empty()) continue;    // (memcmp of a null pointer is undefined even for 0 bytes)
    EXPECT_EQ(std::memcmp(a[k].data(), b[k].data(), a[k].size() * sizeof(double)), 0)
        << what << " field " << k;
  }
}

TEST(SimdLevels, EveryLevelGivesTheSameBits)
{
  // the reference: the lowest level built (base, except in LBFS_NATIVE builds: one level)
  const simd::Level saved = simd::level();
  int lowest = 0;
  while (!simd::available(static_cast<simd::Level>(lowest))) ++lowest;
  ASSERT_TRUE(simd::set_level(static_cast<simd::Level>(lowest)));
  const Fields tank = tank_run(), box = periodic_run(), tank_float = tank_run(PdfPrecision::kFloat);
  int tested = 0;
  for (int l = lowest + 1; l < simd::kLevels; ++l) {
    if (!simd::set_level(static_cast<simd::Level>(l))) continue;
    std::printf("[ measured ] level %s against %s\n", simd::name(simd::level()),
                simd::name(static_cast<simd::Level>(lowest)));
    expect_same_bits(tank_run(), tank, "tank");
    expect_same_bits(periodic_run(), box, "periodic box");
    expect_same_bits(tank_run(PdfPrecision::kFloat), tank_float, "tank, float PDFs");
    ++tested;
  }
  simd::set_level(saved);
  if (!tested) GTEST_SKIP() << "only one SIMD level built or supported here";
}

TEST(SimdLevels, SetLevelRefusesWhatIsNotAvailable)
{
  const simd::Level saved = simd::level();
  EXPECT_TRUE(simd::available(saved));
#if defined(LBFS_SIMD_MULTI)
  EXPECT_TRUE(simd::available(simd::kBase));    // portable builds run anywhere
#endif
  for (int l = 0; l < simd::kLevels; ++l) {
    const auto level = static_cast<simd::Level>(l);
    EXPECT_EQ(simd::set_level(level), simd::available(level)) << l;
    if (simd::available(level)) {
      EXPECT_EQ(simd::level(), level);
    }
  }
  simd::set_level(saved);
  EXPECT_EQ(simd::level(), saved);
}

TEST(SimdLevels, EnvironmentVariableCapsTheLevel)
{
  // run with LBFS_SIMD=base by the test simd_env_base (CMakeLists.txt); the variable is read
  // at the first simd::level() call of the process, which this is
  const char *env = std::getenv("LBFS_SIMD");
  if (!env) GTEST_SKIP() << "LBFS_SIMD not set";
  EXPECT_STREQ(simd::name(simd::level()), env);
}

}    // namespace
}    // namespace lbfs
