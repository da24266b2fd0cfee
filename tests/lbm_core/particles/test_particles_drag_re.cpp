// Drag of a bounce-back sphere at finite Reynolds number against Schiller-Naumann (issue 14).
#include "drag_re_scenario.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace lbfs::test {
namespace {

double env(const char *name, double dflt)
{
  const char *v = std::getenv(name);
  return v ? std::atof(v) : dflt;
}

void print(const char *tag, const StreamSpec &sp, const StreamRun &r)
{
  const double nu = (sp.tau - 0.5) / 3.0;
  const double cd = r.force / (0.5 * r.u_inf * r.u_inf * M_PI * sp.radius * sp.radius);
  const double re = 2.0 * sp.radius * r.u_inf / nu;
  const double u_sn = schiller_naumann_speed(r.force, sp.radius, nu);
  std::printf("[ drag, Re ] %s lx %d lt %d R %.1f tau %.2f: steps %d (change %.1e) U %.5e U_inf %.5e Re %.2f "
              "F %.5e C_D %.4f SN %.4f (%+.2f %%) U_SN(F) %.5e (U_inf/U_SN %+.2f %%) lift %.1e\n",
              tag, sp.lx, sp.lt, sp.radius, sp.tau, r.steps, r.change, r.u, r.u_inf, re, r.force, cd,
              schiller_naumann_cd(re), 100.0 * (cd / schiller_naumann_cd(re) - 1.0), u_sn,
              100.0 * (r.u_inf / u_sn - 1.0), r.lift);
  std::fflush(stdout);
}

// Diagnosis, not run by ctest: --gtest_also_run_disabled_tests --gtest_filter=*Diag* with
// LBFS_DIAG=1 and the LBFS_* variables below.
TEST(ParticlesDragReDiag, DISABLED_Print)
{
  if (!std::getenv("LBFS_DIAG")) GTEST_SKIP() << "set LBFS_DIAG=1";
  StreamSpec sp;
  sp.lx = static_cast<int>(env("LBFS_LX", sp.lx));
  sp.lt = static_cast<int>(env("LBFS_LT", sp.lt));
  sp.radius = env("LBFS_R", sp.radius);
  sp.tau = env("LBFS_TAU", sp.tau);
  sp.re = env("LBFS_RE", sp.re);
  sp.fringe = static_cast<int>(env("LBFS_FRINGE", sp.fringe));
  sp.fringe_max = env("LBFS_FMAX", sp.fringe_max);
  sp.upstream = static_cast<int>(env("LBFS_UP", sp.upstream));
  sp.max_steps = static_cast<int>(env("LBFS_STEPS", sp.max_steps));
  sp.window = static_cast<int>(env("LBFS_WINDOW", sp.window));
  sp.free_rho = env("LBFS_FREE_RHO", 0.0);
  sp.hold = env("LBFS_HOLD", 0.0);
  const StreamRun r = stream_drag(sp);
  print("diag", sp, r);
  if (sp.free_rho > 0.0) {
    const double u_sn = schiller_naumann_speed(sp.hold, sp.radius, (sp.tau - 0.5) / 3.0);
    std::printf("[ drag, Re ] free body rho_s %.2f held by %.5e: v %.4e (%+.2f %% of U), U - v %.5e, "
                "against U_SN(hold) %+.2f %%\n", sp.free_rho, sp.hold, r.v, 100.0 * r.v / r.u, r.u_inf - r.v,
                100.0 * ((r.u_inf - r.v) / u_sn - 1.0));
  }
}

// Terminal velocity against Schiller-Naumann at Re = 2 a U / nu = 10 (tau 0.6, U = 1/30) and
// 30 (tau 0.55, U = 0.05; Mach 0.058 and 0.087): a fixed sphere of radius 5 in the fringe-fed
// stream of drag_re_scenario.h (168 cells long, the sphere 16 a behind the fringe, 13 a of wake
// before it) at three cross-sections lt^2 = 48^2, 64^2, 96^2 (lt/a = 9.6-19). The quantity is
// d = U / U_SN(F) - 1: the free stream against the speed at which Schiller-Naumann gives the
// measured drag F, i.e. the terminal velocity of a sphere of excess weight F against the
// predicted one. The transverse images confine the sphere: a blockage of order 1/lt^2 to
// leading order (Maskell's wake blockage, the stream around the sphere faster by
// C_D pi a^2 / (4 lt^2); Maskell 1963, ARC R&M 3400), so d is fitted as d_inf + B / lt^2.
// Expected: each run steady (two 500-step windows' mean drag within 2e-4); d rising with lt
// (confinement slows the sphere); the fit within 0.3 % of each size (the law holds over the
// sizes, so the extrapolation is measured); d_inf within 5 % (the bound; the
// Schiller-Naumann curve itself lies 2.5 % and 3.8 % below the standard drag curve of Clift,
// Grace & Weber 1978, Table 5.2, in C_D at these Re). The 1/lt^2 extrapolation of the two
// largest sizes and d(96) bracket d_inf for any confinement decaying at least as fast; both
// are printed (docs/lbm_core_particles.md).
void schiller_naumann(double re, double tau)
{
  const int sizes[3] = {48, 64, 96};
  double x[3], d[3];
  for (int k = 0; k < 3; ++k) {
    StreamSpec sp;
    sp.re = re;
    sp.tau = tau;
    sp.lt = sizes[k];
    const StreamRun r = stream_drag(sp);
    ASSERT_TRUE(r.finite) << "Re " << re << " lt " << sp.lt;
    print("SN", sp, r);
    EXPECT_LT(r.change, sp.steady) << "Re " << re << " lt " << sp.lt << " not steady";
    x[k] = 1.0 / (static_cast<double>(sp.lt) * sp.lt);
    d[k] = r.u_inf / schiller_naumann_speed(r.force, sp.radius, (tau - 0.5) / 3.0) - 1.0;
  }
  // Least-squares line d = d_inf + B x.
  double mx = 0.0, md = 0.0;
  for (int k = 0; k < 3; ++k) {
    mx += x[k] / 3.0;
    md += d[k] / 3.0;
  }
  double sxx = 0.0, sxd = 0.0;
  for (int k = 0; k < 3; ++k) {
    sxx += (x[k] - mx) * (x[k] - mx);
    sxd += (x[k] - mx) * (d[k] - md);
  }
  const double b = sxd / sxx, d_inf = md - b * mx;
  double worst = 0.0;
  for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(d_inf + b * x[k] - d[k]));
  std::printf("[ drag, Re ] Re %.0f: U/U_SN - 1 = %+.2f %% %+.2f %% %+.2f %% (lt 48, 64, 96) -> %+.2f %% + %.0f / lt^2, "
              "fit residual %.2f %%\n",
              re, 100.0 * d[0], 100.0 * d[1], 100.0 * d[2], 100.0 * d_inf, 100.0 * b, 100.0 * worst);
  const double upper = d[2] + (d[2] - d[1]) * x[2] / (x[1] - x[2]);
  std::printf("[ drag, Re ] Re %.0f: bracket [%+.2f %%, %+.2f %%] (d at lt 96, 1/lt^2 from lt 64 and 96)\n", re,
              100.0 * d[2], 100.0 * upper);
  EXPECT_LT(d[0], d[1]) << "Re " << re;
  EXPECT_LT(d[1], d[2]) << "Re " << re;
  EXPECT_LT(worst, 0.003) << "Re " << re;
  EXPECT_NEAR(d_inf, 0.0, 0.05) << "Re " << re;
}

// The same drag on a moving body: at Re 10, lt = 48, a free sphere (rho_s = 2, the fix's
// integration and quiet coupling) held against the stream by the fixed sphere's drag F must
// hover: its drift v = U - U_rel, the change of terminal velocity between the fixed and the
// moving bounce-back sphere, below 1.5 % of U (the settling matrices' one-speed bound is 2 %).
// Steady: its mean load equals F to 0.1 %.
TEST(ParticlesDragRe, FreeSphereHoversAtFixedSphereDrag)
{
  StreamSpec sp;
  sp.lt = 48;
  const StreamRun fixed = stream_drag(sp);
  ASSERT_TRUE(fixed.finite);
  sp.free_rho = 2.0;
  sp.hold = fixed.force;
  sp.max_steps = 5000;
  const StreamRun r = stream_drag(sp);
  ASSERT_TRUE(r.finite);
  std::printf("[ drag, Re ] free sphere held by F = %.5e: v %+.2f %% of U, load %.5e (%+.3f %%)\n", sp.hold,
              100.0 * r.v / r.u, r.force, 100.0 * (r.force / sp.hold - 1.0));
  EXPECT_NEAR(r.force / sp.hold, 1.0, 1e-3);
  EXPECT_LT(std::abs(r.v / r.u), 0.015);
}

TEST(ParticlesDragRe, SchillerNaumannRe10) { schiller_naumann(10.0, 0.6); }
TEST(ParticlesDragRe, SchillerNaumannRe30) { schiller_naumann(30.0, 0.55); }

}    // namespace
}    // namespace lbfs::test
