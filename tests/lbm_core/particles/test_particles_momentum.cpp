// Momentum of fluid + moving bounce-back body (issue 11, item 4): the cells a body covers give
// their momentum to it and the cells it uncovers take theirs (f^eq(rho, u_body)) from it, so in a
// closed, gravity-free box the total momentum changes only by the forces on the walls.
#include "particle_scenarios.h"

#include <gtest/gtest.h>

#include <cstdio>

namespace lbfs::test {
namespace {

// Compensated (Neumaier) sum, so the measurement itself is exact to ~1e-16 relative.
struct Sum {
  double s = 0.0, c = 0.0;
  void add(double v)
  {
    const double t = s + v;
    c += std::abs(s) >= std::abs(v) ? (s - t) + v : (v - t) + s;
    s = t;
  }
  double value() const { return s + c; }
};

// Momentum sum_i f_i c_i of the liquid (the post-collision PDFs the next step streams).
std::array<double, 3> fluid_momentum(Fluid &fluid)
{
  Sum j[3];
  for (const Block &b : fluid.blocks()) {
    const Int3 e = b.extent();
    for (int z = 0; z < e.z; ++z)
      for (int y = 0; y < e.y; ++y)
        for (int x = 0; x < e.x; ++x) {
          const std::size_t c = b.index(x, y, z);
          if (b.type(c) != kLiquid) continue;
          for (int i = 1; i < d3q19::kQ; ++i) {
            const double f = b.f(i, c);
            j[0].add(f * d3q19::kCx[i]);
            j[1].add(f * d3q19::kCy[i]);
            j[2].add(f * d3q19::kCz[i]);
          }
        }
  }
  return {j[0].value(), j[1].value(), j[2].value()};
}

// A dense sphere (rho_s = 4, radius 4.3) launched at ~0.06 cells/step through a closed box of
// liquid at rest (no-slip on all faces, no gravity), integrated by an explicit Euler update
// v += F/M, x += v from the loads. Over 300 steps it covers and uncovers ~270 cells each (it slows to 0.003).
// P_fluid + M v + (impulse on the walls) must stay at its initial value to 1e-12 relative to
// the initial body momentum: the only rounding is that of ~10^6 additions of O(0.1) terms.
// Without the cover/uncover momentum the residual is the momentum of the cells swept
// (measured 5.2e-3 relative without it; 1.3e-15 with it).
TEST(ParticlesMomentum, ClosedBoxFluidPlusBodyConserved)
{
  FluidParams p;
  p.tau = 0.7;
  auto fluid = Fluid::make_local(box(30, 22, 22, FaceType::kNoSlip, FaceType::kNoSlip, FaceType::kNoSlip), p, {2, 1, 1});
  fluid->initialize([](Int3) { return CellInit{}; });
  std::vector<SphereState> s{sphere_at(8.3, 10.4, 10.7, 4.3)};
  const double mass = 4.0 * 4.0 / 3.0 * M_PI * std::pow(s[0].radius, 3);
  s[0].v[0] = 0.06;
  s[0].v[1] = 0.011;
  s[0].v[2] = -0.017;
  MovingSpheres bb(*fluid);
  bb.set_spheres(s);
  bb.place(*fluid);
  StepHooks h;
  h.before_stream = [&](Fluid &f) { bb.before_stream(f); };
  LiquidStepper st(*fluid, h);
  const std::array<double, 3> p0 = fluid_momentum(*fluid);
  double total0[3], wall[3] = {0, 0, 0};
  for (int d = 0; d < 3; ++d) total0[d] = p0[d] + mass * s[0].v[d];
  const double scale = mass * std::sqrt(s[0].v[0] * s[0].v[0] + s[0].v[1] * s[0].v[1] + s[0].v[2] * s[0].v[2]);
  long long covered = 0, uncovered = 0;
  double worst = 0.0;
  for (int k = 0; k < 300; ++k) {
    bb.set_spheres(s);
    st.step();
    covered += bb.stats().covered;
    uncovered += bb.stats().uncovered;
    for (int f = 0; f < 6; ++f)
      for (int d = 0; d < 3; ++d) wall[d] += st.stats().wall_force[f][d];
    for (int d = 0; d < 3; ++d) {
      s[0].v[d] += bb.loads()[0].force[d] / mass;
      s[0].x[d] += s[0].v[d];
    }
    const std::array<double, 3> pf = fluid_momentum(*fluid);
    for (int d = 0; d < 3; ++d)
      worst = std::max(worst, std::abs(pf[d] + mass * s[0].v[d] + wall[d] - total0[d]) / scale);
  }
  std::printf("[ momentum, closed box ] covered %lld uncovered %lld, body at x = %.2f, v = %.4f; "
              "wall impulse %.3e %.3e %.3e; max |dP|/P0 = %.3e\n",
              covered, uncovered, s[0].x[0], s[0].v[0], wall[0], wall[1], wall[2], worst);
  EXPECT_GT(covered, 200);
  EXPECT_GT(uncovered, 200);
  EXPECT_LT(worst, 1e-12);
}

}    // namespace
}    // namespace lbfs::test
