#pragma once
// One sub-box of the global lattice with a ghost layer of one cell on every side.
// Fields are structure-of-arrays: component c of cell n lives at data[c * ncells() + n], so the
// fused stream-collide kernel reads and writes 19 unit-stride streams (see docs/lbm_core.md).

#include "d3q19.h"
#include "row_field.h"
#include "types.h"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <utility>
#include <vector>

namespace lbfs {

// Blocks smaller than this run their sweeps on one thread: thread start-up and barriers cost
// more than the work (and hurt badly on a loaded machine).
constexpr std::size_t kOmpMinCells = 1u << 15;

// Allocator for the big PDF arrays: 2 MiB aligned and marked for transparent huge pages, so
// the 38 concurrent streams of the kernel do not thrash the TLB.
template <class T> struct HugePageAllocator {
  using value_type = T;
  HugePageAllocator() = default;
  template <class U> HugePageAllocator(const HugePageAllocator<U> &) {}
  T *allocate(std::size_t n);
  void deallocate(T *p, std::size_t) { std::free(p); }
  template <class U> bool operator==(const HugePageAllocator<U> &) const { return true; }
  template <class U> bool operator!=(const HugePageAllocator<U> &) const { return false; }
};
void *allocate_huge(std::size_t bytes);
template <class T> T *HugePageAllocator<T>::allocate(std::size_t n)
{
  return static_cast<T *>(allocate_huge(n * sizeof(T)));
}

// How a PDF value is stored: the identity for double; for float the departure from the lattice
// weight (f_i - w_i), rounded to float, read back as w_i + that.
template <class S> struct PdfCodec;
template <> struct PdfCodec<double> {
  static double load(double v, int) { return v; }
  static double store(double v, int) { return v; }
};
template <> struct PdfCodec<float> {
  static double load(float v, int i) { return d3q19::kW[i] + static_cast<double>(v); }
  static float store(double v, int i) { return static_cast<float>(v - d3q19::kW[i]); }
};

class Block {
 public:
  // offset: global index of the first interior cell; extent: interior cells per axis.
  Block(const DomainSpec &domain, Int3 offset, Int3 extent);

  const DomainSpec &domain() const { return domain_; }
  Int3 offset() const { return offset_; }
  Int3 extent() const { return extent_; }
  Int3 stride_extent() const { return {sx_, sy_, sz_}; }    // row length includes padding
  // Index range of every per-cell field: ghosts and rows' padding included, and two planes at the
  // end that hold no cell (the PDF grids' shift, see pdf()).
  std::size_t ncells() const { return n_; }

  // Local coordinates run from -1 to extent (ghosts included). Rows are padded so that x = 0
  // of every row is 64-byte aligned (kPadX cells before it, row length a multiple of 8): the
  // SIMD kernel then stores full cache lines with streaming stores. Padding cells are never
  // read or written by lbm_core; iterate with index(), not over 0..ncells().
  static constexpr int kPadX = 8;
  std::size_t index(int x, int y, int z) const
  {
    return static_cast<std::size_t>(x + kPadX) +
           static_cast<std::size_t>(sx_) *
               (static_cast<std::size_t>(y + 1) + static_cast<std::size_t>(sy_) * (z + 1));
  }
  Int3 coords(std::size_t n) const;    // local coordinates of an index
  // Offset of the neighbour in direction i (index + neighbour_offset(i) = neighbour).
  std::ptrdiff_t neighbour_offset(int i) const { return nb_[i]; }
  bool contains_global(Int3 g) const;
  // Calls fn(x, y, z, c) for every interior cell: local coordinates and index, x fastest.
  template <class Fn> void for_each_interior(Fn &&fn) const
  {
    for (int z = 0; z < extent_.z; ++z)
      for (int y = 0; y < extent_.y; ++y)
        for (int x = 0; x < extent_.x; ++x) fn(x, y, z, index(x, y, z));
  }
  bool is_interior(int x, int y, int z) const
  {
    return x >= 0 && y >= 0 && z >= 0 && x < extent_.x && y < extent_.y && z < extent_.z;
  }

  // PDFs: one array holding two overlapping grids (the compressed grid of Pohl et al. 2003):
  // component i of cell n lives at i * ncells() + n + shift, with shift 0 or pdf_shift(), and
  // pdf() holds the post-collision state of the last step. pdf_next() is the other shift: writing
  // cell n there overwrites the current state of cell n -/+ pdf_shift() (two z planes), which
  // only cells within one plane of it read. So stream_collide must sweep the planes in the
  // order pdf_ascending() gives, plane after plane; any other reader of both grids would see the
  // current state being overwritten (nothing else reads pdf_next()). Memory: one grid plus two
  // planes per component (ncells() includes them at the end of each component).
  //
  // Storage precision (set_pdf_precision, before the fluid is initialised): double holds f_i;
  // float holds f_i - w_i, the departure from rest at unit density, so that the 24 bits of a
  // float resolve the flow and not the weights' own digits (PdfCodec below). Raw arrays:
  // pdf_data<S>() with S the storage type; everything outside the kernels reads and writes
  // single values through f(i, n) and set_f(i, n, v), in double either way.
  PdfPrecision pdf_precision() const { return prec_; }
  void set_pdf_precision(PdfPrecision p);    // reallocates: values undefined until initialised
  template <class S> S *pdf_data() { return store<S>() + cur_; }
  template <class S> const S *pdf_data() const { return const_cast<Block *>(this)->store<S>() + cur_; }
  template <class S> S *pdf_next_data() { return store<S>() + (shift_ - cur_); }
  // Double storage only (tests, the in-place pair kernel): nullptr when the storage is float.
  double *pdf() { return prec_ == PdfPrecision::kDouble ? pdf_data<double>() : nullptr; }
  const double *pdf() const { return prec_ == PdfPrecision::kDouble ? pdf_data<double>() : nullptr; }
  bool pdf_ascending() const { return cur_ != 0; }    // planes z = 0, 1, ... when writing pdf_next()
  std::size_t pdf_shift() const { return shift_; }
  void swap_pdf() { cur_ = shift_ - cur_; }
  double f(int i, std::size_t n) const
  {
    const std::size_t k = i * n_ + n + cur_;
    return prec_ == PdfPrecision::kDouble ? f_[k] : PdfCodec<float>::load(g_[k], i);
  }
  void set_f(int i, std::size_t n, double v)
  {
    const std::size_t k = i * n_ + n + cur_;
    if (prec_ == PdfPrecision::kDouble)
      f_[k] = v;
    else
      g_[k] = PdfCodec<float>::store(v, i);
  }
  // b.f(i, n) = v and b.f(i, n) += v on a mutable block (reads convert to double).
  class PdfRef {
   public:
    PdfRef(Block &b, int i, std::size_t n) : b_(b), i_(i), n_(n) {}
    operator double() const { return static_cast<const Block &>(b_).f(i_, n_); }
    PdfRef &operator=(double v)
    {
      b_.set_f(i_, n_, v);
      return *this;
    }
    PdfRef &operator=(const PdfRef &o) { return *this = static_cast<double>(o); }
    PdfRef &operator+=(double v) { return *this = static_cast<double>(*this) + v; }

   private:
    Block &b_;
    int i_;
    std::size_t n_;
  };
  PdfRef f(int i, std::size_t n) { return PdfRef(*this, i, n); }

  std::vector<std::uint16_t> flags;    // low byte CellType, high byte state bits
  std::vector<double> fill;            // phi (1 in liquid, 0 in gas)
  std::vector<double> mass;            // m = phi rho in interface cells, rho in liquid
  // Sparse fields (row_field.h), held only on the rows near the interface / the moving solids:
  // macro: rho, ux, uy, uz of interface cells, written by stream-collide for every interface
  // cell and by the free-surface stages for the new ones (the rows within one row of an
  // interface row are held for the step: FreeSurfaceStepper); excess: per unit weight and
  // normal, scratch of stages 5-6 on the same rows. solid_velocity: 3 per cell, moving-solid
  // cells (not enabled until enable_moving_solids; rows of zeros are released).
  RowField macro;
  RowField excess;
  std::vector<double> node_force;      // 3 x ncells, empty until enabled (tests, Fluid API)
  RowField solid_velocity;
  // Momentum exchange per moving-solid node, recorded by stream_collide only once enabled (tests
  // compare it with MovingSpheres' loads); 3 x ncells.
  std::vector<double> solid_force;
  // Direct forcing, applied inside the stream-collide kernel (particles_direct_forcing.h), stored
  // only for the forced nodes: df_slot (ncells) is 0 where no particle covers the cell, else
  // 1 + the cell's slot in df_pool, which holds kDfSlot = 4 doubles per slot: A = sum of the node
  // weights w of the particles covering it (> 0) and B = sum of w u_p (3), written before the
  // kernel, which reads them and overwrites them with rho and the velocity u_f the collision
  // would see without the particles (3). Half a 64-byte line per node (the node's own weight,
  // which the loads need, is its cell's: recomputed from flags and fill, which the kernel leaves
  // alone); the kernel reads a 4-byte stream for every cell. Slots are rebuilt by DirectForcing
  // every step and stay valid until its next call. Empty until enabled.
  static constexpr std::size_t kDfSlot = 4;
  std::vector<std::int32_t> df_slot;
  std::vector<double> df_pool;
  // The kDfSlot pool values of cell n, or nullptr where no particle covers it (or not enabled).
  const double *df_node(std::size_t n) const
  {
    return df_slot.empty() || df_slot[n] == 0 ? nullptr : df_pool.data() + kDfSlot * (static_cast<std::size_t>(df_slot[n]) - 1);
  }

  // Links from box-wall ghost cells into this block (source s, receiver c, direction i; for free
  // slip the mirror cell sm and direction im; face: where each momentum component goes), grouped
  // by the receiver's row. Built by stream_collide on first use and reused: a block's walls never
  // move (each step still checks that s is a wall and c is fluid). Internal to kernels_links.cpp.
  struct WallLinkRec {
    std::size_t s, c, sm;
    std::uint8_t i, io, im, ts, face[3];
  };
  std::vector<WallLinkRec> wall_links;
  std::vector<std::uint32_t> wall_link_rows;    // e.y * e.z + 1 offsets; empty until built

  std::uint8_t type(std::size_t n) const { return static_cast<std::uint8_t>(flags[n] & 0xFF); }
  void set_type(std::size_t n, std::uint8_t t) { flags[n] = t; }

  void enable_node_force();
  void enable_moving_solids();
  void enable_solid_force();
  void enable_direct_forcing();
  // Rows of the sparse fields: row of cell c = c / stride_extent().x, ghost rows and the two
  // planes of the PDF shift included, so a per-row field covers every index below ncells().
  std::size_t nrows() const { return n_ / static_cast<std::size_t>(sx_); }
  // Holds macro and excess on the rows within one row (y, z) of a row that has an interface cell
  // (ghosts included): every cell whose moments or excess this step writes (serial).
  void hold_surface_rows();

  // Bytes held by this block's fields (capacities), and the same split by field: name, bytes.
  std::size_t bytes() const;
  std::vector<std::pair<const char *, std::size_t>> bytes_by_field() const;

  // Raw description of a field for the halo exchange.
  // A sparse field has rows set (and data null): the halo moves it through get/set.
  struct FieldView {
    void *data = nullptr;
    int ncomp = 0;
    std::size_t elem_size = 0;
    RowField *rows = nullptr;
  };
  FieldView view(Field f);

 private:
  DomainSpec domain_;
  Int3 offset_, extent_;
  int sx_, sy_, sz_;
  std::size_t n_;
  std::ptrdiff_t nb_[d3q19::kQ];
  template <class S> S *store();
  std::vector<double, HugePageAllocator<double>> f_;    // double storage, or
  std::vector<float, HugePageAllocator<float>> g_;      // float storage (the other is empty)
  PdfPrecision prec_ = PdfPrecision::kDouble;
  std::size_t shift_ = 0;    // two planes
  std::size_t cur_ = 0;      // 0 or shift_
};

template <> inline double *Block::store<double>() { return f_.data(); }
template <> inline float *Block::store<float>() { return g_.data(); }

}    // namespace lbfs
