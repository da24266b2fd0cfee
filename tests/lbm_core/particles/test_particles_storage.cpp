// Direct forcing's compact storage (Block::df_slot -> df_pool): the slots hold exactly the
// coefficients a dense per-cell sum would (A = sum of w, B = sum of w u_p over the particles
// covering the cell, in particle order), no cell without a forced node has a slot, the previous
// call's slots are cleared, and the storage grows with the forced nodes, not with the lattice.
#include "particle_scenarios.h"

#include <Eigen/Geometry>    // cross()
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

namespace lbfs::test {
namespace {

struct Expected {
  std::vector<std::vector<double>> coef;    // per block: 4 per cell (A, B), dense
  long long liquid = 0, interface = 0, skipped = 0;
};

// Brute force over every interior cell, every particle (in order) and its periodic images.
Expected brute_force(const Fluid &fluid, const std::vector<SphereState> &s)
{
  Expected ex;
  for (const Block &b : fluid.blocks()) {
    std::vector<double> c4(4 * b.ncells(), 0.0);
    const Int3 o = b.offset(), L = b.domain().size;
    b.for_each_interior([&](int x, int y, int z, std::size_t c) {
      for (const SphereState &p : s)
        for (int iz = -1; iz <= 1; ++iz)
          for (int iy = -1; iy <= 1; ++iy)
            for (int ix = -1; ix <= 1; ++ix) {
              const int im[3] = {ix, iy, iz};
              bool ok = true;
              double cen[3];
              for (int d = 0; d < 3; ++d) {
                ok = ok && (im[d] == 0 || b.domain().periodic(d));
                cen[d] = p.x[d] + im[d] * L[d];
              }
              if (!ok) continue;
              const double rx = x + o.x - cen[0], ry = y + o.y - cen[1], rz = z + o.z - cen[2];
              if (!(rx * rx + ry * ry + rz * rz < p.radius * p.radius)) continue;
              const std::uint8_t t = b.type(c);
              if (t != kLiquid && t != kInterface) {
                ++ex.skipped;
                continue;
              }
              const double w = t == kLiquid ? 1.0 : std::clamp(b.fill[c], 0.0, 1.0);
              ++(t == kLiquid ? ex.liquid : ex.interface);
              const Eigen::Vector3d u = p.v + p.omega.cross(Eigen::Vector3d(rx, ry, rz));
              c4[4 * c] += w;
              for (int d = 0; d < 3; ++d) c4[4 * c + 1 + d] += w * u[d];
            }
    });
    ex.coef.push_back(std::move(c4));
  }
  return ex;
}

// Compares the slots with the dense sums: the same additions in the same order, so exactly.
void expect_slots(const Fluid &fluid, const Expected &ex, const DirectForcing &df, const char *what)
{
  long long forced = 0, wrong = 0;
  for (std::size_t bi = 0; bi < fluid.blocks().size(); ++bi) {
    const Block &b = fluid.blocks()[bi];
    b.for_each_interior([&](int, int, int, std::size_t c) {
      const double *e = ex.coef[bi].data() + 4 * c;
      const double *q = b.df_node(c);
      if (e[0] == 0.0) {    // no forced node (or only weight 0): no slot
        wrong += q != nullptr;
        return;
      }
      ++forced;
      if (!q || q[0] != e[0] || q[1] != e[1] || q[2] != e[2] || q[3] != e[3]) ++wrong;
    });
  }
  EXPECT_EQ(wrong, 0) << what;
  EXPECT_GT(forced, 100) << what;
  EXPECT_EQ(df.stats().nodes_liquid, ex.liquid) << what;
  EXPECT_EQ(df.stats().nodes_interface, ex.interface) << what;
  EXPECT_EQ(df.stats().nodes_skipped, ex.skipped) << what;
}

// Overlapping particles, a particle wrapping around the periodic faces and across the block
// border, one through the surface (interface nodes, some of fill 0, and gas nodes), moving and
// rotating; then all moved: the old slots must be gone.
TEST(ParticlesStorage, SlotsHoldTheDenseSumsAndAreClearedEachCall)
{
  FluidParams p;
  auto fluid = Fluid::make_local(box(20, 16, 14, FaceType::kPeriodic, FaceType::kPeriodic, FaceType::kNoSlip), p, {2, 1, 1});
  fluid->initialize([](Int3 g) {
    CellInit c;
    c.type = g.z < 7 ? kLiquid : (g.z == 7 ? kInterface : kGas);
    c.fill = g.x % 5 == 0 ? 0.0 : 0.6;
    return c;
  });
  std::vector<SphereState> s{sphere_at(6.0, 8.0, 4.5, 3.0), sphere_at(9.5, 8.2, 5.0, 2.5),
                             sphere_at(0.5, 15.5, 3.5, 2.5), sphere_at(14.2, 5.1, 6.8, 2.6),
                             sphere_at(10.1, 3.3, 2.9, 1.8)};
  for (std::size_t k = 0; k < s.size(); ++k) {
    s[k].v = {0.01 * (k + 1), -0.004 * k, 0.002};
    s[k].omega = {0.003, -0.001 * k, 0.005};
  }
  DirectForcing df(*fluid);
  df.set_particles(s);
  df.before_stream(*fluid);
  expect_slots(*fluid, brute_force(*fluid, s), df, "first call");
  // Storage: 4 bytes per cell for the slot index, one 64-byte slot per node and the spans (8
  // bytes per row of each particle's box of at most 2a + 1 rows squared), not the 64 bytes per
  // cell of dense coefficients and moments.
  std::size_t cells = 0, rows = 0;
  for (const Block &b : fluid->blocks()) cells += b.ncells();
  for (const SphereState &q : s) rows += static_cast<std::size_t>((2 * q.radius + 1) * (2 * q.radius + 1)) * 8;
  const long long nodes = df.stats().nodes_liquid + df.stats().nodes_interface + df.stats().nodes_skipped;
  EXPECT_LE(df.bytes(*fluid), 4 * cells + 64 * static_cast<std::size_t>(nodes) + 8 * rows + 4096);
  std::printf("[ measured ] direct forcing storage %zu B for %zu cells and %lld nodes\n", df.bytes(*fluid), cells, nodes);
  df.after_stream(*fluid);
  for (SphereState &q : s) q.x += Eigen::Vector3d(0.7, -0.4, 0.3);
  df.set_particles(s);
  df.before_stream(*fluid);
  expect_slots(*fluid, brute_force(*fluid, s), df, "after moving");
  df.after_stream(*fluid);
}

}    // namespace
}    // namespace lbfs::test
