#include "block.h"

#ifdef __linux__
#include <sys/mman.h>
#endif

namespace lbfs {

void *allocate_huge(std::size_t bytes)
{
  constexpr std::size_t kHuge = std::size_t(2) << 20;
  const bool big = bytes >= kHuge;
  const std::size_t align = big ? kHuge : 64;
  const std::size_t size = (bytes + align - 1) / align * align;
  void *p = std::aligned_alloc(align, size == 0 ? align : size);
  if (!p) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  if (big) madvise(p, size, MADV_HUGEPAGE);    // a hint only; failure is harmless
#endif
  return p;
}

Block::Block(const DomainSpec &domain, Int3 offset, Int3 extent)
    : domain_(domain), offset_(offset), extent_(extent)
{
  for (int d = 0; d < 3; ++d) {
    if (extent[d] < 1) throw Error("lbfs::Block: extent must be >= 1 cell on every axis");
    if (offset[d] < 0 || offset[d] + extent[d] > domain.size[d])
      throw Error("lbfs::Block: sub-box lies outside the global box");
  }
  sx_ = (extent.x + kPadX + 1 + 7) / 8 * 8;    // room for the +x ghost, multiple of 8
  sy_ = extent.y + 2;
  sz_ = extent.z + 2;
  shift_ = 2 * static_cast<std::size_t>(sx_) * sy_;    // a multiple of 8: rows stay aligned
  n_ = static_cast<std::size_t>(sx_) * sy_ * sz_ + shift_;
  for (int i = 0; i < d3q19::kQ; ++i)
    nb_[i] = d3q19::kCx[i] + static_cast<std::ptrdiff_t>(sx_) *
                                 (d3q19::kCy[i] + static_cast<std::ptrdiff_t>(sy_) * d3q19::kCz[i]);
  // + shift_: a whole-array view of the shifted grid stays inside the allocation.
  f_.assign(d3q19::kQ * n_ + shift_, 0.0);
  flags.assign(n_, kGas);
  fill.assign(n_, 0.0);
  mass.assign(n_, 0.0);
  macro.init(4, static_cast<std::size_t>(sx_), nrows());
  excess.init(4, static_cast<std::size_t>(sx_), nrows());
}

Int3 Block::coords(std::size_t n) const
{
  const int x = static_cast<int>(n % sx_);
  const int y = static_cast<int>((n / sx_) % sy_);
  const int z = static_cast<int>(n / (static_cast<std::size_t>(sx_) * sy_));
  return {x - kPadX, y - 1, z - 1};
}

bool Block::contains_global(Int3 g) const
{
  for (int d = 0; d < 3; ++d)
    if (g[d] < offset_[d] || g[d] >= offset_[d] + extent_[d]) return false;
  return true;
}

void Block::set_pdf_precision(PdfPrecision p)
{
  if (p == prec_) return;
  prec_ = p;
  const std::size_t len = d3q19::kQ * n_ + shift_;
  if (p == PdfPrecision::kFloat) {
    std::vector<double, HugePageAllocator<double>>().swap(f_);
    g_.assign(len, 0.0f);
  } else {
    std::vector<float, HugePageAllocator<float>>().swap(g_);
    f_.assign(len, 0.0);
  }
}

void Block::enable_node_force()
{
  if (node_force.empty()) node_force.assign(3 * n_, 0.0);
}

void Block::enable_direct_forcing()
{
  if (df_slot.empty()) df_slot.assign(n_, 0);
}

void Block::enable_moving_solids()
{
  if (!solid_velocity.enabled()) solid_velocity.init(3, static_cast<std::size_t>(sx_), nrows());
}

void Block::hold_surface_rows()
{
  const std::size_t nr = nrows();
  std::vector<unsigned char> has(nr, 0), keep(nr, 0);
  const long long nrl = static_cast<long long>(nr);
#pragma omp parallel for schedule(static) if (n_ > kOmpMinCells)
  for (long long r = 0; r < nrl; ++r) {
    const std::uint16_t *fl = flags.data() + static_cast<std::size_t>(r) * static_cast<std::size_t>(sx_) + (kPadX - 1);
    unsigned char a = 0;
    for (int x = 0; x < extent_.x + 2; ++x) a |= (fl[x] & 0xFF) == kInterface;
    has[static_cast<std::size_t>(r)] = a;
  }
  for (int z = 0; z < sz_; ++z)
    for (int y = 0; y < sy_; ++y) {
      unsigned char a = 0;
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy) {
          const int yy = y + dy, zz = z + dz;
          if (yy >= 0 && zz >= 0 && yy < sy_ && zz < sz_) a |= has[static_cast<std::size_t>(yy) + static_cast<std::size_t>(sy_) * zz];
        }
      keep[static_cast<std::size_t>(y) + static_cast<std::size_t>(sy_) * z] = a;
    }
  macro.hold_rows(keep.data());
  excess.hold_rows(keep.data());
}

std::vector<std::pair<const char *, std::size_t>> Block::bytes_by_field() const
{
  auto vb = [](const auto &v) { return v.capacity() * sizeof(v[0]); };
  return {{"pdf", vb(f_) + vb(g_)},
          {"flags", vb(flags)},
          {"fill", vb(fill)},
          {"mass", vb(mass)},
          {"macro", macro.bytes()},
          {"excess", excess.bytes()},
          {"node_force", vb(node_force)},
          {"solid_velocity", solid_velocity.bytes()},
          {"solid_force", vb(solid_force)},
          {"df", vb(df_slot) + vb(df_pool)},
          {"links", vb(wall_links) + vb(wall_link_rows)}};
}

std::size_t Block::bytes() const
{
  std::size_t sum = 0;
  for (const auto &f : bytes_by_field()) sum += f.second;
  return sum;
}

void Block::enable_solid_force()
{
  if (solid_force.empty()) solid_force.assign(3 * n_, 0.0);
}

Block::FieldView Block::view(Field f)
{
  switch (f) {
    case Field::kPdf:
      if (prec_ == PdfPrecision::kFloat) return {pdf_data<float>(), d3q19::kQ, sizeof(float)};
      return {pdf_data<double>(), d3q19::kQ, sizeof(double)};
    case Field::kFlags: return {flags.data(), 1, sizeof(std::uint16_t)};
    case Field::kFill: return {fill.data(), 1, sizeof(double)};
    case Field::kMass: return {mass.data(), 1, sizeof(double)};
    case Field::kMacro: return {nullptr, 4, sizeof(double), &macro};
    case Field::kExcess: return {nullptr, 4, sizeof(double), &excess};
    case Field::kNodeForce:
      return {node_force.empty() ? nullptr : node_force.data(), 3, sizeof(double)};
    case Field::kSolidVelocity:
      return {nullptr, 3, sizeof(double), solid_velocity.enabled() ? &solid_velocity : nullptr};
    case Field::kSolidForce:
      return {solid_force.empty() ? nullptr : solid_force.data(), 3, sizeof(double)};
  }
  return {};
}

}    // namespace lbfs
