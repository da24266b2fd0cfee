// lbm_core over MPI (run under mpirun): MpiHaloExchange against the same run in one block.

#include "lbm_core/free_surface_stepper.h"
#include "lbm_core/halo_exchange_mpi.h"
#include "lbm_core/vtk_writer.h"
#include "test_util.h"

#include <gtest/gtest.h>
#include <mpi.h>

#include <cstdio>
#include <fstream>
#include <sstream>

namespace lbfs {
namespace {

MPI_Comm make_cart(bool periodic_flags)
{
  int size = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  int dims[3] = {0, 0, 0}, periods[3] = {periodic_flags, periodic_flags, periodic_flags};
  MPI_Dims_create(size, 3, dims);
  MPI_Comm cart;
  MPI_Cart_create(MPI_COMM_WORLD, 3, dims, periods, 0, &cart);
  return cart;
}

// A dam break with walls in x and z and periodic y; gravity and conversions every step.
std::unique_ptr<Fluid> dam(std::unique_ptr<HaloExchange> halo, const DomainSpec &d,
                           PdfPrecision precision = PdfPrecision::kDouble)
{
  FluidParams p;
  p.precision = precision;
  p.tau = 0.55;
  p.gravity = {0.0, 0.0, -1e-4};
  auto fluid = std::make_unique<Fluid>(d, p, std::move(halo));
  fluid->initialize([](Int3 c) {
    CellInit ci;
    ci.type = (c.x < 10 && c.z < 14 - (c.y % 3)) ? kLiquid : kGas;
    return ci;
  });
  return fluid;
}

TEST(Mpi, FreeSurfaceMatchesOneBlock)
{
  // Every rank also runs the whole box in one block and compares its own cells: the stages
  // only gather, so the fields agree to round-off (the pool share is the one global sum). Float
  // PDFs (the last case) travel as floats: the same agreement.
  for (int variant : {0, 1, 2}) {
    const bool lammps_like = variant > 0;    // LAMMPS's communicator is periodic everywhere
    const PdfPrecision prec = variant == 2 ? PdfPrecision::kFloat : PdfPrecision::kDouble;
    const DomainSpec d = test::box(24, 6, 18, FaceType::kNoSlip, FaceType::kPeriodic, FaceType::kNoSlip);
    MPI_Comm cart = make_cart(lammps_like);
    auto par = dam(std::make_unique<MpiHaloExchange>(d, cart), d, prec);
    auto ref = dam(std::make_unique<LocalHaloExchange>(d, Int3{1, 1, 1}), d, prec);
    FreeSurfaceStepper sp(*par), sr(*ref);
    for (int s = 0; s < 200; ++s) {
      sp.step();
      sr.step();
      ASSERT_NEAR(sp.stats().mass, sr.stats().mass, 1e-12 * sr.stats().mass) << "step " << s;
    }
    double dmax = 0.0;
    int type_diff = 0;
    par->for_each_cell([&](Int3 g, const CellSample &a) {
      const CellSample b = ref->sample(g);
      type_diff += a.type != b.type;
      dmax = std::max({dmax, std::abs(a.rho - b.rho), std::abs(a.fill - b.fill), std::abs(a.u[0] - b.u[0]),
                       std::abs(a.u[2] - b.u[2])});
    });
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    std::printf("[ measured ] rank %d (periodic cart %d, %s PDFs): %d type differences, max field difference %.2e, "
                "bottom force %.6e vs %.6e\n",
                rank, int(lammps_like), prec == PdfPrecision::kFloat ? "float" : "double", type_diff, dmax, sp.stats().wall_force[kZm][2], sr.stats().wall_force[kZm][2]);
    EXPECT_EQ(type_diff, 0);
    EXPECT_LT(dmax, 1e-13);
    EXPECT_NEAR(sp.stats().wall_force[kZm][2], sr.stats().wall_force[kZm][2], 1e-13);
    EXPECT_NEAR(par->total_mass(), ref->total_mass(), 1e-12 * ref->total_mass());
    MPI_Comm_free(&cart);
  }
}

TEST(Mpi, PvtiListsEveryRank)
{
  const DomainSpec d = test::box(8, 6, 10, FaceType::kPeriodic, FaceType::kPeriodic, FaceType::kNoSlip);
  MPI_Comm cart = make_cart(false);
  auto fluid = dam(std::make_unique<MpiHaloExchange>(d, cart), d);
  const std::string base = ::testing::TempDir() + "lbfs_mpi_vtk";
  const auto files = write_vti(*fluid, base);
  int rank = 0, size = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  EXPECT_EQ(files.size(), rank == 0 && size > 1 ? 2u : 1u);
  MPI_Barrier(MPI_COMM_WORLD);
  if (rank == 0 && size > 1) {
    std::ifstream in(base + ".pvti");
    std::stringstream ss;
    ss << in.rdbuf();
    for (int r = 0; r < size; ++r)
      EXPECT_NE(ss.str().find("lbfs_mpi_vtk_b" + std::to_string(r) + ".vti"), std::string::npos);
  }
  MPI_Barrier(MPI_COMM_WORLD);
  for (const auto &f : files) std::remove(f.c_str());
  MPI_Comm_free(&cart);
}

TEST(Mpi, BadCommunicatorThrows)
{
  const DomainSpec d = test::box(8, 6, 10, FaceType::kPeriodic, FaceType::kPeriodic, FaceType::kNoSlip);
  EXPECT_THROW(MpiHaloExchange(d, MPI_COMM_WORLD), Error);    // no Cartesian topology
}

}    // namespace
}    // namespace lbfs
