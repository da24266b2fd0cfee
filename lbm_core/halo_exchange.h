#pragma once
// Ghost-layer exchange between the sub-boxes of a decomposed lattice.
//
// A HaloExchange owns the blocks of this process and knows their neighbours. Implementations:
//   LocalHaloExchange - N blocks in one process (tests run a box as N sub-domains with it);
//   MpiHaloExchange   - one block per rank of a process grid (halo_exchange_mpi.h).
// Both use the same three-phase scheme (x, then y including x ghosts, then z including x and y
// ghosts), so edges and corners arrive without diagonal messages.

#include "block.h"
#include "types.h"

#include <array>
#include <cstddef>
#include <vector>

namespace lbfs {

// Half-open box of local coordinates.
struct Region {
  Int3 lo, hi;
  std::size_t count() const
  {
    return static_cast<std::size_t>(hi.x - lo.x) * (hi.y - lo.y) * (hi.z - lo.z);
  }
};

class HaloExchange {
 public:
  virtual ~HaloExchange() = default;

  std::vector<Block> &blocks() { return blocks_; }
  const std::vector<Block> &blocks() const { return blocks_; }

  // Ghost cells <- owning cells (periodic faces wrap); ghosts on wall faces are left alone.
  virtual void exchange(Field f) = 0;
  // Owning cells += ghost cells, then ghosts are zeroed (for scattered accumulations).
  virtual void reverse_add(Field f) = 0;
  // Ghost PDFs for the next pull only: afterwards every ghost holds the directions that point
  // into the block from it (what stream-collide reads); its other directions are unspecified.
  // For steppers whose hooks cannot read ghost PDFs (LiquidStepper without hooks). Default: the
  // full exchange(Field::kPdf).
  virtual void exchange_streamed_pdfs() { exchange(Field::kPdf); }

  // Reductions over all processes. reduce() is the batched one - one collective for a whole
  // stage: sums[0..nsum) are summed and maxes[0..nmax) maximised, in place. Counts may travel
  // in `sums` as doubles (exact below 2^53). The others are shorthands for one value.
  virtual void reduce(double *sums, int nsum, double *maxes, int nmax) = 0;
  virtual long long sum(long long local) = 0;    // exact integer sum
  double sum(double local)
  {
    reduce(&local, 1, nullptr, 0);
    return local;
  }
  double max(double local)
  {
    reduce(nullptr, 0, &local, 1);
    return local;
  }
  void sum(double *v, int n) { reduce(v, n, nullptr, 0); }
  // Boxes (offset, extent) of all blocks of all processes, in global order (for .pvti files).
  virtual std::vector<std::array<Int3, 2>> all_boxes() = 0;
  virtual int rank() const { return 0; }

  // The send slab (interior cells next to face 2d+side) and the receive slab (ghost cells
  // beyond it) of phase d of the three-phase scheme.
  static Region send_region(const Block &b, int d, int side);
  static Region ghost_region(const Block &b, int d, int side);
  // Copy a region's elements of field f to/from a contiguous buffer.
  static void pack(Block &b, Field f, const Region &r, std::vector<unsigned char> &buf);
  static void unpack(Block &b, Field f, const Region &r, const std::vector<unsigned char> &buf,
                     bool add);
  static void zero(Block &b, Field f, const Region &r);

 protected:
  std::vector<Block> blocks_;
};

// Splits n cells into `parts` nearly equal pieces; returns the offsets (size parts + 1).
std::vector<int> split_evenly(int n, int parts);

class LocalHaloExchange : public HaloExchange {
 public:
  // Decomposes the box into parts.x * parts.y * parts.z blocks (x fastest).
  LocalHaloExchange(const DomainSpec &domain, Int3 parts);

  using HaloExchange::sum;
  void exchange(Field f) override;
  void reverse_add(Field f) override;
  void exchange_streamed_pdfs() override;
  void reduce(double *, int, double *, int) override {}
  long long sum(long long local) override { return local; }
  std::vector<std::array<Int3, 2>> all_boxes() override;

 private:
  int neighbour(int b, int d, int side) const;    // -1: none (wall face)
  // Three-phase exchange by direct block-to-block copies (no buffer); streamed_only: PDFs
  // restricted to the directions pointing into the receiving block.
  void exchange_direct(Field f, bool streamed_only);
  DomainSpec domain_;
  Int3 parts_;
};

}    // namespace lbfs
