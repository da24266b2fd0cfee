// The particle stages give the same loads with 1 and 2 OpenMP threads (bitwise): direct forcing
// sums each particle's nodes on one thread in a fixed order and scatters the reaction over
// disjoint cell ranges in particle order; the bounce-back loads are per-cell partial sums added
// serially. Overlapping direct-forced particles (as in DEM contacts) share nodes on purpose.
#include "particle_scenarios.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <cstring>

namespace lbfs::test {
namespace {

struct RunResult {
  std::vector<SphereLoad> df, bb;
  std::vector<double> node_force;    // the forced cells' df_pool slots, then the interior PDFs
  DirectForcingStats stats;
};

RunResult run_with_threads(int threads)
{
  omp_set_num_threads(threads);
  FluidParams p;
  p.tau = 0.7;
  p.gravity = {0.0, 0.0, -1e-4};
  auto fluid = Fluid::make_local(box(24, 20, 22, FaceType::kPeriodic, FaceType::kPeriodic, FaceType::kNoSlip), p, {2, 1, 1});
  fluid->initialize([](Int3 g) {
    CellInit c;
    c.type = g.z < 14 ? kLiquid : kGas;
    c.u = {0.01 * std::sin(2 * M_PI * g.y / 20.0), 0.0, 0.0};
    return c;
  });
  // Direct-forced particles: two overlapping pairs, one across the periodic x face, one at the
  // surface (interface nodes), spinning and translating.
  std::vector<SphereState> s{sphere_at(6.3, 6.2, 5.7, 3.5),  sphere_at(10.1, 6.8, 6.1, 3.0),
                             sphere_at(0.4, 14.2, 6.3, 2.6), sphere_at(22.9, 15.1, 7.0, 2.4),
                             sphere_at(14.2, 10.3, 12.8, 2.5), sphere_at(18.0, 3.1, 4.4, 2.2)};
  for (std::size_t k = 0; k < s.size(); ++k) {
    s[k].v[k % 3] = 0.004 * (k + 1);
    s[k].omega[(k + 1) % 3] = 0.003 * (k + 1);
  }
  SphereState imp = sphere_at(12.0, 14.0, 14.5, 4.0);
  imp.v[2] = -0.03;
  imp.omega[0] = 0.002;
  MovingSpheres bb(*fluid);
  DirectForcing df(*fluid);
  bb.set_spheres(&imp, 1);
  bb.place(*fluid);
  df.set_particles(s);
  StepHooks h;
  h.before_stream = [&](Fluid &f) {
    bb.before_stream(f);
    df.before_stream(f);
  };
  h.after_stream = [&](Fluid &f) { df.after_stream(f); };
  FreeSurfaceStepper st(*fluid, {}, h);
  for (int step = 0; step < 6; ++step) {
    imp.x[2] += imp.v[2];
    bb.set_spheres(&imp, 1);
    df.set_particles(s);
    st.step();
  }
  RunResult r{df.loads(), bb.loads(), {}, df.stats()};
  // The fluid state the forcing produced: direct-forcing coefficients and every interior PDF.
  for (const Block &b : fluid->blocks()) {
    for (std::size_t c = 0; c < b.ncells(); ++c) {    // the moments of every forced cell
      const double *q = b.df_node(c);
      for (std::size_t k = 0; k < Block::kDfSlot; ++k) r.node_force.push_back(q ? q[k] : 0.0);
    }
    const Int3 e = b.extent();
    for (int z = 0; z < e.z; ++z)
      for (int y = 0; y < e.y; ++y)
        for (int x = 0; x < e.x; ++x)
          for (int i = 0; i < d3q19::kQ; ++i) r.node_force.push_back(b.f(i, b.index(x, y, z)));
  }
  omp_set_num_threads(1);
  return r;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(ParticlesThreads, OneAndTwoThreadsGiveBitwiseEqualLoads)
{
  const RunResult r1 = run_with_threads(1), r2 = run_with_threads(2);
  ASSERT_EQ(r1.df.size(), r2.df.size());
  EXPECT_GT(r1.stats.nodes_interface, 0);    // the surface case is exercised
  EXPECT_EQ(r1.stats.nodes_liquid, r2.stats.nodes_liquid);
  EXPECT_EQ(r1.stats.nodes_interface, r2.stats.nodes_interface);
  for (std::size_t k = 0; k < r1.df.size(); ++k)
    for (int d = 0; d < 3; ++d) {
      EXPECT_TRUE(same_bits(r1.df[k].force[d], r2.df[k].force[d])) << "particle " << k << " force " << d;
      EXPECT_TRUE(same_bits(r1.df[k].torque[d], r2.df[k].torque[d])) << "particle " << k << " torque " << d;
    }
  for (int d = 0; d < 3; ++d) {
    EXPECT_TRUE(same_bits(r1.bb[0].force[d], r2.bb[0].force[d])) << "impactor force " << d;
    EXPECT_TRUE(same_bits(r1.bb[0].torque[d], r2.bb[0].torque[d])) << "impactor torque " << d;
  }
  EXPECT_GT(std::abs(r1.bb[0].force[2]), 1e-4);
  ASSERT_EQ(r1.node_force.size(), r2.node_force.size());
  std::size_t differ = 0;
  for (std::size_t c = 0; c < r1.node_force.size(); ++c) differ += !same_bits(r1.node_force[c], r2.node_force[c]);
  EXPECT_EQ(differ, 0u);
}

}    // namespace
}    // namespace lbfs::test
