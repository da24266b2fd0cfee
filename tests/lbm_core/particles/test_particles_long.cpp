// Slow validation runs of the particle coupling (label long).
#include "particle_scenarios.h"

#include <gtest/gtest.h>

#include <cstdio>

namespace lbfs::test {
namespace {

// Archimedes on a fixed sphere piercing the free surface (fluid.md): R = 8, centre 2 cells above
// and 3 cells below the surface, +-5 %.
TEST(ParticlesArchimedesLong, SpherePiercingSurfaceR8)
{
  for (double s : {2.0, -3.0}) {
    const ArchimedesResult r = archimedes(8.0, s, 32, 20, 34, 1e-4, 1500, 300);
    std::printf("[ Archimedes R=8 s=%.1f ] Fz %.6e expected %.6e (%.2f %%) mass drift %.2e\n", s, r.fz,
                r.expected, 100.0 * (r.fz / r.expected - 1.0), r.mass_drift);
    EXPECT_NEAR(r.fz / r.expected, 1.0, 0.05) << "s = " << s;
    EXPECT_LT(r.mass_drift, 1e-14);
  }
}

}    // namespace
}    // namespace lbfs::test
