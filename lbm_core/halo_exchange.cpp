#include "halo_exchange.h"

#include <cstring>

namespace lbfs {

namespace {

// Calls fn(n) for every cell index of region r, z slowest.
template <class Fn> void for_region(const Block &b, const Region &r, Fn fn)
{
  for (int z = r.lo.z; z < r.hi.z; ++z)
    for (int y = r.lo.y; y < r.hi.y; ++y) {
      const std::size_t base = b.index(r.lo.x, y, z);
      for (int x = 0; x < r.hi.x - r.lo.x; ++x) fn(base + x);
    }
}

// Components are independent slabs: large messages (the 19 PDF slabs) copy them in parallel.
template <class T>
void pack_typed(const T *data, std::size_t nc, int ncomp, const Block &b, const Region &r, T *out)
{
  const std::size_t cnt = r.count();
#pragma omp parallel for schedule(static) if (cnt * ncomp > 65536)
  for (int c = 0; c < ncomp; ++c) {
    const T *src = data + c * nc;
    T *o = out + c * cnt;
    for_region(b, r, [&](std::size_t n) { *o++ = src[n]; });
  }
}

template <class T>
void unpack_typed(T *data, std::size_t nc, int ncomp, const Block &b, const Region &r,
                  const T *in, bool add)
{
  const std::size_t cnt = r.count();
#pragma omp parallel for schedule(static) if (cnt * ncomp > 65536)
  for (int c = 0; c < ncomp; ++c) {
    T *dst = data + c * nc;
    const T *i = in + c * cnt;
    if (add)
      for_region(b, r, [&](std::size_t n) { dst[n] = static_cast<T>(dst[n] + *i++); });
    else
      for_region(b, r, [&](std::size_t n) { dst[n] = *i++; });
  }
}

// dst[region rd] = src[region rs] for the listed components (same shape): rows of the two
// regions in step, work items (component, z plane) shared among the threads.
template <class T>
void copy_region(const T *src, std::size_t ncs, const Block &bs, const Region &rs, T *dst,
                 std::size_t ncd, const Block &bd, const Region &rd, const int *comps, int ncomp)
{
  const int nz = rs.hi.z - rs.lo.z, ny = rs.hi.y - rs.lo.y, nx = rs.hi.x - rs.lo.x;
  const int items = ncomp * nz;
#pragma omp parallel for schedule(static) if (rs.count() * ncomp > 65536)
  for (int it = 0; it < items; ++it) {
    const int c = comps[it / nz], z = it % nz;
    const T *s = src + c * ncs;
    T *d = dst + c * ncd;
    for (int y = 0; y < ny; ++y) {
      const T *sr = s + bs.index(rs.lo.x, rs.lo.y + y, rs.lo.z + z);
      T *dr = d + bd.index(rd.lo.x, rd.lo.y + y, rd.lo.z + z);
      if (nx == 1)
        *dr = *sr;
      else
        std::memcpy(dr, sr, sizeof(T) * static_cast<std::size_t>(nx));
    }
  }
}

// Sparse fields (Block::FieldView::rows): the same element order as pack_typed, through get
// and set (serial; set allocates a row only for a non-zero value).
void pack_rows(const RowField &f, const Block &b, const Region &r, double *out)
{
  for (int c = 0; c < f.ncomp(); ++c) for_region(b, r, [&](std::size_t n) { *out++ = f.get(c, n); });
}

void unpack_rows(RowField &f, const Block &b, const Region &r, const double *in, bool add)
{
  for (int c = 0; c < f.ncomp(); ++c)
    for_region(b, r, [&](std::size_t n) {
      const double v = *in++;
      f.set(c, n, add ? f.get(c, n) + v : v);
    });
}

}    // namespace

Region HaloExchange::send_region(const Block &b, int d, int side)
{
  Region r;
  const Int3 e = b.extent();
  for (int a = 0; a < 3; ++a) {
    if (a < d) {    // earlier phases already filled these ghosts: include them
      r.lo[a] = -1;
      r.hi[a] = e[a] + 1;
    } else {
      r.lo[a] = 0;
      r.hi[a] = e[a];
    }
  }
  r.lo[d] = side == 0 ? 0 : e[d] - 1;
  r.hi[d] = r.lo[d] + 1;
  return r;
}

Region HaloExchange::ghost_region(const Block &b, int d, int side)
{
  Region r = send_region(b, d, side);
  r.lo[d] = side == 0 ? -1 : b.extent()[d];
  r.hi[d] = r.lo[d] + 1;
  return r;
}

void HaloExchange::pack(Block &b, Field f, const Region &r, std::vector<unsigned char> &buf)
{
  const Block::FieldView v = b.view(f);
  if (!v.data && !v.rows) throw Error("lbfs::HaloExchange: field is not allocated");
  buf.resize(r.count() * v.ncomp * v.elem_size);
  if (v.rows)
    pack_rows(*v.rows, b, r, reinterpret_cast<double *>(buf.data()));
  else if (v.elem_size == sizeof(double))
    pack_typed(static_cast<const double *>(v.data), b.ncells(), v.ncomp, b, r,
               reinterpret_cast<double *>(buf.data()));
  else if (v.elem_size == sizeof(float))    // float PDFs
    pack_typed(static_cast<const float *>(v.data), b.ncells(), v.ncomp, b, r,
               reinterpret_cast<float *>(buf.data()));
  else
    pack_typed(static_cast<const std::uint16_t *>(v.data), b.ncells(), v.ncomp, b, r,
               reinterpret_cast<std::uint16_t *>(buf.data()));
}

void HaloExchange::unpack(Block &b, Field f, const Region &r, const std::vector<unsigned char> &buf,
                          bool add)
{
  const Block::FieldView v = b.view(f);
  if (!v.data && !v.rows) throw Error("lbfs::HaloExchange: field is not allocated");
  if (v.rows)
    unpack_rows(*v.rows, b, r, reinterpret_cast<const double *>(buf.data()), add);
  else if (v.elem_size == sizeof(double))
    unpack_typed(static_cast<double *>(v.data), b.ncells(), v.ncomp, b, r,
                 reinterpret_cast<const double *>(buf.data()), add);
  else if (v.elem_size == sizeof(float))
    unpack_typed(static_cast<float *>(v.data), b.ncells(), v.ncomp, b, r,
                 reinterpret_cast<const float *>(buf.data()), add);
  else
    unpack_typed(static_cast<std::uint16_t *>(v.data), b.ncells(), v.ncomp, b, r,
                 reinterpret_cast<const std::uint16_t *>(buf.data()), add);
}

void HaloExchange::zero(Block &b, Field f, const Region &r)
{
  const Block::FieldView v = b.view(f);
  if (v.rows) {
    for (int c = 0; c < v.ncomp; ++c) for_region(b, r, [&](std::size_t n) { v.rows->set(c, n, 0.0); });
    return;
  }
  if (!v.data) return;
  for (int c = 0; c < v.ncomp; ++c) {
    unsigned char *base = static_cast<unsigned char *>(v.data) + c * b.ncells() * v.elem_size;
    for_region(b, r, [&](std::size_t n) { std::memset(base + n * v.elem_size, 0, v.elem_size); });
  }
}

std::vector<int> split_evenly(int n, int parts)
{
  if (parts < 1 || parts > n)
    throw Error("lbfs: cannot split " + std::to_string(n) + " cells into " +
                std::to_string(parts) + " sub-domains");
  std::vector<int> off(parts + 1);
  for (int p = 0; p <= parts; ++p) off[p] = static_cast<int>(static_cast<long long>(n) * p / parts);
  return off;
}

LocalHaloExchange::LocalHaloExchange(const DomainSpec &domain, Int3 parts)
    : domain_(domain), parts_(parts)
{
  std::array<std::vector<int>, 3> off;
  for (int d = 0; d < 3; ++d) off[d] = split_evenly(domain.size[d], parts[d]);
  for (int k = 0; k < parts.z; ++k)
    for (int j = 0; j < parts.y; ++j)
      for (int i = 0; i < parts.x; ++i)
        blocks_.emplace_back(domain, Int3{off[0][i], off[1][j], off[2][k]},
                             Int3{off[0][i + 1] - off[0][i], off[1][j + 1] - off[1][j],
                                  off[2][k + 1] - off[2][k]});
}

int LocalHaloExchange::neighbour(int b, int d, int side) const
{
  Int3 p{b % parts_.x, (b / parts_.x) % parts_.y, b / (parts_.x * parts_.y)};
  p[d] += side == 0 ? -1 : 1;
  if (p[d] < 0 || p[d] >= parts_[d]) {
    if (!domain_.periodic(d)) return -1;
    p[d] = (p[d] + parts_[d]) % parts_[d];
  }
  return p.x + parts_.x * (p.y + parts_.y * p.z);
}

void LocalHaloExchange::exchange(Field f) { exchange_direct(f, false); }

void LocalHaloExchange::exchange_streamed_pdfs() { exchange_direct(Field::kPdf, true); }

// Same phases and order as pack + unpack through a buffer (so the same values arrive), but each
// element is copied once, straight from the owner into the neighbour's ghost.
void LocalHaloExchange::exchange_direct(Field f, bool streamed_only)
{
  const int nb = static_cast<int>(blocks_.size());
  for (int d = 0; d < 3; ++d)
    for (int b = 0; b < nb; ++b)
      for (int side = 0; side < 2; ++side) {
        const int to = neighbour(b, d, side);
        if (to < 0) continue;
        Block &bs = blocks_[b], &bd = blocks_[to];
        const Block::FieldView vs = bs.view(f), vd = bd.view(f);
        if (vs.rows && vd.rows) {    // sparse: through a buffer, same values
          const Region rs = send_region(bs, d, side), rd = ghost_region(bd, d, 1 - side);
          std::vector<double> buf(rs.count() * static_cast<std::size_t>(vs.ncomp));
          pack_rows(*vs.rows, bs, rs, buf.data());
          unpack_rows(*vd.rows, bd, rd, buf.data(), false);
          continue;
        }
        if (!vs.data || !vd.data) throw Error("lbfs::HaloExchange: field is not allocated");
        // The receiving ghost lies on side 1 - side of `to`; a pull reads it for the directions
        // pointing from it into the block: c[d] = +1 for the low ghost, -1 for the high one.
        int comps[d3q19::kQ], nc = 0;
        for (int c = 0; c < vs.ncomp; ++c) {
          if (streamed_only) {
            const int cd = d == 0 ? d3q19::kCx[c] : d == 1 ? d3q19::kCy[c] : d3q19::kCz[c];
            if (cd != (side == 1 ? 1 : -1)) continue;
          }
          comps[nc++] = c;
        }
        const Region rs = send_region(bs, d, side), rd = ghost_region(bd, d, 1 - side);
        if (vs.elem_size == sizeof(double))
          copy_region(static_cast<const double *>(vs.data), bs.ncells(), bs, rs,
                      static_cast<double *>(vd.data), bd.ncells(), bd, rd, comps, nc);
        else if (vs.elem_size == sizeof(float))
          copy_region(static_cast<const float *>(vs.data), bs.ncells(), bs, rs,
                      static_cast<float *>(vd.data), bd.ncells(), bd, rd, comps, nc);
        else
          copy_region(static_cast<const std::uint16_t *>(vs.data), bs.ncells(), bs, rs,
                      static_cast<std::uint16_t *>(vd.data), bd.ncells(), bd, rd, comps, nc);
      }
}

void LocalHaloExchange::reverse_add(Field f)
{
  const int nb = static_cast<int>(blocks_.size());
  for (int d = 2; d >= 0; --d) {
    // Pack every ghost first: with a single periodic block the ghost and the owner slab of the
    // same block are both touched in one phase.
    std::vector<std::vector<unsigned char>> bufs(2 * nb);
    for (int b = 0; b < nb; ++b)
      for (int side = 0; side < 2; ++side) {
        const Region g = ghost_region(blocks_[b], d, side);
        if (neighbour(b, d, side) >= 0) pack(blocks_[b], f, g, bufs[2 * b + side]);
        zero(blocks_[b], f, g);
      }
    for (int b = 0; b < nb; ++b)
      for (int side = 0; side < 2; ++side) {
        const int to = neighbour(b, d, side);
        if (to < 0) continue;
        unpack(blocks_[to], f, send_region(blocks_[to], d, 1 - side), bufs[2 * b + side], true);
      }
  }
}

std::vector<std::array<Int3, 2>> LocalHaloExchange::all_boxes()
{
  std::vector<std::array<Int3, 2>> out;
  for (const Block &b : blocks_) out.push_back({b.offset(), b.extent()});
  return out;
}

}    // namespace lbfs
