// Single-phase physics of lbm_core: Poiseuille (analytic profile, second-order convergence),
// shear-wave decay (viscosity), free-slip walls, input validation, instability reporting.

#include "lbm_core/kernels.h"
#include "lbm_core/liquid_stepper.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace lbfs {
namespace {

using test::box;

// Body-force driven channel between no-slip walls at the z faces (half-way bounce-back):
// u(z) = g/(2 nu) * zeta (H - zeta), zeta = z + 1/2. Returns the relative L2 error at steady state.
double poiseuille_error(int h, Collision coll, double tau, Int3 parts = {1, 1, 1},
                        double magic = 0.25)
{
  FluidParams p;
  p.tau = tau;
  p.collision = coll;
  p.trt_magic = magic;
  const double umax = 0.01;
  const double nu = p.viscosity();
  p.gravity = {8.0 * nu * umax / (h * h), 0.0, 0.0};
  auto fluid = Fluid::make_local(box(2, 1, h, FaceType::kPeriodic, FaceType::kPeriodic, FaceType::kNoSlip),
                                 p, parts);
  fluid->initialize([](Int3) { return CellInit{}; });
  LiquidStepper stepper(*fluid);
  const int steps = static_cast<int>(6.0 * h * h / nu);    // ~ 6 diffusion times: e^-59 left
  for (int s = 0; s < steps; ++s) stepper.step();
  double num = 0.0, den = 0.0;
  for (int z = 0; z < h; ++z) {
    const double zeta = z + 0.5;
    const double exact = p.gravity[0] / (2.0 * nu) * zeta * (h - zeta);
    const double u = fluid->sample({0, 0, z}).u[0];
    num += (u - exact) * (u - exact);
    den += exact * exact;
  }
  return std::sqrt(num / den);
}

TEST(Poiseuille, TrtWallErrorIndependentOfViscosity)
{
  // Ginzburg: with TRT the bounce-back error depends on Lambda only, not on tau; Lambda = 3/16
  // puts the wall exactly half-way for Poiseuille flow (only round-off and the e^-59 transient
  // remain, hence 1e-9). Lambda = 1/4 (our default, chosen for stability) keeps a tau-free
  // O(1/H^2) error: equal for tau = 0.6 and 1.5 to 1e-6 relative, and second order.
  const double exact316 = poiseuille_error(16, Collision::kTrt, 0.8, {1, 1, 1}, 3.0 / 16.0);
  const double e06 = poiseuille_error(16, Collision::kTrt, 0.6);
  const double e15 = poiseuille_error(16, Collision::kTrt, 1.5);
  const double e8 = poiseuille_error(8, Collision::kTrt, 1.0);
  std::printf("[ measured ] Poiseuille TRT L=3/16: %.3e; L=1/4 H=16 tau .6/1.5: %.6e %.6e; H=8 %.4e\n",
              exact316, e06, e15, e8);
  EXPECT_LT(exact316, 1e-9);
  EXPECT_NEAR(e06 / e15, 1.0, 1e-6);
  EXPECT_NEAR(std::log2(e8 / e15), 2.0, 0.2);
}

TEST(Poiseuille, BgkSecondOrderConvergence)
{
  // BGK puts the bounce-back wall at a tau-dependent distance from the half-way point; the error
  // of that slip falls as 1/H^2. Expect observed order 2 +- 0.2 and a small error at H=32.
  const double tau = 1.2;
  const double e8 = poiseuille_error(8, Collision::kBgk, tau);
  const double e16 = poiseuille_error(16, Collision::kBgk, tau);
  const double e32 = poiseuille_error(32, Collision::kBgk, tau);
  const double o1 = std::log2(e8 / e16), o2 = std::log2(e16 / e32);
  std::printf("[ measured ] Poiseuille BGK tau=%.2f errors %.3e %.3e %.3e orders %.3f %.3f\n", tau, e8,
              e16, e32, o1, o2);
  EXPECT_NEAR(o1, 2.0, 0.2);
  EXPECT_NEAR(o2, 2.0, 0.2);
  EXPECT_LT(e32, 5e-3);
}

TEST(Poiseuille, DecomposedChannelMatches)
{
  // Same channel on 4 sub-domains along z: the wall faces and the inner halos must give the
  // same answer as one block.
  const double e1 = poiseuille_error(16, Collision::kBgk, 1.2);
  const double e4 = poiseuille_error(16, Collision::kBgk, 1.2, {2, 1, 4});
  EXPECT_DOUBLE_EQ(e1, e4);
}

// Shear wave u_x = U sin(k z) in a periodic box decays as exp(-nu k^2 t).
double shear_wave_viscosity(Collision coll, double tau, int l)
{
  FluidParams p;
  p.tau = tau;
  p.collision = coll;
  auto fluid = Fluid::make_local(box(2, 2, l, FaceType::kPeriodic, FaceType::kPeriodic, FaceType::kPeriodic), p);
  const double k = 2.0 * M_PI / l, u0 = 1e-3;
  fluid->initialize([&](Int3 g) {
    CellInit c;
    c.u = {u0 * std::sin(k * (g.z + 0.0)), 0.0, 0.0};
    return c;
  });
  auto amplitude = [&]() {
    double a = 0.0;
    for (int z = 0; z < l; ++z) a += fluid->sample({0, 0, z}).u[0] * std::sin(k * z);
    return 2.0 * a / l;
  };
  LiquidStepper stepper(*fluid);
  // Skip the first steps: f^eq start lacks the non-equilibrium part (short transient).
  for (int s = 0; s < 20; ++s) stepper.step();
  const double a1 = amplitude();
  const int steps = static_cast<int>(1.0 / (p.viscosity() * k * k));
  for (int s = 0; s < steps; ++s) stepper.step();
  const double a2 = amplitude();
  return std::log(a1 / a2) / (k * k * steps);
}

TEST(ShearWave, ViscosityMatchesTau)
{
  // The lattice dispersion error of the decay rate is O((k dx)^2) ~ 1e-3 at 64 cells per
  // wavelength; 1 % is a clear pass/fail margin against a wrong tau-nu relation (a 1/2 shift
  // in tau changes nu by > 50 %).
  for (Collision coll : {Collision::kBgk, Collision::kTrt})
    for (double tau : {0.56, 0.8, 1.5}) {
      const double nu = shear_wave_viscosity(coll, tau, 64);
      const double expect = (tau - 0.5) / 3.0;
      std::printf("[ measured ] shear wave %s tau=%.2f nu=%.6f expected %.6f (rel %.2e)\n",
                  coll == Collision::kBgk ? "BGK" : "TRT", tau, nu, expect, nu / expect - 1.0);
      EXPECT_NEAR(nu / expect, 1.0, 0.01);
    }
}

TEST(FreeSlip, ChannelAcceleratesWithoutDrag)
{
  // Free-slip walls exert no shear: a body force accelerates the whole channel uniformly,
  // u = g t exactly (momentum conservation), with no profile (the start carries the F/2 of the
  // Guo scheme, so the sampled velocity after N steps is g N).
  FluidParams p;
  p.tau = 0.8;
  p.gravity = {1e-5, 0.0, 0.0};
  auto fluid = Fluid::make_local(box(2, 6, 8, FaceType::kPeriodic, FaceType::kFreeSlip, FaceType::kFreeSlip), p);
  fluid->initialize([](Int3) { return CellInit{}; });
  LiquidStepper stepper(*fluid);
  const int steps = 500;
  for (int s = 0; s < steps; ++s) stepper.step();
  for (int y = 0; y < 6; ++y)
    for (int z = 0; z < 8; ++z) EXPECT_NEAR(fluid->sample({1, y, z}).u[0], 1e-5 * steps, 1e-12);
  // The walls take no tangential force; normal forces vanish at rest pressure (gauge rho_gas=1).
  EXPECT_NEAR(stepper.stats().wall_force[kZm][0], 0.0, 1e-13);
}

TEST(ClosedBox, MomentumLostEqualsWallForces)
{
  // Global momentum balance in a closed box without body force: whatever the fluid loses per
  // step is the momentum-exchange force on the faces (the gauge part cancels over a box full of
  // liquid, by symmetry). No-slip and free-slip faces, edges and corners all carry links, and
  // every cell next to a face runs the kernel's fast path on prefilled wall ghosts.
  FluidParams p;
  p.tau = 0.7;
  auto fluid = Fluid::make_local(box(19, 9, 8, FaceType::kNoSlip, FaceType::kFreeSlip, FaceType::kNoSlip), p);
  fluid->initialize([](Int3 c) {
    CellInit ci;
    ci.rho = 1.0 + 0.01 * std::sin(0.7 * c.x + 0.3 * c.y);
    ci.u = {0.02 * std::sin(0.5 * c.y + 0.2 * c.z), 0.015 * std::cos(0.4 * c.x), 0.01 * std::sin(0.3 * c.x + 0.9 * c.z)};
    return ci;
  });
  auto momentum = [&]() {
    Vec3 m{0.0, 0.0, 0.0};
    fluid->for_each_cell([&](Int3, const CellSample &s) {
      for (int d = 0; d < 3; ++d) m[d] += s.rho * s.u[d];
    });
    return m;
  };
  LiquidStepper stepper(*fluid);
  double worst = 0.0, scale = 0.0;
  for (int s = 0; s < 5; ++s) {
    const Vec3 before = momentum();
    stepper.step();
    const Vec3 after = momentum();
    for (int d = 0; d < 3; ++d) {
      double on_walls = 0.0;
      for (int f = 0; f < 6; ++f) on_walls += stepper.stats().wall_force[f][d];
      worst = std::max(worst, std::abs(before[d] - after[d] - on_walls));
      scale = std::max(scale, std::abs(on_walls));
    }
  }
  std::printf("[ measured ] closed box: |dP + F_walls| <= %.2e (largest wall force %.2e)\n", worst, scale);
  EXPECT_GT(scale, 1e-3);       // the walls do take momentum
  EXPECT_LT(worst, 1e-13);      // round-off of sums over 1368 cells of O(1e-2) terms
}

TEST(PairStep, InPlaceStepsEqualTwoGridStepsBitwise)
{
  // LiquidStepper::advance runs pairs of steps in place on one grid (stream_collide_pair);
  // the populations it pulls and the collision are those of step(), so after 7 steps (3 pairs
  // and one ordinary step) every PDF must be bitwise the same as after 7 calls of step().
  // step() runs the shifted single grid (Block::pdf), its planes upwards and downwards in turn:
  // the in-place pairs are an independent implementation of the same pulls.
  // Row lengths 20 (vectors of 8 + 8 + 4), 5 (one partial vector holding both row ends), 8,
  // 1 (a cell that is its own x neighbour) and 40; TRT with a body force.
  FluidParams p;
  p.tau = 0.62;
  p.gravity = {1e-5, -2e-6, 3e-6};
  auto init = [](Int3 c) {
    CellInit ci;
    ci.rho = 1.0 + 0.01 * std::cos(0.3 * c.x + 0.5 * c.z);
    ci.u = {0.03 * std::sin(0.7 * c.y), 0.02 * std::cos(0.4 * c.x + 0.2 * c.z), 0.01 * std::sin(0.9 * c.z + c.x)};
    return ci;
  };
  // 40 x 20 x 50 is big enough for the OpenMP loops to split it among threads.
  for (const Int3 size : {Int3{20, 12, 9}, Int3{5, 6, 7}, Int3{8, 3, 4}, Int3{1, 5, 3}, Int3{40, 20, 50}}) {
    const DomainSpec d = box(size.x, size.y, size.z, FaceType::kPeriodic, FaceType::kPeriodic, FaceType::kPeriodic);
    auto one = Fluid::make_local(d, p), two = Fluid::make_local(d, p);
    one->initialize(init);
    two->initialize(init);
    ASSERT_TRUE(pair_step_applies(one->blocks()[0]));
    LiquidStepper s1(*one), s2(*two);
    s1.advance(7);
    for (int k = 0; k < 7; ++k) s2.step();
    const Block &b1 = one->blocks()[0], &b2 = two->blocks()[0];
    const Int3 e = b1.extent();
    long long differ = 0;
    double worst = 0.0;
    for (int z = 0; z < e.z; ++z)
      for (int y = 0; y < e.y; ++y)
        for (int x = 0; x < e.x; ++x)
          for (int i = 0; i < d3q19::kQ; ++i) {
            const double f1 = b1.f(i, b1.index(x, y, z)), f2 = b2.f(i, b2.index(x, y, z));
            differ += f1 != f2;
            worst = std::max(worst, std::abs(f1 - f2));
          }
    std::printf("[ measured ] %dx%dx%d: in-place pairs vs two grids after 7 steps: %lld of %lld PDFs differ (max %.1e)\n",
                e.x, e.y, e.z, differ, 19LL * e.x * e.y * e.z, worst);
    EXPECT_EQ(differ, 0);
    EXPECT_EQ(s1.stats().step, 7);
    EXPECT_NEAR(s1.stats().mass, s2.stats().mass, 1e-12 * s2.stats().mass);    // sums in another order
    EXPECT_EQ(s1.stats().max_velocity, s2.stats().max_velocity);
    // The ghosts are usable afterwards: one more ordinary step on both stays identical.
    s1.step();
    s2.step();
    EXPECT_EQ(one->sample({0, 1, 2}).u[0], two->sample({0, 1, 2}).u[0]);
  }
  // Not applicable: a wall face, or a node force.
  auto walled = Fluid::make_local(box(8, 8, 8, FaceType::kPeriodic, FaceType::kPeriodic, FaceType::kNoSlip), p);
  walled->initialize(init);
  EXPECT_FALSE(pair_step_applies(walled->blocks()[0]));
  walled = Fluid::make_local(box(8, 8, 8, FaceType::kPeriodic, FaceType::kPeriodic, FaceType::kPeriodic), p);
  walled->initialize(init);
  walled->enable_node_force();
  EXPECT_FALSE(pair_step_applies(walled->blocks()[0]));
}

TEST(Obstacles, ChannelOfObstacleCellsMatchesWallFaces)
{
  // The same Poiseuille channel built from kObstacle layers inside a box periodic everywhere:
  // inner bounce-back must reproduce the wall-face channel, and in steady state the obstacles
  // carry the whole body force (global momentum balance; the gauge part cancels).
  const int h = 12;
  FluidParams p;
  p.tau = 0.9;
  p.gravity = {2e-6, 0.0, 0.0};
  auto walls = Fluid::make_local(box(3, 2, h, FaceType::kPeriodic, FaceType::kPeriodic, FaceType::kNoSlip), p);
  auto obst = Fluid::make_local(box(3, 2, h + 2, FaceType::kPeriodic, FaceType::kPeriodic, FaceType::kPeriodic), p);
  walls->initialize([&](Int3) { return CellInit{}; });
  obst->initialize([&](Int3 c) {
    CellInit ci;
    ci.type = (c.z == 0 || c.z == h + 1) ? kObstacle : kLiquid;
    return ci;
  });
  LiquidStepper sw(*walls), so(*obst);
  for (int s = 0; s < static_cast<int>(6.0 * h * h / p.viscosity()); ++s) {
    sw.step();
    so.step();
  }
  double worst = 0.0;
  for (int z = 0; z < h; ++z)
    worst = std::max(worst, std::abs(obst->sample({1, 1, z + 1}).u[0] - walls->sample({1, 1, z}).u[0]));
  const double body = p.rho0 * p.gravity[0] * 3 * 2 * h;
  const double face = sw.stats().wall_force[kZm][0] + sw.stats().wall_force[kZp][0];
  std::printf("[ measured ] obstacle channel: max |u_obst - u_walls| %.2e, obstacle force %.9e, face force %.9e, "
              "body force %.9e\n", worst, so.stats().obstacle_force[0], face, body);
  EXPECT_LT(worst, 1e-15);
  EXPECT_NEAR(so.stats().obstacle_force[0] / body, 1.0, 1e-9);    // e^-59 transient left
  EXPECT_NEAR(face / body, 1.0, 1e-9);
}

TEST(MovingSolid, CouetteFromLaddTermIsLinear)
{
  // A kMovingSolid layer moving at U over a resting one: bounce-back with the Ladd term gives
  // the exact linear Couette profile u = U (z + 1/2) / H (walls half-way), and the per-node
  // solid force of the moving layer is the viscous stress rho nu U / H per cell.
  const int h = 10;
  const double u_wall = 0.01;
  FluidParams p;
  p.tau = 0.8;
  auto fluid = Fluid::make_local(box(2, 2, h + 1, FaceType::kPeriodic, FaceType::kPeriodic, FaceType::kNoSlip), p);
  fluid->enable_moving_solids();
  fluid->record_solid_force();
  for (Block &b : fluid->blocks())
    for (std::size_t n = 0; n < b.ncells(); ++n) b.solid_velocity.at(0, n) = u_wall;    // x component
  fluid->initialize([&](Int3 c) {
    CellInit ci;
    ci.type = c.z == h ? kMovingSolid : kLiquid;
    return ci;
  });
  LiquidStepper st(*fluid);
  for (int s = 0; s < static_cast<int>(6.0 * h * h / p.viscosity()); ++s) st.step();
  double worst = 0.0;
  for (int z = 0; z < h; ++z)
    worst = std::max(worst, std::abs(fluid->sample({0, 0, z}).u[0] - u_wall * (z + 0.5) / h));
  const Block &b = fluid->blocks()[0];
  double fx = 0.0;
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 2; ++x) fx += b.solid_force[b.index(x, y, h)];
  const double stress = p.rho0 * p.viscosity() * u_wall / h * 4;    // 4 cells of the layer
  std::printf("[ measured ] Couette: max |u - exact| %.2e (U = %.2e), solid force %.6e vs -%.6e\n", worst, u_wall,
              fx, stress);
  EXPECT_LT(worst, 1e-12);    // exact (linear profile) up to the decayed transient
  EXPECT_NEAR(fx / -stress, 1.0, 1e-6);              // the fluid drags the moving wall back
}

TEST(Validation, BadParametersThrow)
{
  FluidParams p;
  p.tau = 0.5;
  auto spec = box(4, 4, 4, FaceType::kPeriodic, FaceType::kPeriodic, FaceType::kPeriodic);
  EXPECT_THROW(Fluid::make_local(spec, p), Error);
  p.tau = 0.8;
  p.rho_gas = 0.0;
  EXPECT_THROW(Fluid::make_local(spec, p), Error);
  p.rho_gas = 1.0;
  spec.faces[kXm] = FaceType::kNoSlip;    // periodic +x without periodic -x
  EXPECT_THROW(Fluid::make_local(spec, p), Error);
  spec.faces[kXm] = FaceType::kPeriodic;
  EXPECT_THROW(Fluid::make_local(spec, p, {5, 1, 1}), Error);    // more parts than cells
}

TEST(Diagnostics, NonFiniteCellIsNamed)
{
  FluidParams p;
  auto fluid = Fluid::make_local(box(6, 5, 4, FaceType::kPeriodic, FaceType::kPeriodic, FaceType::kPeriodic), p, {2, 1, 1});
  fluid->initialize([](Int3) { return CellInit{}; });
  // Poison one PDF of global cell (4, 2, 1) (in the second block).
  Block &b = fluid->blocks()[1];
  b.f(3, b.index(4 - b.offset().x, 2, 1)) = std::nan("");
  LiquidStepper stepper(*fluid);
  try {
    stepper.step();
    FAIL() << "a NaN went unnoticed";
  } catch (const UnstableError &e) {
    // After one step the NaN has streamed to the neighbour in +y; the scan names the first
    // bad cell in block order, which is one of the two.
    const Int3 c = e.cell();
    EXPECT_EQ(c.x, 4);
    EXPECT_TRUE(c.y == 2 || c.y == 3) << e.what();
    EXPECT_EQ(c.z, 1);
    EXPECT_NE(std::string(e.what()).find("(4,"), std::string::npos);
  }
}

TEST(Diagnostics, TooFastFlowStops)
{
  FluidParams p;
  p.max_velocity = 0.1;
  auto fluid = Fluid::make_local(box(4, 4, 4, FaceType::kPeriodic, FaceType::kPeriodic, FaceType::kPeriodic), p);
  fluid->initialize([](Int3) {
    CellInit c;
    c.u = {0.15, 0.0, 0.0};
    return c;
  });
  LiquidStepper stepper(*fluid);
  EXPECT_THROW(stepper.step(), UnstableError);
}

}    // namespace
}    // namespace lbfs
