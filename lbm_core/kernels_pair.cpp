// Compiled once per SIMD level (lbm_core/simd.h): everything below the includes is this
// copy's, in namespace lbfs::LBFS_SIMD_NS; kernels_dispatch.cpp calls the copy of the level
// chosen at run time. This unit: the in-place two-step scheme of one periodic
// block.
#include "kernels_copy.h"

LBFS_SIMD_TARGET_BEGIN
namespace lbfs {
namespace LBFS_SIMD_NS {

namespace {

// One row of the in-place two-step scheme (stream_collide_pair). Phase A pulls f_i from slot i of
// x - c_i, collides and writes the result for direction i into slot i-bar of x + c_i, which is
// exactly where it read f_i-bar: every slot is read and written by one cell, in place. Phase B
// reads the populations that arrived, stored swapped (slot i-bar of x holds the incoming f_i),
// collides and writes them back in the standard slots. Same pulls and the same collision as
// fast_row, so the result equals two steps of stream_collide bit for bit. The block is periodic
// in x and spans the whole domain: phase A wraps x itself (the end lanes are redirected to the
// other end of the row), because strided single-element x-ghost copies cost as much as a phase.
template <bool kPhaseA>
void pair_row(double *a, std::size_t n, const std::ptrdiff_t *off, std::size_t base, int nx,
              const KernelParams &p, double &mass, double &umax2)
{
  double *src[kQ];
  for (int i = 0; i < kQ; ++i) src[i] = a + i * n + base - (kPhaseA ? off[i] : 0);
  double m = 0.0, um = 0.0;
  for (int x0 = 0; x0 < nx; x0 += kW8) {
    const int len = std::min(kW8, nx - x0);
    const bool first = x0 == 0, last = x0 + len == nx;
    const int ll = nx - 1 - x0;    // lane of x = nx - 1 when last
#pragma GCC unroll 19
    for (int i = 0; i < kQ; ++i) __builtin_prefetch(src[i] + x0 + 96, 1, 3);
    V f[kQ];
    for (int i = 0; i < kQ; ++i) {
      f[i] = V{} + kW[i];    // padding lanes: fluid at rest
      load_lanes(f[i], src[kPhaseA ? i : opposite(i)] + x0, len);
    }
    if (kPhaseA) {    // sources beyond the row ends come from its other end
      for (int i = 0; i < kQ; ++i) {
        if (first && kCx[i] > 0) f[i][0] = src[i][nx];
        if (last && kCx[i] < 0) f[i][ll] = src[i][x0 + ll - nx];
      }
    }
    V rho, jx, jy, jz;
    moments(f, rho, jx, jy, jz);
    const V fx = V{} + p.force[0], fy = V{} + p.force[1], fz = V{} + p.force[2];
    const V u2 = collide_lanes(f, rho, jx, jy, jz, fx, fy, fz, p);
    for (int i = 0; i < kQ; ++i) {
      const int o = kPhaseA ? opposite(i) : i;
      store_lanes(src[o] + x0, f[i], len);
      if (kPhaseA) {    // the slot read from the other end (see the loads) takes the result
        if (first && kCx[o] > 0) src[o][nx] = f[i][0];
        if (last && kCx[o] < 0) src[o][x0 + ll - nx] = f[i][ll];
      }
    }
    for (int l = 0; l < len; ++l) {
      m += rho[l];
      um = std::max(um, u2[l]);
    }
  }
  mass += m;
  umax2 = std::max(umax2, um);
}

// y and z ghost rows of a single all-periodic block for phase A: slot j of a ghost-row cell is
// read and written by the cell of row (y + c_j^y, z + c_j^z) that pulls from it (x wraps inside
// pair_row, so x = 0 .. e.x - 1 only). Before A they get the owner rows' (periodic images')
// values, after A the owners take them back.
void pair_ghosts(Block &b, double *a, bool to_ghost)
{
  const Int3 e = b.extent();
  const std::size_t n = b.ncells();
  auto wrap = [](int v, int ext) { return v < 0 ? v + ext : (v >= ext ? v - ext : v); };
  const int rows = (e.y + 2) * (e.z + 2);
#pragma omp parallel for schedule(static) if (b.ncells() > kOmpMinCells)
  for (int r = 0; r < rows; ++r) {
    const int y = r % (e.y + 2) - 1, z = r / (e.y + 2) - 1;
    if (y >= 0 && z >= 0 && y < e.y && z < e.z) continue;    // not a ghost row
    const std::size_t g0 = b.index(0, y, z), o0 = b.index(0, wrap(y, e.y), wrap(z, e.z));
    for (int j = 1; j < kQ; ++j) {
      if (!b.is_interior(0, y + kCy[j], z + kCz[j])) continue;
      double *aj = a + j * n;
      if (to_ghost)
        std::copy(aj + o0, aj + o0 + e.x, aj + g0);
      else
        std::copy(aj + g0, aj + g0 + e.x, aj + o0);
    }
  }
}

}    // namespace

bool pair_step_applies(const Block &b)
{
  const DomainSpec &dom = b.domain();
  for (int d = 0; d < 3; ++d)
    if (!dom.periodic(d) || b.extent()[d] != dom.size[d]) return false;    // one periodic block
  if (!b.node_force.empty() || !b.df_slot.empty() || b.solid_velocity.enabled()) return false;
  if (b.pdf_precision() != PdfPrecision::kDouble) return false;    // the in-place scheme is double only
  const Int3 e = b.extent();
  for (int z = 0; z < e.z; ++z)
    for (int y = 0; y < e.y; ++y)
      for (int x = 0; x < e.x; ++x)
        if (b.type(b.index(x, y, z)) != kLiquid) return false;
  return true;
}

KernelStats stream_collide_pair(Block &b, const KernelParams &p, KernelStats *first)
{
  const Int3 e = b.extent();
  double *a = b.pdf();
  const std::size_t n = b.ncells();
  std::ptrdiff_t off[kQ];
  for (int i = 0; i < kQ; ++i) off[i] = b.neighbour_offset(i);
  KernelStats st[2];
  pair_ghosts(b, a, true);
  for (int phase = 0; phase < 2; ++phase) {
    double lm = 0.0, um = 0.0;
#pragma omp parallel for collapse(2) schedule(static) reduction(+ : lm) reduction(max : um) \
    if (b.ncells() > kOmpMinCells)
    for (int z = 0; z < e.z; ++z)
      for (int y = 0; y < e.y; ++y) {
        double m = 0.0, u2 = 0.0;
        if (phase == 0)
          pair_row<true>(a, n, off, b.index(0, y, z), e.x, p, m, u2);
        else
          pair_row<false>(a, n, off, b.index(0, y, z), e.x, p, m, u2);
        lm += m;
        um = std::max(um, u2);
      }
    if (phase == 0) pair_ghosts(b, a, false);
    st[phase].liquid_mass = lm;
    st[phase].umax2 = um;
    st[phase].non_finite = !std::isfinite(lm) || !std::isfinite(um);
  }
  if (first) *first = st[0];
  return st[1];
}

}    // namespace LBFS_SIMD_NS
}    // namespace lbfs
LBFS_SIMD_TARGET_END
