// Momentum balance of direct-forced grains in fix lb/freesurface (convention physical, the
// default; issue "coupled suspension physics"): buoyancy of the immersed part and the
// interior-fluid correction of Uhlmann (2005) / Kempe & Froehlich (2012). Each test against an
// independent expectation: rest of a density-matched grain, Stokes-Hasimoto settling with the
// driving (rho_p - rho_f) V g, and the added-mass start a = F / (m_p + rho_f V / 2).
#include "lammps_instance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using lbfs_test::Instance;

namespace {

// A closed tank w x w x 7 (dx 0.2), nu = 1, liquid 6 deep, gravity 1 on the liquid and (fix
// gravity) on the grains: the new user's input of the issue.
std::vector<std::string> tank(const std::string &w)
{
  return {"units lj", "atom_style sphere", "atom_modify map array", "boundary f f f",
          "region box block 0 " + w + " 0 " + w + " 0 7", "create_box 1 box", "timestep 1e-3"};
}
std::string tank_fix(const std::string &extra)
{
  return "fix lb all lb/freesurface dx 0.2 nu 1.0 density 1.0 gravity 0 0 -1 fill_height 6 "
         "coupled_group g " +
         extra;
}

// Largest speed of the atoms after `steps`, in units of u* = sqrt(2 g a_min).
double max_speed(Instance &lmp, int natoms, double a_min)
{
  double vmax = 0.0;
  for (int i = 0; i < natoms; ++i) {
    double v2 = 0.0;
    for (int k = 0; k < 3; ++k) v2 += std::pow(lmp.atom3("v", i, k), 2);
    vmax = std::max(vmax, std::sqrt(v2));
  }
  return vmax / std::sqrt(2.0 * a_min);
}

} // namespace

// A density-matched grain (radius 1 = 5 cells) at rest in resting liquid stays at rest: net
// force (m_p - rho_f V) g = 0. Tolerance 1e-3 u* (the issue's); the authors' convention, with
// the same gravity on the grain, lets it sink (so the test can tell them apart).
TEST(FixLBCoupling, DensityMatchedGrainStaysAtRest)
{
  double v_phys = 0.0, vz_auth = 0.0;
  for (const char *conv : {"physical", "authors"}) {
    Instance lmp;
    lmp.cmds(tank("4.4"));
    lmp.cmds({"create_atoms 1 single 2.2 2.2 3.0", "set atom 1 diameter 2.0 density 1.0",
              "group g id 1"});
    lmp.cmd(tank_fix(std::string("convention ") + conv));
    lmp.cmds({"fix grav all gravity 1.0 vector 0 0 -1", "fix nve all nve/sphere", "run 3000"});
    if (std::string(conv) == "physical") {
      v_phys = max_speed(lmp, 1, 1.0);
      // Buoyancy output (f_lb[32]) = rho_f V g exactly when fully immersed.
      EXPECT_NEAR(lmp.fixv("lb", 32), 4.0 / 3.0 * M_PI, 1e-12);
    } else {
      vz_auth = lmp.atom3("v", 0, 2) / std::sqrt(2.0);
    }
  }
  std::printf("[ neutral grain ] |v| = %.3e u* (physical); v_z = %.4f u* (authors)\n", v_phys,
              vz_auth);
  EXPECT_LT(v_phys, 1e-3);
  EXPECT_LT(vz_auth, -0.03);
}

// 27 density-matched grains (radius 0.6 = 3 cells) in a 3 x 3 x 3 cluster, gaps of 0.2 (one
// cell), stay at rest: |v| < 1e-3 u* with u* = sqrt(2 g a_min), a_min = 0.6.
TEST(FixLBCoupling, DensityMatchedClusterStaysAtRest)
{
  Instance lmp;
  lmp.cmds(tank("5.2"));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        lmp.cmd("create_atoms 1 single " + std::to_string(1.2 + 1.4 * i) + " " +
                std::to_string(1.2 + 1.4 * j) + " " + std::to_string(1.6 + 1.4 * k));
  lmp.cmds({"set group all diameter 1.2 density 1.0", "group g type 1"});
  lmp.cmd(tank_fix(""));
  lmp.cmds({"fix grav all gravity 1.0 vector 0 0 -1", "fix nve all nve/sphere", "run 3000"});
  const double v = max_speed(lmp, 27, 0.6);
  std::printf("[ neutral cluster ] max |v| = %.3e u*\n", v);
  EXPECT_LT(v, 1e-3);
}

// Settling in a periodic cube (L = 15 cells, a = 3 cells, tau = 1.2) with gravity g on the
// grain and the liquid, the mixture's weight carried by a mean pressure gradient: the liquid
// gets g (1 - rho_mix/rho_f), the grain m_p g plus the pressure gradient's force rho_mix V g
// (fix addforce); with the fix's buoyancy the grain is driven by (rho_p - rho_f) V g = 40 in
// total, of which the mean pressure gradient takes (rho_mix - rho_f) V g.
// Expected: Stokes drag with Hasimoto's factor, as in FixLBFreeSurface's settling test (the
// surface-drag radius a_h = 2.529 cells of ParticlesDrag.DirectForcedSphereHasimoto, same
// relative-velocity correction), within 5 %.
// rho_p = 0.5 is a light grain that rises at the same speed.
class SettlingAtDensity : public ::testing::TestWithParam<double> {};

TEST_P(SettlingAtDensity, TerminalVelocityFromExcessWeight)
{
  const double rho_p = GetParam(), L = 3.0, a = 0.6, V = 4.0 / 3.0 * M_PI * a * a * a;
  const double drive = 40.0, g = drive / (std::fabs(rho_p - 1.0) * V);
  const double rho_mix = 1.0 + (rho_p - 1.0) * V / (L * L * L);
  Instance lmp;
  lmp.cmds({"units lj", "atom_style sphere", "atom_modify map array", "boundary p p p",
            "region box block 0 3 0 3 0 3", "create_box 1 box", "timestep 1e-3",
            "create_atoms 1 single 1.54 1.48 1.53",
            "set atom 1 diameter 1.2 density " + std::to_string(rho_p), "group g id 1"});
  lmp.cmd("fix lb all lb/freesurface dx 0.2 tau 1.2 density 1.0 gravity 0 0 " +
          std::to_string(-g * (1.0 - rho_mix)) + " coupled_group g");
  lmp.cmds({"fix grav g gravity " + std::to_string(g) + " vector 0 0 -1",
            "fix dpdz g addforce 0 0 " + std::to_string(rho_mix * V * g),
            "fix nve g nve/sphere", "variable vz equal vz[1]",
            "fix av all ave/time 1 2000 3000 v_vz f_lb[3]", "run 3000"});
  const double up = std::fabs(lmp.fixv("av", 1));
  const double sign = lmp.fixv("av", 1) < 0 ? -1.0 : 1.0;
  const double mu = (1.2 - 0.5) / 3.0 * 0.04 / 1e-3, ah = 2.529 * 0.2;
  const double c = 4.0 * M_PI / 3.0 * std::pow(ah / L, 3);
  const double k = 1.0 / (1.0 - 1.7601 * std::cbrt(c) + c - 1.5593 * c * c +
                          3.9799 * std::pow(c, 8.0 / 3.0) - 3.0734 * std::pow(c, 10.0 / 3.0));
  const double mp = rho_p * V;
  // Hasimoto's force per sphere is what the mean pressure gradient balances, (rho_p - rho_mix)
  // V g = drive (1 - V/L^3); U_rel is the superficial velocity of the liquid outside the sphere
  // relative to it, from zero momentum of grain + outside liquid (the slaved interior fluid is
  // not the grain's): U_rel = U_p (1 - V/L^3 + m_p/(rho_f L^3)).
  const double l3 = L * L * L;
  const double expected =
      drive * (1.0 - V / l3) / (6.0 * M_PI * mu * ah * k) / (1.0 - V / l3 + mp / l3);
  std::printf("[ settling rho_p %.2f ] U_p %.6f expected %.6f (%.2f %%), Re %.3f\n", rho_p, up,
              expected, 100.0 * (up / expected - 1.0), up * 1.2 / mu);
  EXPECT_EQ(sign, rho_p > 1.0 ? -1.0 : 1.0);
  EXPECT_NEAR(up / expected, 1.0, 0.05);
}

INSTANTIATE_TEST_SUITE_P(Densities, SettlingAtDensity, ::testing::Values(0.5, 1.5, 2.0, 4.0));

// Added mass: a grain (radius 1 = 5 cells) pulled from rest by a constant force F in a
// quiescent liquid without gravity (6 x 6 x 8 box, tau 0.6) obeys Maxey-Riley's start,
//     F = m_eff dv/dt + c_S v + c_B int_0^t (dv/ds) / sqrt(t - s) ds,
// with m_eff = m_p + C rho_f V: the interior fluid must not count. The three coefficients are
// fitted by least squares to the measured v(t) over steps 10-100 (after the acoustic start,
// R / c_s = 9 LB steps; the Basset term is as large as the added-mass term here, so it has to
// be fitted, not neglected). Expected C = 1/2 for an unbounded liquid; the box (volume
// fraction 2 %) raises it by a few per cent. Tolerance 10 % on m_eff (the issue's). The
// authors' convention, same run, must show m_eff larger by the interior mass rho_f V (20 %).
namespace {

double fitted_inertia(double rho_p, const char *conv)
{
  const double V = 4.0 / 3.0 * M_PI, F = 2.0 * (rho_p + 0.5) * V, dt = 1e-3;
  Instance lmp;
  lmp.cmds({"units lj", "atom_style sphere", "atom_modify map array", "boundary p p f",
            "region box block 0 6 0 6 0 8", "create_box 1 box", "timestep 1e-3",
            "create_atoms 1 single 3.1 3.05 4.0",
            "set atom 1 diameter 2.0 density " + std::to_string(rho_p), "group g id 1"});
  lmp.cmd(std::string("fix lb all lb/freesurface dx 0.2 tau 0.6 density 1.0 coupled_group g "
                      "convention ") +
          conv);
  lmp.cmds({"fix pull g addforce 0 0 " + std::to_string(-F), "fix nve g nve/sphere", "run 0"});
  std::vector<double> v{0.0};
  for (int k = 0; k < 101; ++k) {
    lmp.cmd("run 1 pre no post no");
    v.push_back(-lmp.atom3("v", 0, 2));
  }
  // Rows k = 10..100: [dv/dt (central), v, Basset integral (midpoint rule)] . c = F.
  double M[3][3] = {{0}}, r[3] = {0};
  for (int k = 10; k <= 100; ++k) {
    double basset = 0.0;
    for (int j = 0; j < k; ++j) basset += (v[j + 1] - v[j]) / std::sqrt((k - j - 0.5) * dt);
    const double row[3] = {(v[k + 1] - v[k - 1]) / (2 * dt), v[k], basset};
    for (int i = 0; i < 3; ++i) {
      r[i] += row[i] * F;
      for (int j = 0; j < 3; ++j) M[i][j] += row[i] * row[j];
    }
  }
  // Cramer's rule for the first unknown, m_eff.
  auto det = [](double A[3][3]) {
    return A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) -
           A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
           A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
  };
  double N[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) N[i][j] = j == 0 ? r[i] : M[i][j];
  return det(N) / det(M) / V; // in units of rho_f V
}

} // namespace

class AddedMassAtDensity : public ::testing::TestWithParam<double> {};

TEST_P(AddedMassAtDensity, InertiaIsParticlePlusHalfTheDisplacedMass)
{
  const double rho_p = GetParam();
  const double phys = fitted_inertia(rho_p, "physical"), auth = fitted_inertia(rho_p, "authors");
  std::printf("[ added mass rho_p %.1f ] m_eff = %.3f rho_f V (expected %.2f); authors' "
              "convention %.3f (difference %.3f, expected 1)\n",
              rho_p, phys, rho_p + 0.5, auth, auth - phys);
  EXPECT_NEAR(phys / (rho_p + 0.5), 1.0, 0.10);
  EXPECT_NEAR(auth - phys, 1.0, 0.20);
}

INSTANTIATE_TEST_SUITE_P(Densities, AddedMassAtDensity, ::testing::Values(1.0, 4.0));

// md_substeps n: the fluid advances once every n MD steps with Delta t_LB = n Delta t_MD and
// the hydrodynamic forces are held in between, so a run with Delta t_MD = 1e-3/4 and
// md_substeps 4 sees the same lattice (same tau, same lattice gravity) as a run with Delta t =
// 1e-3: the terminal velocity of the periodic settling set-up must agree to 0.5 % (the MD
// integration of a grain at Re 0.03 differs only at O(Delta t)); the fluid mass (lattice units
// x rho_f dx^3) is the same in both, i.e. the same lattice was built.
TEST(FixLBCoupling, MdSubstepsKeepTheFluidStep)
{
  double u[2] = {0, 0}, mass[2] = {0, 0};
  for (int n : {1, 4}) {
    Instance lmp;
    const double dt = 1e-3 / n;
    lmp.cmds({"units lj", "atom_style sphere", "atom_modify map array", "boundary p p p",
              "region box block 0 3 0 3 0 3", "create_box 1 box",
              "timestep " + std::to_string(dt), "create_atoms 1 single 1.54 1.48 1.53",
              "set atom 1 diameter 1.2 density 2.0", "group g id 1"});
    const double vol = 4.0 / 3.0 * M_PI * 0.216;
    lmp.cmd("fix lb all lb/freesurface dx 0.2 tau 1.2 density 1.0 gravity 0 0 " +
            std::to_string(40.0 / (27.0 - vol)) + " coupled_group g md_substeps " +
            std::to_string(n));
    lmp.cmds({"fix push g addforce 0 0 -40", "fix nve g nve/sphere", "variable vz equal vz[1]",
              "fix av all ave/time 1 " + std::to_string(500 * n) + " " + std::to_string(2000 * n) +
                  " v_vz f_lb[3]",
              "run " + std::to_string(2000 * n)});
    u[n == 4] = lmp.fixv("av", 1);
    mass[n == 4] = lmp.fixv("lb", 25); // the same liquid in both runs
  }
  std::printf("[ md_substeps ] U(1) %.6f U(4) %.6f (%.3f %%)\n", u[0], u[1],
              100.0 * (u[1] / u[0] - 1.0));
  EXPECT_LT(u[0], -0.1);
  EXPECT_NEAR(u[1] / u[0], 1.0, 5e-3);
  EXPECT_NEAR(mass[1] / mass[0], 1.0, 1e-12);
}

// Per-atom columns 7-12 (stresslet) in LAMMPS units: a grain translating at U through liquid at
// rest (periodic box, no gravity, convention authors: the node forcing alone). In the first
// fluid step u_f = 0 at every node, so each node inside the grain pushes on it with
// F = -rho_f dx^3 U / dt, and S = -sum r (x) F = rho_f dx^3 / dt (sum r) (x) U with r the node
// positions (cell centres boxlo + (i + 1/2) dx) relative to the centre, enumerated here; the
// grain sits off the lattice so sum r != 0. Columns 1-3 give N of those forces. Round-off only.
TEST(FixLBCoupling, StressletColumnsOfTranslatingGrain)
{
  Instance lmp;
  const double dx = 0.2, dt = 1e-3, c[3] = {1.53, 1.47, 1.61}, a = 0.5, U[3] = {0.1, -0.05, 0.08};
  lmp.cmds({"units lj", "atom_style sphere", "atom_modify map array", "boundary p p p",
            "region box block 0 3 0 3 0 3", "create_box 1 box", "timestep 1e-3",
            "create_atoms 1 single 1.53 1.47 1.61", "set atom 1 diameter 1.0 density 1.0",
            "group g id 1", "velocity g set 0.1 -0.05 0.08",
            "fix lb all lb/freesurface dx 0.2 tau 1.2 density 1.0 gravity 0 0 0 coupled_group g "
            "convention authors",
            "run 1"});    // no integrator: the grain stays at c with velocity U
  double r1[3] = {0, 0, 0};
  int n = 0;
  for (int i = 0; i < 15; ++i)
    for (int j = 0; j < 15; ++j)
      for (int k = 0; k < 15; ++k) {
        const double r[3] = {(i + 0.5) * dx - c[0], (j + 0.5) * dx - c[1], (k + 0.5) * dx - c[2]};
        if (!(r[0] * r[0] + r[1] * r[1] + r[2] * r[2] < a * a)) continue;
        ++n;
        for (int d = 0; d < 3; ++d) r1[d] += r[d];
      }
  auto **h = static_cast<double **>(lammps_extract_fix(lmp.handle, "lb", 1, 2, 0, 0));
  ASSERT_NE(h, nullptr);
  const double q = 1.0 * dx * dx * dx / dt;
  const int A[6] = {0, 1, 2, 0, 0, 1}, B[6] = {0, 1, 2, 1, 2, 2};
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(h[0][d], -q * n * U[d], 1e-9 * q * n * 0.1) << d;
  for (int k = 0; k < 6; ++k) {
    const double want = 0.5 * q * (r1[A[k]] * U[B[k]] + r1[B[k]] * U[A[k]]);
    EXPECT_NEAR(h[0][6 + k], want, 1e-9 * q * 0.1 * a) << "column " << 7 + k;
  }
  EXPECT_GT(std::abs(r1[0]) + std::abs(r1[1]) + std::abs(r1[2]), 0.1 * a);    // off-lattice
}
