// Flow tests of the particle coupling (default set, CI-sized).
#include "particle_scenarios.h"

#include <gtest/gtest.h>

#include <cstdio>

namespace lbfs::test {
namespace {

// A sphere moving at constant velocity through a periodic liquid box covers and uncovers cells
// every few steps; M = liquid + pool stays constant to round-off (relative 1e-13).
TEST(ParticlesMass, MovingSphereInLiquidConservesMass)
{
  FluidParams p;
  p.tau = 0.8;
  auto fluid = Fluid::make_local(box(24, 16, 16, FaceType::kPeriodic, FaceType::kPeriodic, FaceType::kPeriodic), p, {2, 1, 1});
  fluid->initialize([](Int3) { return CellInit{}; });
  std::vector<SphereState> s{sphere_at(5.3, 7.6, 8.2, 4.2)};
  s[0].v[0] = 0.05;
  s[0].v[1] = 0.013;
  s[0].omega[2] = 0.004;
  MovingSpheres bb(*fluid);
  bb.set_spheres(s);
  bb.place(*fluid);
  LiquidStepper st(*fluid, Couplings{&bb});
  const double m0 = compensated_mass(*fluid), m0_plain = fluid->total_mass();
  long long covered = 0, uncovered = 0;
  double drift = 0.0, drift_plain = 0.0;
  for (int k = 0; k < 300; ++k) {
    for (int d = 0; d < 3; ++d) s[0].x[d] += s[0].v[d];
    bb.set_spheres(s);
    st.step();
    covered += bb.stats().covered;
    uncovered += bb.stats().uncovered;
    drift = std::max(drift, std::abs(compensated_mass(*fluid) - m0) / m0);
    drift_plain = std::max(drift_plain, std::abs(fluid->total_mass() - m0_plain) / m0_plain);
  }
  std::printf("[ moving sphere in liquid ] covered %lld uncovered %lld drift %.3e (plain sum %.3e)\n",
              covered, uncovered, drift, drift_plain);
  EXPECT_GT(covered, 100);
  EXPECT_GT(uncovered, 100);
  EXPECT_LT(drift, 1e-14);
  EXPECT_LT(drift_plain, 1e-11);
}

// The impactor case: a sphere pushed down through the free surface at constant speed (from the
// gas into the liquid, and out again on the way back up). M = liquid + interface + pool stays
// constant to round-off (relative 1e-12) while cells are covered and uncovered in gas, interface
// and liquid.
TEST(ParticlesMass, SpherePushedThroughSurfaceConservesMass)
{
  FluidParams p;
  p.tau = 0.8;
  p.gravity = {0.0, 0.0, -1e-5};
  auto fluid = Fluid::make_local(box(20, 20, 28, FaceType::kPeriodic, FaceType::kPeriodic, FaceType::kNoSlip), p, {1, 2, 1});
  const int zs = 12;
  fluid->initialize([&](Int3 c) {
    CellInit ci;
    ci.rho = 1.0 + 3.0 * 1e-5 * (zs - c.z);
    ci.type = c.z < zs ? kLiquid : (c.z == zs ? kInterface : kGas);
    ci.fill = 0.5;
    return ci;
  });
  std::vector<SphereState> s{sphere_at(9.7, 10.2, 19.0, 4.5)};
  MovingSpheres bb(*fluid);
  bb.set_spheres(s);
  bb.place(*fluid);
  StepHooks h;
  h.before_stream = [&](Fluid &f) { bb.before_stream(f); };
  FreeSurfaceStepper st(*fluid, {}, h);
  const double m0 = compensated_mass(*fluid), m0_plain = st.initial_mass();
  double drift = 0.0, drift_plain = 0.0;
  long long cov = 0, unl = 0, uni = 0, ung = 0;
  const double speed = 0.04;
  for (int k = 0; k < 500; ++k) {
    s[0].v[2] = k < 250 ? -speed : speed;    // down 10 cells, then back up
    s[0].x[2] += s[0].v[2];
    bb.set_spheres(s);
    st.step();
    cov += bb.stats().covered;
    unl += bb.stats().uncovered_liquid;
    uni += bb.stats().uncovered_interface;
    ung += bb.stats().uncovered_gas;
    drift = std::max(drift, std::abs(compensated_mass(*fluid) - m0) / m0);
    drift_plain = std::max(drift_plain, std::abs(st.stats().mass - m0_plain) / m0_plain);
  }
  std::printf("[ sphere through surface ] covered %lld uncovered liquid %lld interface %lld gas %lld "
              "drift %.3e (stepper's plain sum %.3e)\n", cov, unl, uni, ung, drift, drift_plain);
  EXPECT_GT(cov, 100);
  EXPECT_GT(unl, 10);
  EXPECT_GT(uni + ung, 10);
  EXPECT_LT(drift, 1e-14);
  EXPECT_LT(drift_plain, 1e-11);
}

// The drag tests' common part (a = 3): the drag at L = 15 and 24, a_h calibrated at L = 15, its
// prediction at L = 24; checks the force balance (0.5 %), the rest is each test's.
struct Hasimoto {
  DragResult r1, r2;
  double ah = 0.0, pred = 0.0;
};
Hasimoto hasimoto_run(bool direct_forcing, const char *label)
{
  const double a = 3.0;
  Hasimoto h;
  h.r1 = stokes_drag(15, a, direct_forcing);
  h.r2 = stokes_drag(24, a, direct_forcing);
  h.ah = calibrate_radius(h.r1.f_over, 15);
  h.pred = h.ah * hasimoto_k(24 / h.ah);
  std::printf("[ %s drag ] F/Fbody %.5f %.5f  a_h %.4f  L=24: measured %.4f predicted %.4f (%.2f %%)\n", label,
              h.r1.force / h.r1.body_force, h.r2.force / h.r2.body_force, h.ah, h.r2.f_over, h.pred,
              100.0 * (h.r2.f_over / h.pred - 1.0));
  EXPECT_NEAR(h.r1.force / h.r1.body_force, 1.0, 5e-3);
  EXPECT_NEAR(h.r2.force / h.r2.body_force, 1.0, 5e-3);
  return h;
}

// Stokes drag of a fixed bounce-back sphere in a periodic cube (Hasimoto): the steady force
// balances the body force on the fluid (0.5 %); the hydrodynamic radius a_h calibrated at
// L/a = 5 predicts F / (6 pi mu U) at L/a = 8 via a_h K(L/a_h) to 4 % (measured 3.3 % at
// a = 3; U is the superficial mean velocity, solid nodes counted as 0 -- the fluid-only mean
// gives 5.1 %).
TEST(ParticlesDrag, BounceBackSphereHasimoto)
{
  const Hasimoto h = hasimoto_run(false, "BB");
  EXPECT_NEAR(h.ah, 3.0, 0.6);
  EXPECT_NEAR(h.r2.f_over / h.pred, 1.0, 0.04);
}

// The same for a direct-forced (penalised) sphere; its calibrated radius is smaller (the forcing
// lets some flow through the outer nodes), tolerance 3 % on the prediction.
TEST(ParticlesDrag, DirectForcedSphereHasimoto)
{
  const Hasimoto h = hasimoto_run(true, "DF");
  const DragResult &r1 = h.r1, &r2 = h.r2;
  const double ah = h.ah;
  EXPECT_GT(ah, 3.0 - 2.0);
  EXPECT_LT(ah, 3.0 + 0.5);
  EXPECT_NEAR(r2.f_over / h.pred, 1.0, 0.03);
  // The drag proper, on the surface (the interior fluid's body force taken out, as the
  // physical convention of fix lb/freesurface does): its own a_h predicts L = 24 as well, to
  // 4 % like the bounce-back sphere's surface force (measured 3.7 %).
  const double ahs = calibrate_radius(r1.f_over_surface, 15);
  const double preds = ahs * hasimoto_k(24 / ahs);
  std::printf("[ DF drag, surface ] a_h %.4f  L=24: measured %.4f predicted %.4f (%.2f %%)\n", ahs,
              r2.f_over_surface, preds, 100.0 * (r2.f_over_surface / preds - 1.0));
  EXPECT_LT(ahs, ah);
  EXPECT_NEAR(r2.f_over_surface / preds, 1.0, 0.04);
}

// Added-mass start: a sphere of density 4 released from rest in liquid at rest (net weight
// (rho_s - rho_f) V g applied to the sphere, the caller integrates its motion). Early on
// v(t) = alpha t + beta t^1.5 (added mass + Basset); alpha = g (rho_s - rho_f)/(rho_s + rho_f/2)
// = (2/3) g within 6 %.
TEST(ParticlesAddedMass, DenseSphereStartsAtTwoThirdsG)
{
  FluidParams p;
  p.tau = 0.51;
  const int l = 56;
  auto fluid = Fluid::make_local(box(l, l, l, FaceType::kPeriodic, FaceType::kPeriodic, FaceType::kPeriodic), p);
  fluid->initialize([](Int3) { return CellInit{}; });
  std::vector<SphereState> s{sphere_at(0.5 * l + 0.2, 0.5 * l - 0.3, 0.5 * l + 0.1, 9.0)};
  MovingSpheres bb(*fluid);
  bb.set_spheres(s);
  bb.place(*fluid);
  const double vol = static_cast<double>(bb.solid_cells(0));
  const double rho_s = 4.0, g = 1e-5;
  const double mass = rho_s * vol;
  LiquidStepper st(*fluid, Couplings{&bb});
  std::vector<double> t, v;
  for (int k = 0; k < 60; ++k) {
    bb.set_spheres(s);
    st.step();
    const double fz = bb.loads()[0].force[2] - (rho_s - 1.0) * vol * g;
    s[0].v[2] += fz / mass;
    s[0].x[2] += s[0].v[2];
    t.push_back(k + 1.0);
    v.push_back(s[0].v[2]);
  }
  // Least squares v = alpha t + beta t^1.5 over t in [10, 60].
  double s11 = 0, s12 = 0, s22 = 0, b1 = 0, b2 = 0;
  for (std::size_t k = 9; k < t.size(); ++k) {
    const double x1 = t[k], x2 = std::pow(t[k], 1.5);
    s11 += x1 * x1;
    s12 += x1 * x2;
    s22 += x2 * x2;
    b1 += x1 * v[k];
    b2 += x2 * v[k];
  }
  const double alpha = (b1 * s22 - b2 * s12) / (s11 * s22 - s12 * s12);
  const double expected = -g * (rho_s - 1.0) / (rho_s + 0.5);
  std::printf("[ added mass ] alpha/g %.4f expected %.4f  mean accel over 60 steps / g %.4f\n",
              alpha / g, expected / g, v.back() / 60.0 / g);
  EXPECT_NEAR(alpha / expected, 1.0, 0.06);
}

// Archimedes on a fixed sphere piercing the free surface, coarse default variant: R = 5,
// centre 1 cell above the surface, 10 % (the R = 8, 5 % version is in the long set).
TEST(ParticlesArchimedes, CoarseSpherePiercingSurface)
{
  const ArchimedesResult r = archimedes(5.0, 1.0, 20, 12, 22, 1e-4, 600, 200);
  std::printf("[ Archimedes R=5 ] Fz %.6e expected %.6e (%.2f %%) mass drift %.2e\n", r.fz, r.expected,
              100.0 * (r.fz / r.expected - 1.0), r.mass_drift);
  EXPECT_NEAR(r.fz / r.expected, 1.0, 0.10);
  EXPECT_LT(r.mass_drift, 1e-14);
}

// Batchelor: a rigid sphere in a linear flow of rate of strain E has the stresslet
// (20/3) pi mu a^3 E whether it rotates or not (rotation only changes the torque,
// 8 pi mu a^3 (Omega - omega)); in the compressive-positive sign of stresslets() that is
// S = -(20/3) pi mu a_h^3 E. Plane Couette u = gamma y x between two moving-solid plates
// (periodic x, z), a fixed non-rotating direct-forced sphere a = 3 in the middle, tau = 1.2,
// a_h = 2.578 (measured by ParticlesDrag.DirectForcedSphereHasimoto for the same a and tau).
// Started from the linear profile, run until steady. Expected: sym S_xy = -(10/3) pi mu a_h^3
// gamma, the diagonal and xz, yz ~0 (2 % of S_xy). Tolerance 5 % (measured -0.15 %): the
// walls at 4 a (stresslet correction ~ (a/h)^3 = 1.6 % each) and the periodic images at 8 a
// (volume fraction 0.8 %, an O(phi) change of the local strain), plus the a_h of the drag
// calibration used for a different moment. The nominal a = 3 would be 58 % off. (The torque
// is not checked here: with the drag's a_h it reads 13 % above 4 pi mu a_h^3 gamma.)
TEST(ParticlesStresslet, FixedSphereInCouetteMatchesBatchelor)
{
  FluidParams p;
  p.tau = 1.2;
  const int L = 24, Ly = L + 2;
  const double U = 0.01, H = Ly - 2.0, gamma = 2 * U / H, yc = 0.5 + H / 2;
  const double mu = (p.tau - 0.5) / 3.0, ah = 2.578;
  auto fluid = Fluid::make_local(box(L, Ly, L, FaceType::kPeriodic, FaceType::kPeriodic, FaceType::kPeriodic), p);
  fluid->enable_moving_solids();
  for (Block &b : fluid->blocks()) {
    const Int3 e = b.extent(), o = b.offset();
    for (int z = 0; z < e.z; ++z)
      for (int y = 0; y < e.y; ++y)
        for (int x = 0; x < e.x; ++x) {
          const std::size_t c = b.index(x, y, z);
          b.solid_velocity.at(0, c) = o.y + y == 0 ? -U : U;    // plates at y = 0 and Ly - 1
        }
  }
  fluid->initialize([&](Int3 g) {
    CellInit c;
    c.type = g.y == 0 || g.y == Ly - 1 ? kMovingSolid : kLiquid;
    c.u = {gamma * (g.y - yc), 0.0, 0.0};
    return c;
  });
  SphereState sp = sphere_at(L / 2.0, yc, L / 2.0, 3.0);
  DirectForcing df(*fluid);
  df.set_particles(&sp, 1);
  LiquidStepper st(*fluid, Couplings{&df});
  auto sxy = [&]() { const Eigen::Matrix3d &s = df.stresslets()[0].s; return 0.5 * (s(0, 1) + s(1, 0)); };
  double prev = 0.0;
  int steps = 0;
  // At least L^2/nu = 2500 steps (the walls' disturbance), then steady to 1e-4 per 200 steps.
  for (; steps < 6000; steps += 200) {
    for (int k = 0; k < 200; ++k) st.step();
    if (steps >= 2400 && std::abs(sxy() - prev) < 1e-4 * std::abs(prev)) break;
    prev = sxy();
  }
  const Eigen::Matrix3d &s = df.stresslets()[0].s;
  const double ref = -10.0 / 3.0 * M_PI * mu * ah * ah * ah * gamma;
  std::printf("[ stresslet ] %d steps: S_xy %.5e Batchelor %.5e (%.2f %%), diag %.2e %.2e %.2e\n", steps,
              sxy(), ref, 100 * (sxy() / ref - 1), s(0, 0), s(1, 1), s(2, 2));
  ASSERT_LT(steps, 6000) << "not steady";
  EXPECT_NEAR(sxy() / ref, 1.0, 0.05);
  for (int k : {0, 4, 8, 2, 5}) EXPECT_LT(std::abs(s(k / 3, k % 3)), 0.02 * std::abs(ref)) << k;
}

}    // namespace
}    // namespace lbfs::test
