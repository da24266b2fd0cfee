#pragma once
// LBFS: the lattice of fix lb/freesurface in one binary side file next to a LAMMPS restart
// file, written and read by all ranks at once with collective MPI-IO. Every rank writes and
// reads only its own sub-box (an MPI subarray view of the file in global cell order), so no
// rank ever holds more than its part and a file written on P ranks is read on any Q ranks.
// No LAMMPS header: errors are lbfs::Error, thrown on every rank alike (collective checks).
//
// File layout (docs/fix_lb_freesurface.md, "Restart"): a 64-byte header (LatticeFileHeader),
// then for each cell in global order (x fastest, then y, then z) kCellValues doubles in the
// machine's byte order: the 19 PDFs of the current grid, the flag word, fill, mass, the
// interface moments (4: rho, u of interface cells, 0 elsewhere) and the excess-mass field (4:
// scratch of a step, written as 0 and ignored when read).

#include "lbm_core/block.h"
#include "lbm_core/d3q19.h"

#include <mpi.h>

#include <cstdint>
#include <string>

namespace lbfs {

constexpr int kCellValues = d3q19::kQ + 1 + 1 + 1 + 4 + 4;

struct LatticeFileHeader {
  char magic[8];                // "LBFSLAT" and a NUL
  std::int64_t version;         // kLatticeFileVersion
  std::int64_t size[3];         // global cells nx, ny, nz
  std::int64_t values_per_cell; // kCellValues
  std::uint64_t checksum;       // lattice_checksum() of the state written
  std::int64_t header_bytes;    // sizeof(LatticeFileHeader); the cells start here
};
static_assert(sizeof(LatticeFileHeader) == 64, "the side file header is 64 bytes");
constexpr std::int64_t kLatticeFileVersion = 1;

// Bytes of the side file of a lattice of `size` cells.
std::int64_t lattice_file_bytes(Int3 size);

// Checksum of the whole lattice, independent of the decomposition: the sum (mod 2^64) over
// all cells of a hash of the cell's global index and the bits of its kCellValues values.
// Collective over comm. `size` is the global lattice.
std::uint64_t lattice_checksum(const Block &b, Int3 size, MPI_Comm comm);

// Collective: writes this rank's interior cells of b into `path` (created or truncated).
void write_lattice_file(const std::string &path, const Block &b, Int3 size, std::uint64_t checksum,
                        MPI_Comm comm);

// Collective: opens `path` and checks its header and length against the expected lattice
// size and checksum; throws naming the file and the mismatch.
void check_lattice_file(const std::string &path, Int3 size, std::uint64_t checksum, MPI_Comm comm);

// Collective: check_lattice_file(), then reads this rank's interior cells into b and verifies
// the checksum of what was read. Ghost layers are not touched (exchange them afterwards).
void read_lattice_file(const std::string &path, Block &b, Int3 size, std::uint64_t checksum,
                       MPI_Comm comm);

} // namespace lbfs
