// Hand-computable cases of the particle kernels: voxelisation, link force, consistency with the
// stream-collide kernel's own momentum exchange, decomposition independence, Newton's third law.
#include "particle_scenarios.h"

#include <gtest/gtest.h>

#include <array>

namespace lbfs::test {
namespace {

long long brute_count(const SphereState &s, Int3 size)
{
  long long n = 0;
  for (int z = 0; z < size.z; ++z)
    for (int y = 0; y < size.y; ++y)
      for (int x = 0; x < size.x; ++x) {
        const int g[3] = {x, y, z};
        double r2 = 0.0;
        for (int d = 0; d < 3; ++d) {
          const double dd = particles::displacement(g[d], s.x[d], size[d], true);
          r2 += dd * dd;
        }
        n += r2 < s.radius * s.radius;
      }
  return n;
}

// Every node with |r - x| < R (minimum image) is solid exactly once over all blocks, also for a
// sphere that wraps around the periodic faces.
TEST(ParticlesUnit, VoxelisationMatchesBruteForceOverBlocks)
{
  FluidParams p;
  auto fluid = Fluid::make_local(box(20, 18, 16, FaceType::kPeriodic, FaceType::kPeriodic, FaceType::kPeriodic), p, {2, 1, 2});
  fluid->initialize([](Int3) { return CellInit{}; });
  std::vector<SphereState> s{sphere_at(10.3, 9.7, 8.1, 3.2), sphere_at(0.2, 17.5, 15.6, 2.7)};
  MovingSpheres bb(*fluid);
  bb.set_spheres(s);
  bb.place(*fluid);
  for (std::size_t k = 0; k < s.size(); ++k) EXPECT_EQ(bb.solid_cells(k), brute_count(s[k], {20, 18, 16})) << k;
  long long solid = 0;
  fluid->for_each_cell([&](Int3, const CellSample &c) { solid += c.type == kMovingSolid; });
  EXPECT_EQ(solid, brute_count(s[0], {20, 18, 16}) + brute_count(s[1], {20, 18, 16}));
}

// One-node sphere moving at U through fluid at rest with density rho: each of the 18 links gives
// (2 w rho - 6 w rho c.U - 2 w rho_G) c, whose sum is -6 rho sum_i w_i c_i c_i . U = -2 rho U.
// Lever arms c_i/2 are parallel to the link forces, so the torque is zero.
TEST(ParticlesUnit, OneNodeSphereForceIsMinusTwoRhoU)
{
  FluidParams p;
  const double rho = 1.05;
  auto fluid = Fluid::make_local(box(8, 8, 8, FaceType::kPeriodic, FaceType::kPeriodic, FaceType::kPeriodic), p);
  fluid->initialize([&](Int3) { CellInit c; c.rho = rho; return c; });
  SphereState s = sphere_at(4.0, 4.0, 4.0, 0.5);
  s.v[0] = 0.01;
  s.v[1] = -0.02;
  s.v[2] = 0.005;
  MovingSpheres bb(*fluid);
  bb.set_spheres(&s, 1);
  bb.place(*fluid);
  bb.before_stream(*fluid);
  ASSERT_EQ(bb.stats().links, 18);
  for (int d = 0; d < 3; ++d) {
    EXPECT_NEAR(bb.loads()[0].force[d], -2.0 * rho * s.v[d], 1e-15);
    EXPECT_NEAR(bb.loads()[0].torque[d], 0.0, 1e-16);
  }
}

// The loads computed before the stream equal what the stream-collide kernel itself accumulates in
// Block::solid_force (an independent code path), for translating and rotating spheres in a
// sheared flow, on 1 and on 4 blocks; the 4-block sum equals the 1-block result. Sphere 1 wraps
// around the periodic faces (a solid ghost beyond a periodic face is an image of an inner node:
// its links count for the sphere).
TEST(ParticlesUnit, LoadsMatchKernelSolidForceAndDecomposition)
{
  std::array<SphereLoad, 2> ref{};
  for (Int3 parts : {Int3{1, 1, 1}, Int3{2, 2, 1}}) {
    FluidParams p;
    p.tau = 0.7;
    auto fluid = Fluid::make_local(box(24, 20, 16, FaceType::kPeriodic, FaceType::kPeriodic, FaceType::kPeriodic), p, parts);
    fluid->initialize([](Int3 g) {
      CellInit c;
      c.u = {0.02 * std::sin(2 * M_PI * g.z / 16.0), 0.01 * std::cos(2 * M_PI * g.x / 24.0), 0.0};
      c.rho = 1.0 + 0.001 * std::sin(2 * M_PI * g.y / 20.0);
      return c;
    });
    std::vector<SphereState> s{sphere_at(11.6, 9.3, 7.8, 4.3), sphere_at(23.2, 1.0, 12.5, 2.9)};
    s[0].v[0] = 0.01;
    s[0].omega[2] = 0.003;
    s[1].v[2] = -0.02;
    s[1].omega[0] = -0.004;
    MovingSpheres bb(*fluid);
    fluid->record_solid_force();
    bb.set_spheres(s);
    bb.place(*fluid);
    LiquidStepper st(*fluid, Couplings{&bb});
    for (int k = 0; k < 5; ++k) {
      for (SphereState &q : s)
        for (int d = 0; d < 3; ++d) q.x[d] += q.v[d];
      bb.set_spheres(s);
      st.step();
    }
    // Kernel's per-node force, summed over interior solid nodes of each sphere.
    double kf[2][3] = {};
    for (const Block &b : fluid->blocks()) {
      const Int3 e = b.extent(), o = b.offset();
      const std::size_t n = b.ncells();
      for (int z = 0; z < e.z; ++z)
        for (int y = 0; y < e.y; ++y)
          for (int x = 0; x < e.x; ++x) {
            const std::size_t c = b.index(x, y, z);
            if (b.type(c) != kMovingSolid) continue;
            int k = -1;
            for (int q = 0; q < 2 && k < 0; ++q) {
              double r2 = 0.0;
              const int g[3] = {o.x + x, o.y + y, o.z + z};
              for (int d = 0; d < 3; ++d) {
                const double dd = particles::displacement(g[d], s[q].x[d], b.domain().size[d], true);
                r2 += dd * dd;
              }
              if (r2 < s[q].radius * s[q].radius) k = q;
            }
            ASSERT_GE(k, 0);
            for (int d = 0; d < 3; ++d) kf[k][d] += b.solid_force[d * n + c];
          }
    }
    for (int k = 0; k < 2; ++k)
      for (int d = 0; d < 3; ++d) {
        EXPECT_NEAR(bb.loads()[k].force[d], kf[k][d], 1e-13) << k << " " << d;
        if (parts.x == 1) {
          ref[k] = bb.loads()[k];
        } else {
          EXPECT_NEAR(bb.loads()[k].force[d], ref[k].force[d], 1e-13);
          EXPECT_NEAR(bb.loads()[k].torque[d], ref[k].torque[d], 1e-12);
        }
      }
  }
}

// Direct forcing: the fluid's momentum changes in one step by exactly minus the sum of the
// particle forces (the reaction enters through the Guo term), for moving, rotating, overlapping
// particles on 2 blocks.
TEST(ParticlesUnit, DirectForcingNewtonThirdLaw)
{
  FluidParams p;
  p.tau = 0.8;
  auto fluid = Fluid::make_local(box(20, 16, 16, FaceType::kPeriodic, FaceType::kPeriodic, FaceType::kPeriodic), p, {2, 1, 1});
  fluid->initialize([](Int3 g) {
    CellInit c;
    c.u = {0.01 * std::sin(2 * M_PI * g.y / 16.0), 0.0, 0.005 * std::cos(2 * M_PI * g.x / 20.0)};
    return c;
  });
  std::vector<SphereState> s{sphere_at(9.5, 8.2, 7.7, 3.5), sphere_at(13.9, 8.0, 8.1, 2.5),
                             sphere_at(0.3, 15.4, 0.2, 3.0)};
  s[0].v[1] = 0.01;
  s[1].omega[2] = 0.01;
  s[2].v[0] = -0.02;
  DirectForcing df(*fluid);
  df.set_particles(s);
  LiquidStepper st(*fluid, Couplings{&df});
  auto momentum = [&]() {
    std::array<double, 3> m{0, 0, 0};
    for (const Block &b : fluid->blocks()) {
      const Int3 e = b.extent();
      for (int z = 0; z < e.z; ++z)
        for (int y = 0; y < e.y; ++y)
          for (int x = 0; x < e.x; ++x)
            for (int i = 0; i < d3q19::kQ; ++i) {
              const double f = b.f(i, b.index(x, y, z));
              m[0] += d3q19::kCx[i] * f;
              m[1] += d3q19::kCy[i] * f;
              m[2] += d3q19::kCz[i] * f;
            }
    }
    return m;
  };
  for (int step = 0; step < 4; ++step) {
    const auto m0 = momentum();
    st.step();
    const auto m1 = momentum();
    double fsum[3] = {0, 0, 0}, fmax = 0.0;
    for (const SphereLoad &l : df.loads())
      for (int d = 0; d < 3; ++d) {
        fsum[d] += l.force[d];
        fmax = std::max(fmax, std::abs(l.force[d]));
      }
    ASSERT_GT(fmax, 1e-4);
    for (int d = 0; d < 3; ++d) EXPECT_NEAR(m1[d] - m0[d], -fsum[d], 1e-12) << "step " << step << " axis " << d;
  }
  EXPECT_EQ(df.stats().particles_outside_liquid, 0);
  EXPECT_EQ(df.stats().nodes_skipped, 0);
}

// Direct forcing is dead-beat at every node, next to a moving bounce-back solid included: the
// reaction uses the moments the collision itself sees (Ladd term of the moving links, gravity
// shift), so a node of one particle (w = 1) leaves the collision with momentum rho u_p + F/2
// (Guo: j* = j + F). A guess of u_f that ignored the Ladd term (the former separate gather)
// misses by ~6 w rho (c . u_w) per moving link.
TEST(ParticlesUnit, DirectForcingDeadBeatNextToMovingSolid)
{
  FluidParams p;
  p.tau = 0.7;
  p.gravity = {0.0, 0.0, -2e-5};
  auto fluid = Fluid::make_local(box(10, 10, 12, FaceType::kPeriodic, FaceType::kPeriodic, FaceType::kNoSlip), p);
  fluid->enable_moving_solids();
  const double uw[3] = {0.02, -0.01, 0.015};
  for (Block &b : fluid->blocks())
    for (std::size_t n = 0; n < b.ncells(); ++n)
      for (int d = 0; d < 3; ++d) b.solid_velocity.at(d, n) = uw[d];
  fluid->initialize([](Int3 g) {
    CellInit c;
    c.type = g.z == 3 ? kMovingSolid : kLiquid;    // a moving plate under the particle
    c.u = {0.01 * std::sin(0.6 * g.x), 0.004, -0.003 * std::cos(0.5 * g.y)};
    return c;
  });
  SphereState sp = sphere_at(4.7, 5.2, 5.6, 2.2);    // its lowest nodes sit right on the plate
  sp.v[0] = -0.01;
  sp.omega[2] = 0.004;
  DirectForcing df(*fluid);
  df.set_particles(&sp, 1);
  LiquidStepper st(*fluid, Couplings{&df});
  st.step();
  const Block &b = fluid->blocks()[0];
  const std::size_t n = b.ncells();
  int nodes = 0, on_plate = 0;
  double worst = 0.0, worst_u = 0.0, slip = 0.0;
  const Int3 e = b.extent();
  for (int z = 0; z < e.z; ++z)
    for (int y = 0; y < e.y; ++y)
      for (int x = 0; x < e.x; ++x) {
        const std::size_t c = b.index(x, y, z);
        const double *q = b.df_node(c);
        if (!q) continue;
        ++nodes;
        on_plate += z == 4;
        const double r[3] = {x - sp.x[0], y - sp.x[1], z - sp.x[2]};
        const double up[3] = {sp.v[0] - sp.omega[2] * r[1], sp.v[1] + sp.omega[2] * r[0], sp.v[2]};
        const double rho = q[0];    // the kernel's moments over A, B: rho, u_f
        double j[3] = {0, 0, 0};
        for (int i = 0; i < d3q19::kQ; ++i) {
          j[0] += d3q19::kCx[i] * b.f(i, c);
          j[1] += d3q19::kCy[i] * b.f(i, c);
          j[2] += d3q19::kCz[i] * b.f(i, c);
        }
        // Fluid::sample() reports the velocity the collision saw, the reaction included: at a
        // node of one particle (u_f + u_p)/2 (u_p itself would mean the reaction was left out).
        const CellSample smp = fluid->sample(b, c);
        for (int d = 0; d < 3; ++d) {
          worst = std::max(worst, std::abs(j[d] - (rho * up[d] + 0.5 * p.rho0 * p.gravity[d])));
          worst_u = std::max(worst_u, std::abs(smp.u[d] - 0.5 * (q[1 + d] + up[d])));
          slip = std::max(slip, std::abs(q[1 + d] - up[d]));
        }
      }
  (void)n;
  std::printf("[ measured ] dead-beat forcing: %d nodes (%d next to the moving plate), max |j* - rho u_p - F/2| %.2e; "
              "sampled velocity: max |u - (u_f + u_p)/2| %.2e, max |u_f - u_p| %.2e\n",
              nodes, on_plate, worst, worst_u, slip);
  EXPECT_GT(on_plate, 5);
  EXPECT_LT(worst, 1e-15);      // round-off of O(1e-2) momenta
  EXPECT_LT(worst_u, 1e-15);    // the same
  EXPECT_GT(slip, 1e-3);        // u_f and u_p differ: the check can fail
}

// Direct forcing near the surface: gas nodes are skipped, interface nodes weighted by fill and
// the particle is flagged.
TEST(ParticlesUnit, DirectForcingSkipsGasAndFlagsSurfaceParticles)
{
  FluidParams p;
  auto fluid = Fluid::make_local(box(12, 12, 12, FaceType::kPeriodic, FaceType::kPeriodic, FaceType::kNoSlip), p);
  fluid->initialize([](Int3 g) {
    CellInit c;
    c.type = g.z < 6 ? kLiquid : (g.z == 6 ? kInterface : kGas);
    c.fill = 0.5;
    c.u = {0.01, 0.0, 0.0};
    return c;
  });
  std::vector<SphereState> s{sphere_at(6.0, 6.0, 6.0, 1.5), sphere_at(6.0, 6.0, 2.0, 1.5)};
  DirectForcing df(*fluid);
  df.set_particles(s);
  // One step: the forcing acts in the kernel, the loads are summed after it (after_stream).
  StepHooks h;
  h.before_stream = [&](Fluid &f) { df.before_stream(f); };
  FreeSurfaceStepper st(*fluid, {}, h);
  st.step();
  EXPECT_THROW(df.loads(), Error);    // no after_stream hook: the loads are not summed
  df.after_stream(*fluid);
  // Nodes |r| < 1.5 around (6,6,6): 19 nodes (offsets with r^2 <= 2): 5 in z=5 (liquid),
  // 9 in z=6 (interface, fill 1/2), 5 in z=7 (gas).
  EXPECT_EQ(df.outside_liquid()[0], 1);
  EXPECT_EQ(df.outside_liquid()[1], 0);
  EXPECT_EQ(df.stats().particles_outside_liquid, 1);
  EXPECT_EQ(df.stats().nodes_interface, 9);
  EXPECT_EQ(df.stats().nodes_skipped, 5);
  // Fluid moves at u = 0.01 in x, particle at rest: F_x = sum w rho u_f. Liquid nodes see u_f = u.
  // Interface nodes pull their links from the gas above as the kernel reconstructs them,
  // f_i = f_i^eq(rho_G, u) + f_ib^eq(rho_G, u) - f_ib; with rho = rho_G and f = f^eq(u) that is
  // f_i^eq(u) exactly, so u_f = u too: F_x = 5 u + 9 * (1/2) * u. (The former bounce-back guess
  // gave u_f = 2u/3 there, i.e. (5 + 3) u: a u_f the collision never sees, so the forcing was not
  // dead-beat at interface nodes and a node at a gas pocket grew unstable, examples/impact mu=0.)
  EXPECT_NEAR(df.loads()[0].force[0], (5.0 + 4.5) * 0.01, 1e-12);
  EXPECT_NEAR(df.loads()[1].force[0], 19 * 0.01, 1e-12);
}

// Node sums of a sphere's node set (|r| < R, periodic minimum image), enumerated here
// independently of DirectForcing: R1_a = sum r_a, R2_ab = sum r_a r_b.
struct NodeMoments {
  double r1[3] = {0, 0, 0};
  double r2[3][3] = {};
};
NodeMoments node_moments(const SphereState &s, Int3 size)
{
  NodeMoments m;
  for (int z = 0; z < size.z; ++z)
    for (int y = 0; y < size.y; ++y)
      for (int x = 0; x < size.x; ++x) {
        const int g[3] = {x, y, z};
        double r[3], rr = 0.0;
        for (int d = 0; d < 3; ++d) {
          r[d] = particles::displacement(g[d], s.x[d], size[d], true);
          rr += r[d] * r[d];
        }
        if (!(rr < s.radius * s.radius)) continue;
        for (int a = 0; a < 3; ++a) {
          m.r1[a] += r[a];
          for (int b = 0; b < 3; ++b) m.r2[a][b] += r[a] * r[b];
        }
      }
  return m;
}

// Rigid motion in fluid at rest (first step: u_f = 0 exactly), so F_node = -rho (U + omega x r)
// and S_ab = -sum r_a F_b = rho (R1_a U_b + eps_bcd omega_c R2_ad): hand-computed from the node
// set. A rigid rotation has no symmetric part beyond what the off-centre R1 gives; the
// antisymmetric part is minus the torque, S_ab - S_ba = -eps_abc T_c, on 2 blocks.
TEST(ParticlesUnit, DirectForcingStressletOfRigidMotionInFluidAtRest)
{
  FluidParams p;
  p.tau = 0.8;
  const double rho = 1.03;
  const Int3 size{18, 16, 16};
  auto fluid = Fluid::make_local(box(size.x, size.y, size.z, FaceType::kPeriodic, FaceType::kPeriodic, FaceType::kPeriodic), p, {2, 1, 1});
  fluid->initialize([&](Int3) { CellInit c; c.rho = rho; return c; });
  SphereState s = sphere_at(8.7, 8.2, 7.6, 3.4);
  const double U[3] = {0.01, -0.004, 0.007}, w[3] = {0.002, -0.003, 0.0015};
  for (int d = 0; d < 3; ++d) {
    s.v[d] = U[d];
    s.omega[d] = w[d];
  }
  DirectForcing df(*fluid);
  df.set_particles(&s, 1);
  LiquidStepper st(*fluid, Couplings{&df});
  st.step();
  const NodeMoments m = node_moments(s, size);
  const double eps[3][3][3] = {{{0, 0, 0}, {0, 0, 1}, {0, -1, 0}},
                               {{0, 0, -1}, {0, 0, 0}, {1, 0, 0}},
                               {{0, 1, 0}, {-1, 0, 0}, {0, 0, 0}}};
  const SphereStresslet &S = df.stresslets()[0];
  const SphereLoad &L = df.loads()[0];
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      double e = rho * m.r1[a] * U[b];
      for (int c = 0; c < 3; ++c)
        for (int d = 0; d < 3; ++d) e += rho * eps[b][c][d] * w[c] * m.r2[a][d];
      // Round-off of ~150 node terms of size ~0.03 each.
      EXPECT_NEAR(S.s(a, b), e, 1e-13) << a << b;
      double anti = 0.0;
      for (int c = 0; c < 3; ++c) anti -= eps[a][b][c] * L.torque[c];
      EXPECT_NEAR(S.s(a, b) - S.s(b, a), anti, 1e-13) << a << b;
    }
  EXPECT_GT(std::abs(S.s(0, 1) - S.s(1, 0)), 1e-3);    // the rotation part is there at all
}

// A fixed sphere in a linear shear u = gamma y x (fluid initialised at equilibrium; one step):
// streaming an equilibrium with a linear field gives u_f = u at every node to O(gamma^2 r)
// (the third velocity moments vanish; the quadratic term leaves ~9 w c^4 gamma^2 y), so
// F_node = rho gamma y x and S = -rho M gamma e_y (x) e_x with M = sum y^2: S_yx = -rho M gamma,
// all else ~0. Its symmetric part -rho M E (E_xy = gamma/2) has zero trace. Tolerance 1e-4
// relative: the O(gamma) = 1e-5 relative quadratic terms, with a factor 10 of margin.
TEST(ParticlesUnit, DirectForcingStressletOfFixedSphereInShear)
{
  FluidParams p;
  p.tau = 0.9;
  const Int3 size{16, 16, 16};
  const double gamma = 1e-5;
  auto fluid = Fluid::make_local(box(size.x, size.y, size.z, FaceType::kPeriodic, FaceType::kPeriodic, FaceType::kPeriodic), p);
  fluid->initialize([&](Int3 g) {
    CellInit c;
    c.u = {gamma * (g.y - 8.0), 0.0, 0.0};
    return c;
  });
  SphereState s = sphere_at(8.0, 8.0, 8.0, 3.0);
  DirectForcing df(*fluid);
  df.set_particles(&s, 1);
  LiquidStepper st(*fluid, Couplings{&df});
  st.step();
  const double M = node_moments(s, size).r2[1][1];
  const double ref = M * gamma;
  const SphereStresslet &S = df.stresslets()[0];
  for (int k = 0; k < 9; ++k) EXPECT_NEAR(S.s(k / 3, k % 3), k == 3 ? -ref : 0.0, 1e-4 * ref) << k;
  EXPECT_NEAR(S.s.trace(), 0.0, 1e-4 * ref);
  EXPECT_NEAR(df.loads()[0].torque[2], -ref, 1e-4 * ref);
}

}    // namespace
}    // namespace lbfs::test
