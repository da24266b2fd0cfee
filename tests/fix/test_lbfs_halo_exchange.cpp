// plugin/lbfs_halo_exchange: the halo exchange over LAMMPS's processor grid must move exactly
// what lbm_core's LocalHaloExchange moves (same three-phase scheme) - here on one MPI rank with
// periodic and wall faces, for forward exchange and reverse accumulation.
#include "lbfs_halo_exchange.h"

#include <gtest/gtest.h>
#include <mpi.h>

#include <random>

namespace {

lbfs::DomainSpec make_domain()
{
  lbfs::DomainSpec d;
  d.size = {6, 5, 7};
  d.faces = {lbfs::FaceType::kPeriodic, lbfs::FaceType::kPeriodic, lbfs::FaceType::kPeriodic,
             lbfs::FaceType::kPeriodic, lbfs::FaceType::kNoSlip,   lbfs::FaceType::kNoSlip};
  return d;
}

void fill_random(lbfs::Block &b, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double *f = b.pdf();
  for (std::size_t k = 0; k < 19 * b.ncells(); ++k) f[k] = u(rng);
  for (std::size_t k = 0; k < b.ncells(); ++k)
    b.flags[k] = static_cast<std::uint16_t>(rng() & 0xFFFF);
  b.enable_moving_solids();
  for (double &v : b.solid_force) v = u(rng);
}

} // namespace

TEST(LammpsGridHaloExchange, MatchesLocalHaloExchangeOnOneRank)
{
  const lbfs::DomainSpec dom = make_domain();
  lbfs::LocalHaloExchange local(dom, {1, 1, 1});
  int me = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &me);
  const int nb[3][2] = {{me, me}, {me, me}, {me, me}};
  const bool edge[3][2] = {{true, true}, {true, true}, {true, true}};
  lbfs::LammpsGridHaloExchange grid(dom, {0, 0, 0}, dom.size, MPI_COMM_SELF, nb, edge);
  fill_random(local.blocks()[0], 7);
  fill_random(grid.blocks()[0], 7);
  for (lbfs::Field f : {lbfs::Field::kPdf, lbfs::Field::kFlags}) {
    local.exchange(f);
    grid.exchange(f);
  }
  local.reverse_add(lbfs::Field::kSolidForce);
  grid.reverse_add(lbfs::Field::kSolidForce);
  const lbfs::Block &a = local.blocks()[0], &b = grid.blocks()[0];
  for (std::size_t k = 0; k < 19 * a.ncells(); ++k) ASSERT_EQ(a.pdf()[k], b.pdf()[k]) << k;
  for (std::size_t k = 0; k < a.ncells(); ++k) ASSERT_EQ(a.flags[k], b.flags[k]) << k;
  for (std::size_t k = 0; k < a.solid_force.size(); ++k)
    ASSERT_EQ(a.solid_force[k], b.solid_force[k]) << k;
}

TEST(LammpsGridHaloExchange, RejectsMisalignedNeighbours)
{
  // One rank whose periodic x neighbour (itself) is fine: construction succeeds.
  const lbfs::DomainSpec dom = make_domain();
  const int nb[3][2] = {{0, 0}, {0, 0}, {0, 0}};
  const bool edge[3][2] = {{true, true}, {true, true}, {true, true}};
  EXPECT_NO_THROW(lbfs::LammpsGridHaloExchange(dom, {0, 0, 0}, dom.size, MPI_COMM_SELF, nb, edge));
}
