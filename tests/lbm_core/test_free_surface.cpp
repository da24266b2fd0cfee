// Free-surface physics: hydrostatic tank, mass invariant while sloshing, dam break against
// Martin & Moyce, free fall of a drop, decomposition independence.

#include "fs_scenarios.h"

#include <gtest/gtest.h>

#include <cstdio>

#include <omp.h>

namespace lbfs {
namespace {

using test::box;

// `steps` free-surface steps: the largest relative deviation of the stepper's mass from its
// initial mass seen after any step, and the interface conversions summed over all steps
struct MassRun {
  double drift = 0.0;
  long long conversions = 0;
};
MassRun run_tracking_mass(FreeSurfaceStepper &st, int steps)
{
  const double m0 = st.initial_mass();
  MassRun r;
  for (int s = 0; s < steps; ++s) {
    st.step();
    r.drift = std::max(r.drift, std::abs(st.stats().mass - m0) / m0);
    r.conversions += st.stats().conversions;
  }
  return r;
}

class HydrostaticTank : public ::testing::TestWithParam<bool> {};

TEST_P(HydrostaticTank, ProfileRestAndBottomForce)
{
  const bool weighted = GetParam();
  // Liquid 24 cells + a half-full interface layer under gas, walls bottom/top, periodic sides.
  const int n = 4, nz = 36, h = 24;
  const double g = 1e-5, phi0 = 0.5;
  FluidParams p;
  p.tau = 0.575;    // the seed's nu = 0.025
  p.gravity = {0.0, 0.0, -g};
  p.fill_weighted_gravity = weighted;
  auto fluid = Fluid::make_local(box(n, n, nz, FaceType::kPeriodic, FaceType::kPeriodic, FaceType::kNoSlip), p);
  fluid->initialize([&](Int3 c) {
    CellInit ci;
    ci.type = c.z < h ? kLiquid : (c.z == h ? kInterface : kGas);
    ci.fill = phi0;
    // Start near the steady state (found by running long) so that the weakly damped acoustic
    // ringing stays small; the assertions below do not depend on this choice.
    ci.rho = c.z == h ? 1.0 + 1.5 * g * (weighted ? phi0 : 1.0)
                      : 1.0 + 3.0 * g * (h - c.z + (weighted ? 0.0 : 1.0 - phi0));
    return ci;
  });
  FreeSurfaceStepper st(*fluid);
  const MassRun run = run_tracking_mass(st, 10000);
  const double drift = run.drift;
  const long long conv = run.conversions;
  // Slope of rho over the liquid column, least squares over z = 2 .. h-2 (away from the wall
  // and the interface layer, whose cells carry the O(1) discretisation of the boundaries).
  double sz = 0, sr = 0, szz = 0, szr = 0;
  int cnt = 0;
  for (int z = 2; z <= h - 2; ++z) {
    const double r = fluid->sample({1, 2, z}).rho;
    sz += z; sr += r; szz += z * z; szr += z * r; ++cnt;
  }
  const double slope = (cnt * szr - sz * sr) / (cnt * szz - sz * sz);
  const double rel = std::abs(slope + 3.0 * g) / (3.0 * g);
  // Gauge bottom force vs rho0 g H * area. The wall is at -1/2; the steady momentum balance
  // makes the wall carry the body force of the column: H = h + phi with fill-weighted gravity
  // (H = liquid volume / area), H = h + 1 with full gravity in interface cells.
  const double weight = p.rho0 * g * (h + (weighted ? phi0 : 1.0)) * n * n;
  const double fz = -st.stats().wall_force[kZm][2];
  std::printf("[ measured ] hydrostatic (fill-weighted %d): slope rel err %.2e, u_max %.2e, conversions %lld, mass drift %.2e, "
              "bottom force %.6e vs rho0 g H A %.6e (rel %.2e)\n",
              int(weighted), rel, st.stats().max_velocity, conv, drift, fz, weight, fz / weight - 1.0);
  EXPECT_LT(rel, 1e-3);                        // fluid.md
  EXPECT_LT(st.stats().max_velocity, 1e-6);    // fluid.md
  EXPECT_EQ(conv, 0);                          // flat surface at rest: nothing converts
  EXPECT_LT(drift, 1e-12);                     // fluid.md, 1e4 steps
  // Steady momentum balance: the wall carries the body force rho0 g phi-weighted over the column;
  // what remains is the ringing of the start and round-off. 1e-4 is far below a missing or
  // double-counted layer (4 %); we see ~1e-5 of acoustic ringing.
  EXPECT_NEAR(fz / weight, 1.0, 1e-4);
  EXPECT_NEAR(st.stats().wall_force[kZp][2], 0.0, 1e-15);    // gas only at the lid
}

INSTANTIATE_TEST_SUITE_P(GravityWeighting, HydrostaticTank, ::testing::Bool());

TEST(Sloshing, MassInvariantToRoundOff)
{
  // A tilted surface in a closed box sloshes with conversions every step; M must stay to
  // round-off: relative 1e-13 per 1000 steps is ~ 1000 ulp-level sums over 1e4 cells.
  FluidParams p;
  p.tau = 0.53;
  p.gravity = {0.0, 0.0, -2e-4};
  for (const char *model : {"even", "normal-weighted"}) {
    auto fluid = Fluid::make_local(box(32, 6, 24, FaceType::kNoSlip, FaceType::kNoSlip, FaceType::kNoSlip), p);
    fluid->initialize([&](Int3 c) {
      CellInit ci;
      ci.type = c.z < 8 + 0.4 * (c.x - 16) ? kLiquid : kGas;
      return ci;
    });
    FreeSurfaceOptions o;
    o.excess_model = model;
    FreeSurfaceStepper st(*fluid, o);
    const double m0 = st.initial_mass();
    const MassRun run = run_tracking_mass(st, 2000);
    const double drift = run.drift;
    const long long conv = run.conversions;
    const double m_end = fluid->total_mass();
    std::printf("[ measured ] sloshing %s: %lld conversions, max rel mass drift %.2e, end %.2e, max |u| %.3f\n",
                model, conv, drift, std::abs(m_end - m0) / m0, st.stats().max_velocity);
    EXPECT_GT(conv, 100);    // the test must exercise conversions
    EXPECT_LT(drift, 1e-13);
    EXPECT_LT(std::abs(m_end - m0) / m0, 1e-13);
  }
}

TEST(Sloshing, FreeSlipWallsConserveMass)
{
  // Free-slip faces touching the free surface: the mirrored links are fluid links between the
  // cell and its tangential neighbour and must carry mass exchange like any other (reported by
  // the fix tests: +-0.8 % over 400 steps before). Same bound as the no-slip box.
  FluidParams p;
  p.tau = 0.53;
  p.gravity = {0.0, 0.0, -2e-4};
  for (FaceType side : {FaceType::kFreeSlip, FaceType::kNoSlip}) {
    DomainSpec d = box(32, 6, 24, FaceType::kFreeSlip, side, FaceType::kFreeSlip);
    d.faces[kZp] = FaceType::kNoSlip;
    auto fluid = Fluid::make_local(d, p);
    fluid->initialize([&](Int3 c) {
      CellInit ci;
      ci.type = (c.x < 12 && c.z < 16) ? kLiquid : kGas;
      return ci;
    });
    FreeSurfaceStepper st(*fluid);
    const MassRun run = run_tracking_mass(st, 600);
    const double drift = run.drift;
    const long long conv = run.conversions;
    std::printf("[ measured ] free-slip x/z faces (y %s): %lld conversions, max rel mass drift %.2e\n",
                side == FaceType::kFreeSlip ? "free-slip" : "no-slip", conv, drift);
    EXPECT_GT(conv, 100);
    EXPECT_LT(drift, 1e-13);
  }
}

TEST(Sloshing, MassToleranceStopsALeakingRun)
{
  // With mass_tolerance set, mass added behind the stepper's back (here: straight into one
  // interface cell) must stop the run at the next step; an honest run with the same tolerance
  // passes (the invariant holds to ~1e-15).
  FluidParams p;
  p.gravity = {0.0, 0.0, -1e-4};
  auto make = [&]() {
    auto fluid = Fluid::make_local(box(12, 4, 12, FaceType::kNoSlip, FaceType::kNoSlip, FaceType::kNoSlip), p);
    fluid->initialize([](Int3 c) {
      CellInit ci;
      ci.type = c.z < 6 ? kLiquid : kGas;
      return ci;
    });
    return fluid;
  };
  FreeSurfaceOptions o;
  o.mass_tolerance = 1e-10;
  auto good = make();
  FreeSurfaceStepper sg(*good, o);
  for (int s = 0; s < 50; ++s) sg.step();
  auto bad = make();
  FreeSurfaceStepper sb(*bad, o);
  sb.step();
  Block &b = bad->blocks()[0];
  b.mass[b.index(3, 2, 6)] += 1e-6;    // an interface cell of the surface layer
  EXPECT_THROW(sb.step(), Error);
}

TEST(Sloshing, UnknownExcessModelThrows)
{
  FluidParams p;
  auto fluid = Fluid::make_local(box(4, 4, 4, FaceType::kNoSlip, FaceType::kNoSlip, FaceType::kNoSlip), p);
  fluid->initialize([](Int3) { return CellInit{}; });
  FreeSurfaceOptions o;
  o.excess_model = "uniform";
  EXPECT_THROW(FreeSurfaceStepper(*fluid, o), Error);
}

TEST(DamBreak, MartinMoyceCoarse)
{
  // a = 16 cells: Z(T) within 10 % of Martin & Moyce for 1 <= T <= 3 (fluid.md), front monotone.
  // nu = 3.3e-4 (tau 0.501): Re = sqrt(2ga) a / nu ~ 2400, the high-Re regime of the experiment.
  const auto r = test::dam_break(16, 0.501, 0.05, 3.05);
  int checked = 0;
  double worst = 0.0;
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    if (k > 0) {
      EXPECT_GE(r.z[k], r.z[k - 1] - 1.0 / 16) << "front recedes at T=" << r.t[k];
    }
    if (r.t[k] < 1.0 || r.t[k] > 3.0) continue;
    const double ref = test::martin_moyce_z(r.t[k]);
    worst = std::max(worst, std::abs(r.z[k] / ref - 1.0));
    EXPECT_NEAR(r.z[k] / ref, 1.0, 0.10) << "T=" << r.t[k];
    ++checked;
  }
  for (std::size_t k = 0; k < r.t.size(); k += r.t.size() / 6)
    std::printf("[ measured ] dam break a=16: T=%.3f Z=%.3f (M&M %.3f)\n", r.t[k], r.z[k], test::martin_moyce_z(r.t[k]));
  std::printf("[ measured ] dam break a=16: worst |Z/Z_MM - 1| on 1<=T<=3: %.3f, mass drift %.2e\n", worst, r.mass_drift);
  EXPECT_GT(checked, 10);
  EXPECT_LT(r.mass_drift, 1e-12);
}

TEST(FallingDrop, FreeFallInVacuum)
{
  // A sphere R = 10 released at rest in gas (rho_G = rho0: no buoyancy, no drag) must follow
  // z_c = z0 - g t^2 / 2 (the start carries the Guo F/2, so the discrete fall is exactly that).
  // Tolerance 1 % of the fall distance (fluid.md) once it has fallen 2 cells; the surface
  // layer's share of the error falls as 1/R (1.1 % at R = 6, 0.4 % at R = 10).
  const double g = 4e-5, r0 = 10.0;  // full gravity in interface cells, see FluidParams
  FluidParams p;
  p.tau = 0.6;
  p.gravity = {0.0, 0.0, -g};
  p.fill_weighted_gravity = false;    // Koerner's weighting under-accelerates thin liquid
  const int n = 28, nz = 50;
  const double zc0 = 36.0, mid = 0.5 * (n - 1);
  auto fluid = Fluid::make_local(box(n, n, nz, FaceType::kNoSlip, FaceType::kNoSlip, FaceType::kNoSlip), p);
  fluid->initialize([&](Int3 c) {
    CellInit ci;
    const double dx = c.x - mid, dy = c.y - mid, dz = c.z - zc0;
    ci.type = dx * dx + dy * dy + dz * dz < r0 * r0 ? kLiquid : kGas;
    return ci;
  });
  auto centre = [&]() {
    double m = 0.0, mz = 0.0;
    fluid->for_each_cell([&](Int3 c, const CellSample &s) {
      if (s.type == kLiquid || s.type == kInterface) {
        m += s.mass;
        mz += s.mass * c.z;
      }
    });
    return mz / m;
  };
  FreeSurfaceStepper st(*fluid);
  const double z0 = centre();
  const int steps = 1000;    // falls 20 cells; the drop bottom stays > 4 cells above the floor
  for (int s = 1; s <= steps; ++s) {
    st.step();
    if (s % 100) continue;
    const double fall = 0.5 * g * s * s, z = centre();
    const double err = std::abs((z0 - z) / fall - 1.0);
    std::printf("[ measured ] drop t=%d fall %.3f expected %.3f rel err %.2e\n", s, z0 - z, fall, err);
    if (fall > 2.0) {
      EXPECT_LT(err, 0.01) << "t=" << s;
    }
  }
}

TEST(Decomposition, FreeSurfaceFieldsIndependentOfSplit)
{
  // The same sloshing dam break on 1 and on 2x1x3 / 3x2x1 blocks: the stages use gathers only,
  // so the fields must agree to round-off (1e-13; identical unless the global pool is used).
  auto run = [](Int3 parts) {
    FluidParams p;
    p.tau = 0.55;
    p.gravity = {0.0, 0.0, -1e-4};
    auto fluid = Fluid::make_local(box(24, 6, 18, FaceType::kNoSlip, FaceType::kPeriodic, FaceType::kNoSlip), p, parts);
    fluid->initialize([](Int3 c) {
      CellInit ci;
      ci.type = (c.x < 10 && c.z < 14 - (c.y % 3)) ? kLiquid : kGas;
      return ci;
    });
    FreeSurfaceStepper st(*fluid);
    for (int s = 0; s < 300; ++s) st.step();
    std::vector<CellSample> out(24 * 6 * 18);
    fluid->for_each_cell([&](Int3 c, const CellSample &s) { out[c.x + 24 * (c.y + 6 * c.z)] = s; });
    return out;
  };
  const auto a = run({1, 1, 1});
  for (Int3 parts : {Int3{2, 1, 3}, Int3{3, 2, 1}}) {
    const auto b = run(parts);
    double dmax = 0.0;
    int type_diff = 0;
    for (std::size_t k = 0; k < a.size(); ++k) {
      type_diff += a[k].type != b[k].type;
      dmax = std::max({dmax, std::abs(a[k].rho - b[k].rho), std::abs(a[k].fill - b[k].fill),
                       std::abs(a[k].u[0] - b[k].u[0]), std::abs(a[k].u[2] - b[k].u[2])});
    }
    std::printf("[ measured ] split %dx%dx%d: %d type differences, max field difference %.2e\n", parts.x,
                parts.y, parts.z, type_diff, dmax);
    EXPECT_EQ(type_diff, 0);
    EXPECT_LT(dmax, 1e-13);
  }
}

}    // namespace
}    // namespace lbfs

namespace lbfs {
namespace {

TEST(Decomposition, FieldsIndependentOfThreadCount)
{
  // A block above the OpenMP threshold (kOmpMinCells) run with 1 and 2 threads: the sweeps
  // write disjoint cells and gather in a fixed order, so the fields must be identical; in both
  // PDF precisions (float: the same floats).
  auto run = [](int threads, PdfPrecision prec) {
    omp_set_num_threads(threads);
    FluidParams p;
    p.precision = prec;
    p.tau = 0.55;
    p.gravity = {0.0, 0.0, -1e-4};
    auto fluid = Fluid::make_local(test::box(48, 32, 28, FaceType::kNoSlip, FaceType::kPeriodic, FaceType::kNoSlip), p);
    fluid->initialize([](Int3 c) {
      CellInit ci;
      ci.type = (c.x < 20 && c.z < 20 - (c.y % 4)) ? kLiquid : kGas;
      return ci;
    });
    FreeSurfaceStepper st(*fluid);
    for (int s = 0; s < 60; ++s) st.step();
    std::vector<CellSample> out;
    fluid->for_each_cell([&](Int3, const CellSample &s) { out.push_back(s); });
    return out;
  };
  const int saved = omp_get_max_threads();
  for (PdfPrecision prec : {PdfPrecision::kDouble, PdfPrecision::kFloat}) {
    const auto a = run(1, prec);
    const auto b = run(2, prec);
    ASSERT_EQ(a.size(), b.size());
    double dmax = 0.0;
    int type_diff = 0;
    for (std::size_t k = 0; k < a.size(); ++k) {
      type_diff += a[k].type != b[k].type;
      dmax = std::max({dmax, std::abs(a[k].rho - b[k].rho), std::abs(a[k].fill - b[k].fill), std::abs(a[k].u[2] - b[k].u[2])});
    }
    std::printf("[ measured ] 1 vs 2 threads (%s PDFs): %d type differences, max field difference %.2e\n",
                prec == PdfPrecision::kFloat ? "float" : "double", type_diff, dmax);
    EXPECT_EQ(type_diff, 0);
    EXPECT_LT(dmax, 1e-13);    // the pool share is the only order-dependent sum
  }
  omp_set_num_threads(saved);
}

}    // namespace
}    // namespace lbfs

namespace lbfs {
namespace {

TEST(Timing, SweepTimesCoverTheStep)
{
  // One entry per sweep of the schedule, in its order; together they are the step's time (what
  // step() does besides running the sweeps is a counter), so their sum lies within the wall time
  // measured around the steps, and reset_timing() starts again from zero.
  FluidParams p;
  p.tau = 0.55;
  p.gravity = {0.0, 0.0, -1e-4};
  auto fluid = Fluid::make_local(test::box(24, 6, 18, FaceType::kNoSlip, FaceType::kPeriodic, FaceType::kNoSlip), p);
  fluid->initialize([](Int3 c) {
    CellInit ci;
    ci.type = (c.x < 10 && c.z < 14) ? kLiquid : kGas;
    return ci;
  });
  FreeSurfaceStepper st(*fluid);
  const double t0 = omp_get_wtime();
  for (int s = 0; s < 50; ++s) st.step();
  const double wall = omp_get_wtime() - t0;
  const auto times = st.sweep_times();
  const std::string sched = st.schedule();
  double sum = 0.0;
  std::size_t pos = 0;
  for (const auto &t : times) {
    EXPECT_GE(t.second, 0.0) << t.first;
    sum += t.second;
    const std::size_t at = sched.find(t.first, pos);    // same names, same order
    ASSERT_NE(at, std::string::npos) << t.first;
    pos = at + t.first.size();
  }
  EXPECT_EQ(static_cast<std::size_t>(std::count(sched.begin(), sched.end(), '\n')), times.size());
  EXPECT_GT(sum, 0.0);
  EXPECT_LE(sum, wall);
  st.reset_timing();
  for (const auto &t : st.sweep_times()) EXPECT_EQ(t.second, 0.0);
}

}    // namespace
}    // namespace lbfs
