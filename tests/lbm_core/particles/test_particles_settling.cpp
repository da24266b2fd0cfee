// Settling bounce-back spheres near neutral buoyancy (issue 14, item 1): stability and force
// noise of the implicit coupling, terminal velocities.
#include "settling_scenario.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cmath>
#include <cstdlib>
#include <string>

namespace lbfs::test {
namespace {

constexpr double kRelease = 5.0;
constexpr double kShortNoise = 0.02;
constexpr double kStokesSteps = 6000;

double env(const char *name, double dflt)
{
  const char *v = std::getenv(name);
  return v ? std::atof(v) : dflt;
}

// Diagnosis, not run by ctest: --gtest_also_run_disabled_tests --gtest_filter=*Diag* with
// LBFS_DIAG=1 and the LBFS_* variables below choosing the case (the numbers in the docs).
TEST(ParticlesSettlingDiag, DISABLED_Print)
{
  if (!std::getenv("LBFS_DIAG")) GTEST_SKIP() << "set LBFS_DIAG=1";
  SettleSpec sp;
  sp.n[0] = sp.n[1] = static_cast<int>(env("LBFS_L", 24));
  sp.n[2] = static_cast<int>(env("LBFS_H", 36));
  sp.radius = env("LBFS_R", 3.0);
  sp.rho_s = env("LBFS_RHO", 2.0);
  sp.tau = env("LBFS_TAU", 0.55);
  sp.drive = env("LBFS_DRIVE", -2e-3);
  sp.steps = static_cast<int>(env("LBFS_STEPS", 3000));
  sp.options.constant_volume = env("LBFS_CV", 0) != 0;
  sp.options.load_release_steps = env("LBFS_REL", 1.0);
  sp.options.refill_nonequilibrium = env("LBFS_NEE", 0) != 0;
  sp.implicit = env("LBFS_IMPL", 1) != 0;
  sp.liquid_gravity = env("LBFS_G", 0) != 0;
  sp.g = env("LBFS_G", 0);
  const SettleRun r = settle(sp);
  const std::size_t n = r.fz.size();
  const double scale = std::abs(sp.liquid_gravity ? (sp.rho_s - 1) * r.volume * sp.g : sp.drive);
  std::printf("finite %d steps %d lattice volume %lld (V %.2f)\n", r.finite, r.steps_done, r.lattice_volume, r.volume);
  for (std::size_t q = 0; q < 4; ++q) {
    const std::size_t a = q * n / 4, b = (q + 1) * n / 4;
    const ForceNoise fn = force_noise(r, a, b, scale);
    SettleRun link = r;
    for (std::size_t k = 0; k < n; ++k) link.fz[k] -= r.swept_z[k];
    const ForceNoise ln = force_noise(link, a, b, scale);
    std::printf("quarter %zu: F %.5e (/scale %.4f) u %.5e | dF rms %.4f max %.4f | link-only rms %.4f max %.4f | events %.3f\n",
                q, mean_of(r.fz, a, b), mean_of(r.fz, a, b) / scale, mean_of(r.uz, a, b), fn.rms, fn.max, ln.rms,
                ln.max, fn.event_steps);
  }
  if (std::getenv("LBFS_DUMP")) {
    FILE *f = std::fopen(std::getenv("LBFS_DUMP"), "w");
    for (std::size_t k = 0; k < n; ++k)
      std::fprintf(f, "%zu %.10e %.10e %.10e %.10e %d\n", k, r.fz[k], r.swept_z[k], r.uz[k], r.z[k], r.events[k] - r.uncovered[k] + 1000 * r.uncovered[k]);
    std::fclose(f);
  }
}

// Expected speed of a sphere pulled by F through a periodic cube of side L (Hasimoto's drag
// F = 6 pi mu a U K(L/a), U relative to the liquid's mean velocity, superficial).
double hasimoto_speed(double force, double tau, double a, double l)
{
  const double mu = (tau - 0.5) / 3.0;
  return std::abs(force) / (6.0 * M_PI * mu * a * hasimoto_k(l / a));
}


// The quiet coupling (constant lattice volume, non-equilibrium refill, loads released over
// kRelease steps); the tests below measure it.
MovingSphereOptions fix_options()
{
  MovingSphereOptions o;
  o.constant_volume = true;
  o.refill_nonequilibrium = true;
  o.load_release_steps = kRelease;
  return o;
}

// Short version of the matrix (the 20 000-step one is ParticlesSettlingLong): a sphere
// of radius 3 in a closed 24 x 24 x 36 box of liquid, rho_s/rho_f = 0.5, 1, 1.16, 2 at tau = 0.55
// and 0.6 (and 10, see below), driven by the same excess weight F = 3e-3 (down; up for 0.5; for
// 1, whose own excess weight is zero, F is an applied pull, so that its net force has the same
// drag scale), 3000 steps. Expected: no growth -- the step-to-step force change of the last
// quarter at most that of the third quarter plus 50 % --; that change below NOISE of F (rms);
// and one terminal speed for all inertias (the steady drag does not depend on the body's mass)
// to 3 %. rho_s = 10 (g = F / (9 V) = 2.9e-6) at tau = 0.6 only: its approach time
// M / (6 pi mu a K) is ~400 steps there but ~800 at tau = 0.55, where 3000 steps end at 96 % of
// the terminal drag (that case is in ParticlesSettlingLong).
TEST(ParticlesSettling, ShortMatrixStableQuietAndOneTerminalSpeed)
{
  for (double tau : {0.55, 0.6}) {
    double u_ref = 0.0;
    for (double rho : {2.0, 1.16, 1.0, 0.5, 10.0}) {
      if (rho == 10.0 && tau < 0.6) continue;
      SettleSpec sp;
      sp.rho_s = rho;
      sp.tau = tau;
      sp.drive = rho < 1.0 ? 3e-3 : -3e-3;
      sp.options = fix_options();
      const SettleRun r = settle(sp);
      ASSERT_TRUE(r.finite) << "rho " << rho << " tau " << tau << " after " << r.steps_done << " steps";
      EXPECT_EQ(r.lattice_volume, std::llround(r.volume));    // constant_volume: round(4/3 pi R^3)
      const std::size_t n = r.fz.size();
      const ForceNoise q3 = force_noise(r, n / 2, 3 * n / 4, std::abs(sp.drive));
      const ForceNoise q4 = force_noise(r, 3 * n / 4, n, std::abs(sp.drive));
      const double u = std::abs(mean_of(r.uz, 3 * n / 4, n));
      if (u_ref == 0.0) u_ref = u;
      std::printf("[ settling, short ] tau %.2f rho %.2f: u %.4e (%+.2f %% of rho 2), F %.4f F_drive, "
                  "dF/F rms %.4f %.4f max %.4f (events in %.0f %% of steps)\n",
                  tau, rho, u, 100.0 * (u / u_ref - 1.0), std::abs(mean_of(r.fz, 3 * n / 4, n) / sp.drive),
                  q3.rms, q4.rms, q4.max, 100.0 * q4.event_steps);
      EXPECT_LT(q4.rms, 1.5 * q3.rms + 1e-4) << "rho " << rho << " tau " << tau;
      EXPECT_LT(q4.rms, kShortNoise) << "rho " << rho << " tau " << tau;
      EXPECT_NEAR(u / u_ref, 1.0, 0.03) << "rho " << rho << " tau " << tau;
    }
  }
}

TEST(ParticlesSettling, OptionsAreValidated)
{
  MovingSphereOptions o;
  o.load_release_steps = 0.5;
  EXPECT_THROW(o.validate(), Error);
  o.load_release_steps = 1.0;
  o.uncovered_interface_fill = 1.5;
  EXPECT_THROW(o.validate(), Error);
}

// Terminal velocity at low Reynolds number against Stokes-Hasimoto: the sphere (radius 3, rho_s
// 1.16) pulled by F = 1e-3 through a periodic 30^3 cube whose liquid carries the counter force
// -F/(L^3 - V) (so the system's momentum is constant, Hasimoto's set-up). The speed relative to
// the liquid's mean, times (1 - V/L^3) (superficial), must match F/(6 pi mu a K(L/a)) with the
// nominal a = 3 to 5 % (the bounce-back sphere's hydrodynamic radius differs from a by a few
// per cent: ParticlesDrag.BounceBackSphereHasimoto). Re = 2 a U/nu ~ 0.2.
TEST(ParticlesSettling, TerminalSpeedMatchesStokesHasimoto)
{
  for (double tau : {0.55, 0.6}) {
    SettleSpec sp;
    sp.n[0] = sp.n[1] = sp.n[2] = 30;
    for (FaceType &f : sp.faces) f = FaceType::kPeriodic;
    sp.rho_s = 1.16;
    sp.tau = tau;
    sp.drive = -1e-3;
    sp.counter_force = true;
    sp.steps = static_cast<int>(kStokesSteps);
    sp.options = fix_options();
    const SettleRun r = settle(sp);
    ASSERT_TRUE(r.finite);
    const std::size_t n = r.fz.size();
    double rel = 0.0;
    for (std::size_t k = 3 * n / 4; k < n; ++k) rel += r.uz[k] - r.ufluid_z[k];
    rel = std::abs(rel) / static_cast<double>(n - 3 * n / 4) * (1.0 - r.volume / 27000.0);
    const double expect = hasimoto_speed(sp.drive, tau, sp.radius, 30.0);
    std::printf("[ settling, Stokes-Hasimoto ] tau %.2f: U_rel %.5e expected %.5e (%+.2f %%), Re %.3f\n", tau,
                rel, expect, 100.0 * (rel / expect - 1.0), 2.0 * sp.radius * rel / ((tau - 0.5) / 3.0));
    EXPECT_NEAR(rel / expect, 1.0, 0.05) << "tau " << tau;
  }
}

// Excess-weight mode against gravity on the liquid, in a shallow closed box (24^3, radius 3,
// tau = 0.6) where both are valid: rho_s = 2 and 4, hydrostatic density range 3 g H = 1.3e-3 and
// 4e-4. Gravity mode: liquid gravity g, the body's whole weight rho_s V g, its buoyancy from the
// lattice pressure; excess-weight mode: no liquid gravity, the body pulled by (rho_s - 1) V g.
// The terminal speeds must agree to 2 % (the bound). Nearer neutral buoyancy the
// gravity mode is the inaccurate one: the lattice buoyancy of the voxel sphere is a fraction of
// a per cent off rho g V, which at rho_s = 1.16 is 8.5 % of the excess weight (measured: the
// gravity mode settles 8.5 % faster; docs/fix_lb_freesurface.md).
TEST(ParticlesSettling, ExcessWeightModeMatchesGravityOnLiquid)
{
  for (double rho : {2.0, 4.0}) {
    SettleSpec sp;
    sp.n[0] = sp.n[1] = sp.n[2] = 24;
    sp.rho_s = rho;
    sp.tau = 0.6;
    sp.steps = 3000;
    sp.options = fix_options();
    const double vol = 4.0 / 3.0 * M_PI * 27.0;
    sp.drive = -2e-3;
    sp.x0[0] = 11.63;
    sp.x0[1] = 11.26;
    sp.x0[2] = 15.89;
    const SettleRun ex = settle(sp);
    sp.liquid_gravity = true;
    sp.g = -sp.drive / ((rho - 1.0) * vol);
    const SettleRun gr = settle(sp);
    ASSERT_TRUE(ex.finite && gr.finite);
    const std::size_t n = ex.fz.size();
    const double ue = mean_of(ex.uz, 3 * n / 4, n), ug = mean_of(gr.uz, 3 * n / 4, n);
    std::printf("[ settling, excess weight ] rho %.2f: u %.5e (excess weight) %.5e (gravity, 3gH %.1e): %+.2f %%\n",
                rho, ue, ug, 3.0 * sp.g * 24, 100.0 * (ue / ug - 1.0));
    EXPECT_NEAR(ue / ug, 1.0, 0.02) << "rho " << rho;
  }
}

}    // namespace
}    // namespace lbfs::test
