// Slow validation runs (ctest label `long`): finer dam break.

#include "fs_scenarios.h"

#include <gtest/gtest.h>

#include <cstdio>

namespace lbfs {
namespace {

TEST(DamBreakLong, MartinMoyceFine)
{
  // a = 32 cells, nu = 6.7e-4: Z(T) within 10 % of Martin & Moyce for 1 <= T <= 3 (fluid.md);
  // at this resolution we see ~1-3 %, so 10 % fails on any real regression.
  const auto r = test::dam_break(32, 0.502, 0.05, 3.05);
  double worst = 0.0;
  int checked = 0;
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    if (k > 0) {
      EXPECT_GE(r.z[k], r.z[k - 1] - 1.0 / 32) << "front recedes at T=" << r.t[k];
    }
    if (r.t[k] < 1.0 || r.t[k] > 3.0) continue;
    const double ref = test::martin_moyce_z(r.t[k]);
    worst = std::max(worst, std::abs(r.z[k] / ref - 1.0));
    EXPECT_NEAR(r.z[k] / ref, 1.0, 0.10) << "T=" << r.t[k];
    ++checked;
  }
  std::printf("[ measured ] dam break a=32: worst |Z/Z_MM - 1| on 1<=T<=3: %.3f, mass drift %.2e\n", worst,
              r.mass_drift);
  EXPECT_GT(checked, 20);
  EXPECT_LT(r.mass_drift, 1e-12);
}

}    // namespace
}    // namespace lbfs
