// LBFS: the lattice side file of fix lb/freesurface (lbfs_fluid_restart.h).

#include "lbfs_fluid_restart.h"

#include "lbm_core/types.h"

#include <algorithm>
#include <climits>
#include <cstring>
#include <vector>

namespace lbfs {
namespace {

constexpr char kMagic[8] = {'L', 'B', 'F', 'S', 'L', 'A', 'T', '\0'};
// Cells are moved in slabs of whole z-planes of about this size, so the I/O buffer stays
// small next to the fluid itself (hundreds of bytes per cell).
constexpr std::size_t kSlabBytes = std::size_t(32) << 20;

// The kCellValues values of local cell c, in file order.
void cell_values(const Block &b, std::size_t c, double *v)
{
  for (int i = 0; i < d3q19::kQ; ++i) *v++ = b.f(i, c);
  *v++ = b.flags[c];
  *v++ = b.fill[c];
  *v++ = b.mass[c];
  // The moments are state of interface cells only, the excess is scratch of one step (both
  // are held sparsely, block.h): 0 elsewhere, so the file does not depend on which rows a
  // rank happened to hold.
  const bool iface = b.type(c) == kInterface;
  for (int q = 0; q < 4; ++q) *v++ = iface ? b.macro.get(q, c) : 0.0;
  for (int q = 0; q < 4; ++q) *v++ = 0.0;
}

void set_cell_values(Block &b, std::size_t c, const double *v)
{
  for (int i = 0; i < d3q19::kQ; ++i) b.f(i, c) = *v++;
  b.flags[c] = static_cast<std::uint16_t>(*v++);
  b.fill[c] = *v++;
  b.mass[c] = *v++;
  const bool iface = b.type(c) == kInterface;    // the other cells' values are not used
  for (int q = 0; q < 4; ++q, ++v)
    if (iface) b.macro.at(q, c) = *v;
  // v[0..4): the excess, not state (written as 0; files of earlier versions hold scratch)
}

std::uint64_t mix(std::uint64_t x) // splitmix64's finaliser
{
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

int rank_of(MPI_Comm comm)
{
  int me = 0;
  MPI_Comm_rank(comm, &me);
  return me;
}

// Every rank calls this after a (collective) MPI call: if it failed anywhere, all ranks throw
// the same message, with the MPI error text of the lowest failing rank.
void agree(int rc, const char *what, const std::string &path, MPI_Comm comm)
{
  int nprocs = 1;
  MPI_Comm_size(comm, &nprocs);
  const int me = rank_of(comm);
  int first = rc == MPI_SUCCESS ? nprocs : me;
  MPI_Allreduce(MPI_IN_PLACE, &first, 1, MPI_INT, MPI_MIN, comm);
  if (first == nprocs) return;
  char text[MPI_MAX_ERROR_STRING + 1] = {0};
  int len = 0;
  if (me == first) MPI_Error_string(rc, text, &len);
  MPI_Bcast(text, MPI_MAX_ERROR_STRING, MPI_CHAR, first, comm);
  throw Error(std::string(what) + " of the lattice restart file '" + path + "' failed (rank " +
              std::to_string(first) + "): " + text);
}

// An open MPI file, closed (collectively) however the scope is left.
struct File {
  MPI_File fh = MPI_FILE_NULL;
  File(const std::string &path, int mode, MPI_Comm comm)
  {
    const int rc = MPI_File_open(comm, path.c_str(), mode, MPI_INFO_NULL, &fh);
    agree(rc, mode & MPI_MODE_RDONLY ? "opening" : "creating", path, comm);
  }
  ~File()
  {
    if (fh != MPI_FILE_NULL) MPI_File_close(&fh);
  }
  File(const File &) = delete;
  File &operator=(const File &) = delete;
};

// One cell (kCellValues doubles) and this rank's sub-box of the global lattice of cells.
struct CellTypes {
  MPI_Datatype cell = MPI_DATATYPE_NULL, box = MPI_DATATYPE_NULL;
  CellTypes(const Block &b, Int3 size)
  {
    MPI_Type_contiguous(kCellValues, MPI_DOUBLE, &cell);
    MPI_Type_commit(&cell);
    const Int3 o = b.offset(), e = b.extent();
    const int sizes[3] = {size.z, size.y, size.x}, sub[3] = {e.z, e.y, e.x},
              start[3] = {o.z, o.y, o.x};
    MPI_Type_create_subarray(3, sizes, sub, start, MPI_ORDER_C, cell, &box);
    MPI_Type_commit(&box);
  }
  ~CellTypes()
  {
    MPI_Type_free(&box);
    MPI_Type_free(&cell);
  }
  CellTypes(const CellTypes &) = delete;
  CellTypes &operator=(const CellTypes &) = delete;
};

// z-planes per slab, and the number of slabs every rank goes through (collective calls).
void slabs(const Block &b, MPI_Comm comm, int &planes, int &count)
{
  const Int3 e = b.extent();
  const std::size_t plane = static_cast<std::size_t>(e.x) * e.y * kCellValues * sizeof(double);
  planes = static_cast<int>(std::max<std::size_t>(1, kSlabBytes / std::max<std::size_t>(1, plane)));
  planes = std::min(planes, std::max(1, e.z));
  int mine = (e.z + planes - 1) / planes;
  MPI_Allreduce(&mine, &count, 1, MPI_INT, MPI_MAX, comm);
}

// Moves this rank's sub-box of b through a view of the open file, in slabs of whole z-planes
// (the same number of collective calls on every rank). Writing, cell(c, v) packs cell c into
// v before a slab goes out; reading, it unpacks v into cell c after a slab came in. The view
// advances this rank's file pointer through its sub-box in the same order.
template <class Cell>
void move_cells(MPI_File fh, const Block &b, Int3 size, bool writing, const std::string &path,
                MPI_Comm comm, Cell cell)
{
  const Int3 e = b.extent();
  CellTypes t(b, size);
  agree(MPI_File_set_view(fh, sizeof(LatticeFileHeader), t.cell, t.box, "native", MPI_INFO_NULL),
        "setting the view", path, comm);
  int planes = 1, nslab = 0;
  slabs(b, comm, planes, nslab);
  std::vector<double> buf(static_cast<std::size_t>(e.x) * e.y * planes * kCellValues);
  for (int s = 0; s < nslab; ++s) {
    const int z0 = std::min(e.z, s * planes), z1 = std::min(e.z, z0 + planes);
    const int n = (z1 - z0) * e.x * e.y;
    auto each = [&] {
      std::size_t k = 0;
      for (int z = z0; z < z1; ++z)
        for (int y = 0; y < e.y; ++y)
          for (int x = 0; x < e.x; ++x, k += kCellValues) cell(b.index(x, y, z), &buf[k]);
    };
    int rc;
    if (writing) {
      each();
      rc = MPI_File_write_all(fh, buf.data(), n, t.cell, MPI_STATUS_IGNORE);
    } else {
      MPI_Status st;
      rc = MPI_File_read_all(fh, buf.data(), n, t.cell, &st);
      int got = 0;
      if (rc == MPI_SUCCESS) MPI_Get_count(&st, t.cell, &got);
      if (rc == MPI_SUCCESS && got != n) rc = MPI_ERR_TRUNCATE; // a short read
    }
    agree(rc, writing ? "writing" : "reading", path, comm);
    if (!writing) each();
  }
}

std::string dims(const std::int64_t n[3])
{
  return std::to_string(n[0]) + " x " + std::to_string(n[1]) + " x " + std::to_string(n[2]);
}

} // namespace

std::int64_t lattice_file_bytes(Int3 size)
{
  return static_cast<std::int64_t>(sizeof(LatticeFileHeader)) +
         static_cast<std::int64_t>(size.x) * size.y * size.z * kCellValues *
             static_cast<std::int64_t>(sizeof(double));
}

std::uint64_t lattice_checksum(const Block &b, Int3 size, MPI_Comm comm)
{
  const Int3 o = b.offset(), e = b.extent();
  std::uint64_t sum = 0;
  double v[kCellValues];
  for (int z = 0; z < e.z; ++z)
    for (int y = 0; y < e.y; ++y)
      for (int x = 0; x < e.x; ++x) {
        cell_values(b, b.index(x, y, z), v);
        const std::uint64_t g =
            static_cast<std::uint64_t>(o.x + x) +
            static_cast<std::uint64_t>(size.x) * (static_cast<std::uint64_t>(o.y + y) +
                                                  static_cast<std::uint64_t>(size.y) * (o.z + z));
        std::uint64_t h = mix(g);
        for (double d : v) {
          std::uint64_t bits;
          std::memcpy(&bits, &d, sizeof bits);
          h = mix(h ^ bits);
        }
        sum += h;
      }
  std::uint64_t total = 0;
  MPI_Allreduce(&sum, &total, 1, MPI_UINT64_T, MPI_SUM, comm);
  return total;
}

void write_lattice_file(const std::string &path, const Block &b, Int3 size, std::uint64_t checksum,
                        MPI_Comm comm)
{
  File f(path, MPI_MODE_WRONLY | MPI_MODE_CREATE, comm);
  // An older, longer file of the same name must not leave a tail.
  agree(MPI_File_set_size(f.fh, lattice_file_bytes(size)), "sizing", path, comm);
  int rc = MPI_SUCCESS;
  if (rank_of(comm) == 0) {
    LatticeFileHeader h{};
    std::memcpy(h.magic, kMagic, sizeof kMagic);
    h.version = kLatticeFileVersion;
    h.size[0] = size.x;
    h.size[1] = size.y;
    h.size[2] = size.z;
    h.values_per_cell = kCellValues;
    h.checksum = checksum;
    h.header_bytes = sizeof(LatticeFileHeader);
    rc = MPI_File_write_at(f.fh, 0, &h, sizeof h, MPI_BYTE, MPI_STATUS_IGNORE);
  }
  agree(rc, "writing the header", path, comm);

  move_cells(f.fh, b, size, true, path, comm,
             [&](std::size_t c, double *v) { cell_values(b, c, v); });
}

void check_lattice_file(const std::string &path, Int3 size, std::uint64_t checksum, MPI_Comm comm)
{
  File f(path, MPI_MODE_RDONLY, comm);
  // Rank 0 reads the header and the length; every rank then judges the same values.
  LatticeFileHeader h{};
  MPI_Offset bytes = 0;
  int rc = MPI_SUCCESS;
  if (rank_of(comm) == 0) {
    rc = MPI_File_get_size(f.fh, &bytes);
    if (rc == MPI_SUCCESS && bytes >= static_cast<MPI_Offset>(sizeof h))
      rc = MPI_File_read_at(f.fh, 0, &h, sizeof h, MPI_BYTE, MPI_STATUS_IGNORE);
  }
  agree(rc, "reading the header", path, comm);
  MPI_Bcast(&h, sizeof h, MPI_BYTE, 0, comm);
  MPI_Bcast(&bytes, 1, MPI_OFFSET, 0, comm);

  const std::string what = "the lattice restart file '" + path + "' ";
  if (bytes < static_cast<MPI_Offset>(sizeof h) || std::memcmp(h.magic, kMagic, sizeof kMagic))
    throw Error(what + "is not an lb/freesurface lattice file");
  if (h.version != kLatticeFileVersion || h.header_bytes != sizeof h)
    throw Error(what + "has version " + std::to_string(h.version) + ", this LBFS reads version " +
                std::to_string(kLatticeFileVersion));
  const std::int64_t want[3] = {size.x, size.y, size.z};
  if (h.size[0] != want[0] || h.size[1] != want[1] || h.size[2] != want[2] ||
      h.values_per_cell != kCellValues)
    throw Error(what + "holds a " + dims(h.size) + " lattice of " +
                std::to_string(h.values_per_cell) + " values per cell; the restart record says " +
                dims(want) + " of " + std::to_string(kCellValues));
  if (h.checksum != checksum)
    throw Error(what + "belongs to another restart record (checksum differs): was it "
                       "overwritten by a later write_restart?");
  if (bytes != lattice_file_bytes(size))
    throw Error(what + "has " + std::to_string(bytes) + " bytes, expected " +
                std::to_string(lattice_file_bytes(size)) + " (truncated?)");
}

void read_lattice_file(const std::string &path, Block &b, Int3 size, std::uint64_t checksum,
                       MPI_Comm comm)
{
  check_lattice_file(path, size, checksum, comm);
  File f(path, MPI_MODE_RDONLY, comm);
  move_cells(f.fh, b, size, false, path, comm,
             [&](std::size_t c, const double *v) { set_cell_values(b, c, v); });
  if (lattice_checksum(b, size, comm) != checksum)
    throw Error("the lattice restart file '" + path +
                "' is corrupt: the cells read do not match its checksum");
}

} // namespace lbfs
