// The matrix (issue 14, item 1), 20 000 steps: a sphere 10 cells across with
// rho_s/rho_f = 0.5, 1, 1.16, 2 and 10 in a closed 32 x 32 x 56 box of liquid at tau = 0.55 and
// 0.6.
// Run with
//   cd build && ctest -R ParticlesSettlingLong -j 2 --output-on-failure
// (label long; one test per tau, ~7.5 min each on a free core).
#include "settling_scenario.h"

#include <gtest/gtest.h>

#include <cstdio>

namespace lbfs::test {
namespace {

// Same excess weight F = 3e-3 for all (down; up for 0.5; a pull for 1, whose own excess weight
// is zero: its net force then has the drag scale F); for rho_s = 10 that is g = F / (9 V) =
// 6.4e-7, so it settles at the others' speed (Mach ~ 1e-3, Re <= 0.5) after an approach time
// M / (6 pi mu a K) of ~2000 steps. The quiet coupling (constant lattice volume,
// non-equilibrium refill, loads released over 5 steps). Expected: finite; no growth
// (last-quarter step-to-step force change at most that of the third quarter plus 50 %); that
// change below 1 % of F (rms, the bound); one terminal speed for all inertias to 2 %.
void matrix(double tau)
{
  MovingSphereOptions o;
  o.constant_volume = true;
  o.refill_nonequilibrium = true;
  o.load_release_steps = 5.0;
  double u_ref = 0.0;
  for (double rho : {2.0, 1.16, 1.0, 0.5, 10.0}) {
    SettleSpec sp;
    sp.n[0] = sp.n[1] = 32;
    sp.n[2] = 56;
    sp.radius = 5.0;
    sp.rho_s = rho;
    sp.tau = tau;
    sp.drive = rho < 1.0 ? 3e-3 : -3e-3;
    sp.steps = 20000;
    sp.options = o;
    // Start 8 cells off the centre, against the motion (it travels ~10-20 cells).
    sp.x0[0] = 15.63;
    sp.x0[1] = 15.76;
    sp.x0[2] = rho < 1.0 ? 19.89 : 35.89;
    const SettleRun r = settle(sp);
    ASSERT_TRUE(r.finite) << "rho " << rho << " tau " << tau << " after " << r.steps_done << " steps";
    const std::size_t n = r.fz.size();
    ForceNoise q[4];
    for (int k = 0; k < 4; ++k) q[k] = force_noise(r, k * n / 4, (k + 1) * n / 4, std::abs(sp.drive));
    const double u = std::abs(mean_of(r.uz, 3 * n / 4, n));
    if (u_ref == 0.0) u_ref = u;
    std::printf("[ settling, long ] tau %.2f rho %.2f: u %.4e (%+.2f %% of rho 2), z %.2f -> %.2f, F %.4f F_drive, "
                "dF/F rms by quarter %.4f %.4f %.4f %.4f, max last %.4f (events %.0f %%)\n",
                tau, rho, u, 100.0 * (u / u_ref - 1.0), sp.x0[2], r.z.back(),
                std::abs(mean_of(r.fz, 3 * n / 4, n) / sp.drive), q[0].rms, q[1].rms, q[2].rms, q[3].rms,
                q[3].max, 100.0 * q[3].event_steps);
    std::fflush(stdout);
    EXPECT_LT(q[3].rms, 1.5 * q[2].rms + 1e-4) << "rho " << rho << " tau " << tau;
    EXPECT_LT(q[3].rms, 0.01) << "rho " << rho << " tau " << tau;
    EXPECT_NEAR(u / u_ref, 1.0, 0.02) << "rho " << rho << " tau " << tau;
  }
}

TEST(ParticlesSettlingLong, MatrixTau055) { matrix(0.55); }
TEST(ParticlesSettlingLong, MatrixTau060) { matrix(0.6); }

}    // namespace
}    // namespace lbfs::test
