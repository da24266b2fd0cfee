// MpiHaloExchange built from a caller's process grid (as the LAMMPS plugin builds it from
// procgrid/myloc/procneigh): it must move exactly what LocalHaloExchange moves for the same
// split, refuse grids whose sub-boxes do not tile the box (on every rank), and batch its
// reductions into one collective per call. Run under mpirun (2 and 4 ranks).

#include "lbm_core/free_surface_stepper.h"
#include "lbm_core/halo_exchange_mpi.h"
#include "test_util.h"

#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <random>

namespace lbfs {
namespace {

struct Grid {
  ProcessGrid grid;
  Int3 offset, extent;
  int block = 0;    // index of this rank's box among LocalHaloExchange's blocks (x fastest)
};

// Rank r at coords (x fastest), neighbours wrapping around as LAMMPS's procneigh, boxes split
// evenly: the same split LocalHaloExchange makes with parts = dims.
Grid make_grid(const DomainSpec &d)
{
  int rank = 0, size = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  int dims[3] = {0, 0, 0};
  MPI_Dims_create(size, 3, dims);
  Grid g;
  g.grid.dims = {dims[0], dims[1], dims[2]};
  g.grid.coords = {rank % dims[0], (rank / dims[0]) % dims[1], rank / (dims[0] * dims[1])};
  auto rank_of = [&](Int3 c) { return c.x + dims[0] * (c.y + dims[1] * c.z); };
  for (int a = 0; a < 3; ++a) {
    for (int side = 0; side < 2; ++side) {
      Int3 c = g.grid.coords;
      c[a] = (c[a] + (side == 0 ? -1 : 1) + dims[a]) % dims[a];
      g.grid.neighbours[a][side] = rank_of(c);
    }
    const std::vector<int> cuts = split_evenly(d.size[a], dims[a]);
    g.offset[a] = cuts[g.grid.coords[a]];
    g.extent[a] = cuts[g.grid.coords[a] + 1] - cuts[g.grid.coords[a]];
  }
  g.block = rank;
  return g;
}

// The same pseudo-random content (ghosts included) for the same block index.
void fill_random(Block &b, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double *f = b.pdf();
  for (std::size_t k = 0; k < 19 * b.ncells(); ++k) f[k] = u(rng);
  for (std::size_t k = 0; k < b.ncells(); ++k) b.flags[k] = static_cast<std::uint16_t>(rng() & 0xFFFF);
  b.enable_solid_force();
  for (double &v : b.solid_force) v = u(rng);
}

TEST(MpiHalo, CallersGridMovesWhatLocalExchangeMoves)
{
  // Periodic and wall faces, one and several ranks along an axis (self messages included).
  for (const DomainSpec &d : {test::box(6, 5, 7, FaceType::kPeriodic, FaceType::kPeriodic, FaceType::kNoSlip),
                              test::box(6, 5, 7, FaceType::kNoSlip, FaceType::kPeriodic, FaceType::kFreeSlip)}) {
    const Grid g = make_grid(d);
    MpiHaloExchange mpi(d, MPI_COMM_WORLD, g.grid, g.offset, g.extent);
    LocalHaloExchange local(d, g.grid.dims);
    Block &a = local.blocks()[static_cast<std::size_t>(g.block)], &b = mpi.blocks()[0];
    ASSERT_EQ(a.offset(), b.offset());
    ASSERT_EQ(a.extent(), b.extent());
    for (std::size_t k = 0; k < local.blocks().size(); ++k) fill_random(local.blocks()[k], 7 + static_cast<unsigned>(k));
    fill_random(b, 7 + static_cast<unsigned>(g.block));
    for (Field f : {Field::kPdf, Field::kFlags}) {
      local.exchange(f);
      mpi.exchange(f);
    }
    local.reverse_add(Field::kSolidForce);
    mpi.reverse_add(Field::kSolidForce);
    // Bitwise: both copy the same values and add the same ghosts in the same order.
    for (std::size_t k = 0; k < 19 * a.ncells(); ++k) ASSERT_EQ(a.pdf()[k], b.pdf()[k]) << k;
    for (std::size_t k = 0; k < a.ncells(); ++k) ASSERT_EQ(a.flags[k], b.flags[k]) << k;
    for (std::size_t k = 0; k < a.solid_force.size(); ++k) ASSERT_EQ(a.solid_force[k], b.solid_force[k]) << k;
  }
}

TEST(MpiHalo, GridThatDoesNotTileTheBoxThrowsOnEveryRank)
{
  const DomainSpec d = test::box(6, 5, 7, FaceType::kPeriodic, FaceType::kPeriodic, FaceType::kNoSlip);
  Grid g = make_grid(d);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  // Rank 0's box loses its last x plane: its +x neighbour (or the +x box face) no longer
  // abuts it. Only rank 0 and its neighbour see it; the others must throw as well (no hang).
  if (rank == 0) g.extent.x -= 1;
  EXPECT_THROW(MpiHaloExchange(d, MPI_COMM_WORLD, g.grid, g.offset, g.extent), Error);
  const Grid ok = make_grid(d);
  EXPECT_NO_THROW(MpiHaloExchange(d, MPI_COMM_WORLD, ok.grid, ok.offset, ok.extent));
}

TEST(MpiHalo, ReduceBatchesSumsAndMaxesIntoOneCollective)
{
  const DomainSpec d = test::box(6, 5, 7, FaceType::kPeriodic, FaceType::kPeriodic, FaceType::kNoSlip);
  const Grid g = make_grid(d);
  MpiHaloExchange h(d, MPI_COMM_WORLD, g.grid, g.offset, g.extent);
  int rank = 0, size = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const double r = rank, p = size;
  // Small integers and halves: every partial sum is exact, so the expectations are exact.
  double sums[3] = {r + 1.0, 0.5 * r, 1.0}, maxes[2] = {r, -r};
  const long long before = h.collectives();
  h.reduce(sums, 3, maxes, 2);
  EXPECT_EQ(h.collectives() - before, 1);
  EXPECT_EQ(sums[0], p * (p + 1.0) / 2.0);
  EXPECT_EQ(sums[1], 0.25 * p * (p - 1.0));
  EXPECT_EQ(sums[2], p);
  EXPECT_EQ(maxes[0], p - 1.0);
  EXPECT_EQ(maxes[1], 0.0);
  // The one-kind paths and the shorthands.
  double only[2] = {1.0, r};
  h.sum(only, 2);
  EXPECT_EQ(only[0], p);
  EXPECT_EQ(h.max(-r), 0.0);
  EXPECT_EQ(h.sum(2LL), 2LL * size);
  EXPECT_EQ(h.collectives() - before, 4);
  // A NaN on one rank reaches every rank's max (the stability check relies on it).
  double nan_max = rank == size - 1 ? std::nan("") : 1.0, s = 1.0;
  h.reduce(&s, 1, &nan_max, 1);
  EXPECT_TRUE(std::isnan(nan_max));
}

// A collapsing dam for the step-level tests: liquid in x < xl, z < zl, gravity along -z.
FluidParams dam_params()
{
  FluidParams prm;
  prm.gravity = {0.0, 0.0, -1e-4};
  return prm;
}
void init_dam(Fluid &fluid, int xl, int zl)
{
  fluid.initialize([xl, zl](Int3 c) {
    CellInit ci;
    ci.type = c.x < xl && c.z < zl ? kLiquid : kGas;
    return ci;
  });
}

TEST(MpiHalo, FreeSurfaceStepIsTwoCollectives)
{
  // Stage 1 (mass, wall forces, max |u|, interface count) and stage 7 (interface count, pool,
  // conversions): one collective each, whatever the number of values.
  const DomainSpec d = test::box(12, 5, 10, FaceType::kNoSlip, FaceType::kPeriodic, FaceType::kNoSlip);
  const Grid g = make_grid(d);
  auto halo = std::make_unique<MpiHaloExchange>(d, MPI_COMM_WORLD, g.grid, g.offset, g.extent);
  const MpiHaloExchange &h = *halo;
  Fluid fluid(d, dam_params(), std::move(halo));
  init_dam(fluid, 6, 7);
  FreeSurfaceStepper stepper(fluid);
  const long long before = h.collectives();
  for (int s = 0; s < 10; ++s) stepper.step();
  EXPECT_EQ(h.collectives() - before, 20);
  EXPECT_GT(stepper.stats().n_interface, 0);
}

// Cells of one exchange from this rank to other ranks, by hand from the three-phase scheme: the
// x faces carry e.y e.z cells, the y faces (e.x + 2) e.z (x ghosts included), the z faces
// (e.x + 2)(e.y + 2). Closed boxes: only faces between ranks send.
long long face_cells(const Grid &g)
{
  const Int3 e = g.extent;
  const long long per_axis[3] = {1LL * e.y * e.z, (e.x + 2LL) * e.z, (e.x + 2LL) * (e.y + 2LL)};
  long long cells = 0;
  for (int a = 0; a < 3; ++a)
    for (int side = 0; side < 2; ++side) {
      const bool at_box_face = side == 0 ? g.grid.coords[a] == 0 : g.grid.coords[a] == g.grid.dims[a] - 1;
      if (!at_box_face) cells += per_axis[a];
    }
  return cells;
}

TEST(MpiHalo, TrafficPerStepIsTheFaceSlabsOfTheScheduledExchanges)
{
  // The scaling model of docs/performance.md rests on these numbers: one free-surface step
  // exchanges, after its stages (FreeSurfaceStepper::schedule()), flags 5 times (2 B), macro
  // once (4 doubles), excess once (4), fill once (1) and the PDFs once (19): 234 B per face cell,
  // and nothing else point-to-point.
  const DomainSpec d = test::box(12, 6, 8, FaceType::kNoSlip, FaceType::kNoSlip, FaceType::kNoSlip);
  const Grid g = make_grid(d);
  auto halo = std::make_unique<MpiHaloExchange>(d, MPI_COMM_WORLD, g.grid, g.offset, g.extent);
  const MpiHaloExchange &h = *halo;
  const long long cells = face_cells(g);
  // One exchange of one field first: its bytes are cells x components x element size.
  {
    const long long b0 = h.bytes_sent();
    halo->exchange(Field::kPdf);
    EXPECT_EQ(h.bytes_sent() - b0, cells * 19 * 8);
  }
  Fluid fluid(d, dam_params(), std::move(halo));
  init_dam(fluid, 7, 6);
  FreeSurfaceStepper stepper(fluid);
  const long long b0 = h.bytes_sent(), m0 = h.messages_sent();
  const int steps = 10;
  for (int s = 0; s < steps; ++s) stepper.step();
  const long long per_face_cell = 5 * 2 + (4 + 4 + 1 + 19) * 8;    // by hand: 234
  long long from_views = 0;    // the same from the fields as the exchange sees them
  Block &blk = fluid.blocks()[0];
  for (Field f : {Field::kFlags, Field::kFlags, Field::kFlags, Field::kFlags, Field::kFlags,
                  Field::kMacro, Field::kExcess, Field::kFill, Field::kPdf}) {
    const Block::FieldView v = blk.view(f);
    from_views += static_cast<long long>(v.ncomp) * static_cast<long long>(v.elem_size);
  }
  EXPECT_EQ(from_views, per_face_cell);
  EXPECT_EQ(h.bytes_sent() - b0, steps * cells * per_face_cell);
  int faces = 0;
  for (int a = 0; a < 3; ++a)
    faces += (g.grid.coords[a] > 0) + (g.grid.coords[a] < g.grid.dims[a] - 1);
  EXPECT_EQ(h.messages_sent() - m0, 9LL * steps * faces);    // 9 exchanges per step and face
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0)
    std::printf("[ measured ] rank 0 of a %d x %d x %d grid: %lld B and %lld messages per step (%lld face cells)\n",
                g.grid.dims.x, g.grid.dims.y, g.grid.dims.z, (h.bytes_sent() - b0) / steps,
                (h.messages_sent() - m0) / steps, cells);
}

}    // namespace
}    // namespace lbfs
