// plugin/lbfs_fluid_restart: the lattice side file of fix lb/freesurface. Written by the ranks
// of MPI_COMM_WORLD in z-slabs, read back in x-slabs on the same ranks and whole on each rank
// alone (MPI_COMM_SELF): every cell must come back bit for bit (the interface moments of
// interface cells only; the excess, scratch, is stored as 0), and the bytes on disk must be
// the documented layout (64-byte header, then cell g = x + nx (y + ny z) at 64 + 240 g). One
// lattice has more than 2^31 cells (a 516 GB file, sparse: only a few planes are written), far
// past the 2 GB that one LAMMPS restart record can hold. Run under mpirun with 2 and 3 ranks.
#include "lbfs_fluid_restart.h"

#include "lbm_core/types.h"

#include <gtest/gtest.h>
#include <mpi.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

namespace {

int world_rank()
{
  int me = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &me);
  return me;
}

int world_size()
{
  int n = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}

// The test value k of the cell with global index g (exact in double; k = 19 is the flag word).
double value(long long g, int k)
{
  return k == 19 ? static_cast<double>((g * 7) % 65536) : static_cast<double>(g) * 64.0 + k + 0.25;
}

// What the file holds for value k of cell g: the interface moments (22..25) of interface cells
// only, 0 for the others; the excess (26..29, scratch of a step) always 0.
double stored(long long g, int k)
{
  const bool iface = (static_cast<long long>(value(g, 19)) & 0xFF) == lbfs::kInterface;
  if (k >= 26 || (k >= 22 && !iface)) return 0.0;
  return value(g, k);
}

long long gindex(lbfs::Int3 n, long long x, long long y, long long z)
{
  return x + n.x * (y + n.y * z);
}

// Part r of n of [lo, lo + len).
void split(int lo, int len, int r, int n, int &start, int &count)
{
  start = lo + static_cast<int>(static_cast<long long>(len) * r / n);
  count = lo + static_cast<int>(static_cast<long long>(len) * (r + 1) / n) - start;
}

lbfs::DomainSpec domain(lbfs::Int3 n)
{
  lbfs::DomainSpec d;
  d.size = n;
  return d;
}

// Cell values of a block through the same accessors the fix uses.
void fill(lbfs::Block &b, lbfs::Int3 n)
{
  const lbfs::Int3 o = b.offset(), e = b.extent();
  for (int z = 0; z < e.z; ++z)
    for (int y = 0; y < e.y; ++y)
      for (int x = 0; x < e.x; ++x) {
        const std::size_t c = b.index(x, y, z);
        const long long g = gindex(n, o.x + x, o.y + y, o.z + z);
        for (int i = 0; i < 19; ++i) b.f(i, c) = value(g, i);
        b.flags[c] = static_cast<std::uint16_t>(value(g, 19));
        b.fill[c] = value(g, 20);
        b.mass[c] = value(g, 21);
        for (int q = 0; q < 4; ++q) b.macro.at(q, c) = value(g, 22 + q);
        for (int q = 0; q < 4; ++q) b.excess.at(q, c) = value(g, 26 + q);
      }
}

// Number of cells of b that differ from the expected values.
long long wrong_cells(const lbfs::Block &b, lbfs::Int3 n)
{
  const lbfs::Int3 o = b.offset(), e = b.extent();
  long long bad = 0;
  for (int z = 0; z < e.z; ++z)
    for (int y = 0; y < e.y; ++y)
      for (int x = 0; x < e.x; ++x) {
        const std::size_t c = b.index(x, y, z);
        const long long g = gindex(n, o.x + x, o.y + y, o.z + z);
        bool ok =
            b.flags[c] == value(g, 19) && b.fill[c] == value(g, 20) && b.mass[c] == value(g, 21);
        for (int i = 0; i < 19; ++i) ok = ok && b.f(i, c) == value(g, i);
        for (int q = 0; q < 4; ++q)
          ok = ok && b.macro.get(q, c) == stored(g, 22 + q) && b.excess.get(q, c) == 0.0;
        bad += !ok;
      }
  return bad;
}

// The values of cell g read straight from the file (independent of the MPI-IO code).
bool cell_on_disk_is(const std::string &path, lbfs::Int3 n, long long x, long long y, long long z)
{
  std::ifstream in(path, std::ios::binary);
  const long long g = gindex(n, x, y, z);
  in.seekg(64 + g * lbfs::kCellValues * static_cast<long long>(sizeof(double)));
  double v[lbfs::kCellValues];
  in.read(reinterpret_cast<char *>(v), sizeof v);
  if (!in) return false;
  for (int k = 0; k < lbfs::kCellValues; ++k)
    if (v[k] != stored(g, k)) return false;
  return true;
}

// Writes the box [lo, lo + len) split along z over the world, reads it back split along x
// and whole on each rank alone; returns the number of wrong cells over all ranks.
long long round_trip(const std::string &path, lbfs::Int3 n, lbfs::Int3 lo, lbfs::Int3 len)
{
  const int me = world_rank(), np = world_size();
  const lbfs::DomainSpec dom = domain(n);
  std::uint64_t sum = 0;
  {
    int z0, nz;
    split(lo.z, len.z, me, np, z0, nz);
    lbfs::Block w(dom, {lo.x, lo.y, z0}, {len.x, len.y, nz});
    fill(w, n);
    sum = lbfs::lattice_checksum(w, n, MPI_COMM_WORLD);
    lbfs::write_lattice_file(path, w, n, sum, MPI_COMM_WORLD);
  }
  int x0, nx;
  split(lo.x, len.x, me, np, x0, nx);
  lbfs::Block r(dom, {x0, lo.y, lo.z}, {nx, len.y, len.z});
  lbfs::read_lattice_file(path, r, n, sum, MPI_COMM_WORLD);
  long long bad = wrong_cells(r, n);
  lbfs::Block whole(dom, lo, len);
  lbfs::read_lattice_file(path, whole, n, sum, MPI_COMM_SELF);
  bad += wrong_cells(whole, n);
  long long all = 0;
  MPI_Allreduce(&bad, &all, 1, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
  return all;
}

// Whether the file system of the working directory keeps holes (a 64 MB probe).
bool holes_are_free(const std::string &path)
{
  const char *probe = path.c_str();
  FILE *f = std::fopen(probe, "wb");
  if (!f) return false;
  const bool sized = ftruncate(fileno(f), 64LL << 20) == 0;
  std::fclose(f);
  struct stat st {};
  const bool sparse = sized && stat(probe, &st) == 0 && st.st_blocks * 512LL < (1LL << 20);
  std::remove(probe);
  return sparse;
}

std::string name(const char *what)
{
  return std::string("lfr_np") + std::to_string(world_size()) + "_" + what + ".lbfs";
}

} // namespace

TEST(LatticeRestartFile, WrittenOnPRanksReadOnQInGlobalCellOrder)
{
  const lbfs::Int3 n{13, 7, 9}; // odd sizes: uneven slabs, rows not a multiple of the padding
  const std::string path = name("small");
  EXPECT_EQ(round_trip(path, n, {0, 0, 0}, n), 0);
  struct stat st {};
  ASSERT_EQ(stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_size, lbfs::lattice_file_bytes(n));
  EXPECT_EQ(st.st_size, 64 + 13LL * 7 * 9 * 30 * 8);
  EXPECT_TRUE(cell_on_disk_is(path, n, 0, 0, 0));
  EXPECT_TRUE(cell_on_disk_is(path, n, 12, 0, 0));
  EXPECT_TRUE(cell_on_disk_is(path, n, 5, 6, 4));
  EXPECT_TRUE(cell_on_disk_is(path, n, 12, 6, 8));
  MPI_Barrier(MPI_COMM_WORLD);
  if (world_rank() == 0) std::remove(path.c_str());
}

TEST(LatticeRestartFile, BeyondTwoGigabytesAndTwoToThe31Cells)
{
  // 16 x 16 x 8.4 million cells = 2.15e9 > 2^31 cells; the last 8 planes per rank are written.
  const lbfs::Int3 n{16, 16, 8400000};
  const long long cells = 16LL * 16 * n.z;
  ASSERT_GT(cells, 2147483648LL);
  int sparse = world_rank() == 0 ? holes_are_free(name("probe")) : 0;
  MPI_Bcast(&sparse, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (!sparse)
    GTEST_SKIP() << "this file system does not keep holes: a 516 GB file would be written";
  const int planes = 8 * world_size();
  const std::string path = name("huge");
  EXPECT_EQ(round_trip(path, n, {0, 0, n.z - planes}, {n.x, n.y, planes}), 0);
  struct stat st {};
  ASSERT_EQ(stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_size, lbfs::lattice_file_bytes(n));
  EXPECT_GT(st.st_size, 250 * 2000000000LL); // 250 times the old 2 GB record cap
  // Only the written planes take disk space (MPI-IO did not fill the hole).
  const long long on_disk = static_cast<long long>(st.st_blocks) * 512;
  std::printf("[ huge ] %lld cells, file %.1f GB, on disk %.2f MB\n", cells, st.st_size / 1e9,
              on_disk / 1e6);
  EXPECT_LT(on_disk, 64LL << 20);
  EXPECT_TRUE(cell_on_disk_is(path, n, 15, 15, n.z - 1));
  EXPECT_TRUE(cell_on_disk_is(path, n, 3, 9, n.z - planes));
  MPI_Barrier(MPI_COMM_WORLD);
  if (world_rank() == 0) std::remove(path.c_str());
}

TEST(LatticeRestartFile, MissingOrMismatchedFileIsAnErrorNamingIt)
{
  const lbfs::Int3 n{6, 5, 4};
  const std::string path = name("bad");
  const lbfs::DomainSpec dom = domain(n);
  lbfs::Block b(dom, {0, 0, 0}, n);
  fill(b, n);
  const std::uint64_t sum = lbfs::lattice_checksum(b, n, MPI_COMM_SELF);
  auto message = [&](lbfs::Int3 size, std::uint64_t s, const std::string &p) {
    try {
      lbfs::check_lattice_file(p, size, s, MPI_COMM_WORLD);
    } catch (lbfs::Error &e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  if (world_rank() == 0) lbfs::write_lattice_file(path, b, n, sum, MPI_COMM_SELF);
  MPI_Barrier(MPI_COMM_WORLD);
  EXPECT_EQ(message(n, sum, path), "no error");
  EXPECT_NE(message({6, 5, 5}, sum, path).find("'" + path + "' holds a 6 x 5 x 4 lattice"),
            std::string::npos)
      << message({6, 5, 5}, sum, path);
  EXPECT_NE(message(n, sum + 1, path).find("'" + path + "' belongs to another restart record"),
            std::string::npos);
  EXPECT_NE(message(n, sum, "nowhere.lbfs")
                .find("opening of the lattice restart file "
                      "'nowhere.lbfs' failed"),
            std::string::npos)
      << message(n, sum, "nowhere.lbfs");
  MPI_Barrier(MPI_COMM_WORLD);
  if (world_rank() == 0) std::remove(path.c_str());
}
