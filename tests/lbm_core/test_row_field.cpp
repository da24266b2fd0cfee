// RowField (lbm_core/row_field.h): the sparse per-cell fields of a block (interface moments,
// excess, moving-solid velocities). Expectations: a row not held reads 0 like the dense field
// it replaces; its memory is the rows held (hand-counted for a flat interface), not the cells;
// the halo moves it like a dense field (ghosts = owners' values, the dense code of test_halo_vtk).

#include "lbm_core/halo_exchange.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace lbfs {
namespace {

using test::box;

TEST(RowField, RowsNotHeldReadZeroAndCostNothing)
{
  RowField f;
  f.init(3, 16, 10);    // 10 rows of 16 cells, 3 components
  EXPECT_EQ(f.rows_held(), 0u);
  EXPECT_EQ(f.get(2, 5 * 16 + 3), 0.0);
  f.set(1, 5 * 16 + 3, 0.0);    // a zero allocates nothing
  EXPECT_EQ(f.rows_held(), 0u);
  EXPECT_THROW(f.ref(0, 3), Error);    // writes in parallel sweeps need a held row
  f.at(1, 5 * 16 + 3) = 2.5;
  f.set(0, 7 * 16, -1.0);
  EXPECT_EQ(f.rows_held(), 2u);
  EXPECT_EQ(f.get(1, 5 * 16 + 3), 2.5);
  EXPECT_EQ(f.get(0, 5 * 16 + 3), 0.0);    // other components and cells of the row start at 0
  EXPECT_EQ(f.get(0, 7 * 16), -1.0);
  // Pool: exactly the two rows (3 x 16 doubles each) plus 4 bytes per row of slots.
  EXPECT_GE(f.bytes(), 10 * 4 + 2 * 3 * 16 * 8u);
  EXPECT_LT(f.bytes(), 10 * 4 + 4 * 3 * 16 * 8u + 64);
  // A row of zeros is released (it reads the same); a row with a value is kept.
  f.set(0, 7 * 16, 0.0);
  f.release_if_empty(7);
  f.release_if_empty(5);
  EXPECT_EQ(f.rows_held(), 1u);
  EXPECT_EQ(f.get(1, 5 * 16 + 3), 2.5);
  // hold_rows: exactly the masked rows; released values are gone, new rows (the freed slot
  // reused) start at 0.
  unsigned char keep[10] = {0, 0, 1, 0, 0, 0, 0, 0, 0, 1};
  f.hold_rows(keep);
  EXPECT_EQ(f.rows_held(), 2u);
  EXPECT_EQ(f.get(1, 5 * 16 + 3), 0.0);
  for (int c = 0; c < 16; ++c) EXPECT_EQ(f.get(1, 2 * 16 + c), 0.0);
  f.ref(2, 9 * 16 + 15) = 4.0;
  EXPECT_EQ(f.get(2, 9 * 16 + 15), 4.0);
}

TEST(RowField, RowOfIsTheIntegerQuotient)
{
  // row_of() multiplies by a rounded reciprocal: it must equal c / len for every cell index,
  // including the last cell of each row and the first of the next, up to 2^32 cells (the
  // longest rows reach it with few rows: 4 bytes of slots per row are allocated).
  for (std::size_t len : {8u, 16u, 104u, 192u, 200u, 1000u, 4096u, 65536u}) {
    RowField f;
    const std::size_t rows = std::min(((std::size_t(1) << 32) - 1) / len, std::size_t(1) << 20);
    f.init(1, len, rows);
    for (std::size_t r : {std::size_t(0), std::size_t(1), std::size_t(7), rows / 3, rows / 2, rows - 1})
      for (std::size_t c : {r * len, r * len + len / 2, r * len + len - 1})
        ASSERT_EQ(f.row_of(c), c / len) << "len " << len << " cell " << c;
  }
  RowField big;    // rows longer than 2^16 and more than 2^32 cells: plain division
  big.init(1, 70000, 70000);
  const std::size_t c = (std::size_t(1) << 32) + 12345;
  EXPECT_EQ(big.row_of(c), c / 70000);
}

TEST(RowField, IntegerFieldWithAnEmptyValue)
{
  // MovingSpheres' owner map: -1 where no row is held, a row of -1 is released.
  BasicRowField<int> f(-1);
  f.init(1, 8, 4);
  EXPECT_EQ(f.get(0, 13), -1);
  f.set(0, 13, -1);
  EXPECT_EQ(f.rows_held(), 0u);
  f.set(0, 13, 2);
  EXPECT_EQ(f.get(0, 13), 2);
  EXPECT_EQ(f.get(0, 12), -1);    // the rest of the new row is empty, not 0
  f.set(0, 13, -1);
  f.release_if_empty(1);
  EXPECT_EQ(f.rows_held(), 0u);
}

TEST(RowField, FlatInterfaceHoldsThreeLayersOfRows)
{
  // One block 12 x 9 x 20 with an interface plane at z = 7: the surface rows are the rows (y, z)
  // within one row of an interface row, ghost rows included: z = 6, 7, 8 and y = -1 .. 9, i.e.
  // 3 x 11 rows; the dense field held 4 x ncells doubles.
  Block b(box(12, 9, 20, FaceType::kNoSlip, FaceType::kNoSlip, FaceType::kNoSlip), {0, 0, 0}, {12, 9, 20});
  b.for_each_interior([&](int, int, int z, std::size_t c) { b.set_type(c, z < 7 ? kLiquid : z == 7 ? kInterface : kGas); });
  b.hold_surface_rows();
  EXPECT_EQ(b.macro.rows_held(), 3u * 11u);
  EXPECT_EQ(b.excess.rows_held(), 3u * 11u);
  for (int z = -1; z <= 20; ++z)
    for (int y = -1; y <= 9; ++y)
      EXPECT_EQ(b.macro.held(b.index(0, y, z) / b.stride_extent().x), z >= 6 && z <= 8) << y << " " << z;
  const std::size_t dense = 4 * b.ncells() * sizeof(double);
  EXPECT_LT(b.macro.bytes(), dense * 3 * 2 / 20);    // 3 of 22 z-layers, at most twice for growth
  // The interface moves up: the rows follow, the old ones are released.
  b.for_each_interior([&](int, int, int z, std::size_t c) { b.set_type(c, z < 12 ? kLiquid : z == 12 ? kInterface : kGas); });
  b.hold_surface_rows();
  EXPECT_EQ(b.macro.rows_held(), 3u * 11u);
  EXPECT_TRUE(b.macro.held(b.index(0, 0, 13) / b.stride_extent().x));
  EXPECT_FALSE(b.macro.held(b.index(0, 0, 7) / b.stride_extent().x));
  // bytes() counts the fields held: the dense ones and the pools.
  std::size_t sum = 0;
  for (const auto &f : b.bytes_by_field()) sum += f.second;
  EXPECT_EQ(b.bytes(), sum);
  EXPECT_GE(b.bytes(), (19 * 8 + 2 + 8 + 8) * b.ncells());    // one PDF array (Block::pdf)
}

double code(int x, int y, int z) { return 1.0 + x + 100.0 * y + 10000.0 * z; }

TEST(RowField, HaloMovesSparseFieldsLikeDenseOnes)
{
  // A few cells per block carry values (components differ); after exchange(kMacro) every ghost
  // holds its owner's value or 0 (as the dense field would), ghosts beyond walls stay 0.
  const DomainSpec d = box(7, 5, 6, FaceType::kPeriodic, FaceType::kPeriodic, FaceType::kNoSlip);
  auto has_value = [](Int3 g) { return (g.x + 2 * g.y + 3 * g.z) % 5 == 0; };
  for (Int3 parts : {Int3{1, 1, 1}, Int3{2, 3, 2}, Int3{3, 1, 2}}) {
    LocalHaloExchange halo(d, parts);
    for (Block &b : halo.blocks())
      b.for_each_interior([&](int x, int y, int z, std::size_t c) {
        const Int3 g{b.offset().x + x, b.offset().y + y, b.offset().z + z};
        if (has_value(g))
          for (int k = 0; k < 4; ++k) b.macro.at(k, c) = code(g.x, g.y, g.z) + 0.25 * k;
      });
    halo.exchange(Field::kMacro);
    for (Block &b : halo.blocks())
      for (int z = -1; z <= b.extent().z; ++z)
        for (int y = -1; y <= b.extent().y; ++y)
          for (int x = -1; x <= b.extent().x; ++x) {
            Int3 g{b.offset().x + x, b.offset().y + y, b.offset().z + z};
            bool inside = true;
            for (int a = 0; a < 3; ++a) {
              if (g[a] >= 0 && g[a] < d.size[a]) continue;
              if (!d.periodic(a)) inside = false;
              g[a] = (g[a] + d.size[a]) % d.size[a];
            }
            for (int k = 0; k < 4; ++k) {
              const double expect = inside && has_value(g) ? code(g.x, g.y, g.z) + 0.25 * k : 0.0;
              ASSERT_EQ(b.macro.get(k, b.index(x, y, z)), expect) << x << "," << y << "," << z;
            }
          }
  }
}

}    // namespace
}    // namespace lbfs
