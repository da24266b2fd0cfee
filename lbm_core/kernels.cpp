// Compiled once per SIMD level (lbm_core/simd.h): everything below the includes is this
// copy's, in namespace lbfs::LBFS_SIMD_NS; kernels_dispatch.cpp calls the copy of the level
// chosen at run time. This unit: stream_collide (the cells' classes, the fast
// rows of plain liquid, the rest cell by cell through kernels_links.cpp), the interface
// neighbourhood flags and the copy's table.
#include "kernels_copy.h"

#include <vector>

LBFS_SIMD_TARGET_BEGIN
namespace lbfs {
namespace LBFS_SIMD_NS {

namespace {

// Float storage (Block::pdf_precision): kW8 departures f_i - w_i, converted to and from V.
typedef float VF __attribute__((vector_size(kW8 * sizeof(float))));
inline void stream_store(float *p, const VF &v)
{
#if LBFS_SIMD_LEVEL >= 2
  _mm256_stream_ps(p, reinterpret_cast<const __m256 &>(v));
#elif LBFS_SIMD_LEVEL >= 1
  _mm_stream_ps(p, reinterpret_cast<const __m128 &>(v));
#else
  __builtin_memcpy(p, &v, sizeof(VF));    // 8 bytes: no streaming store of that width
#endif
}

// A span of cells whose 3x3x3 neighbourhoods are all plain liquid: no branches per link.
// S: the PDF storage type (double, or float departures from the weights).
template <class S, bool kNodeForce, bool kDF>
void fast_row(const Block &b, const S *a, S *out, std::size_t base, int nx,
              const KernelParams &p, const double *nf, double &mass, double &umax2)
{
  constexpr bool kFloat = std::is_same_v<S, float>;
  using VS = std::conditional_t<kFloat, VF, V>;    // one vector of stored values
  const std::size_t n = b.ncells();
  const S *src[kQ];
  S *dst[kQ];
  for (int i = 0; i < kQ; ++i) {
    src[i] = a + i * n + base - b.neighbour_offset(i);
    dst[i] = out + i * n + base;
  }
  const double *nfx = kNodeForce ? nf + base : nullptr;
  const double *nfy = kNodeForce ? nf + n + base : nullptr;
  const double *nfz = kNodeForce ? nf + 2 * n + base : nullptr;
  const std::int32_t *dfs = kDF ? b.df_slot.data() + base : nullptr;
  double *pool = kDF ? const_cast<double *>(b.df_pool.data()) : nullptr;    // cell slot s: pool + kDfSlot (s - 1)
  constexpr std::size_t kSlot = Block::kDfSlot;
  double m = 0.0, um = 0.0;
  // Explicit SIMD: the 19 PDFs of kW8 cells stay in registers (GCC's own vectorisation of a
  // scalar loop kept f[] in memory and ran at less than half this speed). A partial last
  // vector goes through the same code with padded lanes, so every fast cell is computed by
  // identical instructions whatever the block's extent: results do not depend on the split.
  // Rows start 64-byte aligned (Block pads them); a span starting later is aligned by its head.
  // A span that does not start on a vector boundary (a wall or an interface cell before it)
  // first runs a partial vector up to the boundary: the rest of the row then stores full,
  // aligned lines with streaming stores instead of unaligned stores that split every line.
  // Lanes are independent, so the split does not change any cell's result.
  const std::size_t mis = (reinterpret_cast<std::uintptr_t>(dst[0]) / sizeof(S)) % kW8;
  const int head = mis ? std::min<int>(nx, static_cast<int>(kW8 - mis)) : 0;
  const bool aligned = (reinterpret_cast<std::uintptr_t>(dst[0] + head) % sizeof(VS)) == 0;
  V vm = V{} + 0.0, vum = V{} + 0.0;
  for (int x0 = 0; x0 < nx;) {
    const int len = x0 == 0 && head ? head : std::min(kW8, nx - x0);
    V f[kQ];
    // 38 streams are more than the hardware prefetcher keeps ahead of on one core (without the
    // collision the same loop runs ~1.4x faster: memory and arithmetic barely overlap). Ask for
    // the source lines 12 vectors ahead (along the row, then into the next one). Measured on a
    // loaded machine: periodic box 44 -> 46 %, sloshing tank 27 -> 31 % of the bound; distances
    // of 8 and 32 vectors did no better. A prefetch past the end of an array cannot fault.
#pragma GCC unroll 19
    for (int i = 0; i < kQ; ++i) __builtin_prefetch(src[i] + x0 + 96, 0, 3);
    if (len == kW8) {
      if constexpr (kFloat) {
#pragma GCC unroll 19
        for (int i = 0; i < kQ; ++i) {
          VF t;    // departures: f holds s_i = f_i - w_i (collide<true>)
          __builtin_memcpy(&t, src[i] + x0, sizeof(VF));
          f[i] = __builtin_convertvector(t, V);
        }
      } else {
#pragma GCC unroll 19
        for (int i = 0; i < kQ; ++i) __builtin_memcpy(&f[i], src[i] + x0, sizeof(V));
      }
    } else {
      for (int i = 0; i < kQ; ++i) {
        // padding lanes: fluid at rest, rho = 1 (no division by 0)
        if constexpr (kFloat) {
          f[i] = V{} + 0.0;
          for (int l = 0; l < len; ++l) f[i][l] = src[i][x0 + l];
        } else {
          f[i] = V{} + kW[i];
          load_lanes(f[i], src[i] + x0, len);
        }
      }
    }
    V rho, jx, jy, jz;
    moments(f, rho, jx, jy, jz);    // float: of the departures, rho - 1 and j (sum c_i w_i = 0)
    const V drho = rho;
    if constexpr (kFloat) rho = drho + 1.0;
    V fx = V{} + p.force[0], fy = V{} + p.force[1], fz = V{} + p.force[2];
    if (kNodeForce) {
      V t[3] = {V{} + 0.0, V{} + 0.0, V{} + 0.0};
      load_lanes(t[0], nfx + x0, len);
      load_lanes(t[1], nfy + x0, len);
      load_lanes(t[2], nfz + x0, len);
      fx += t[0];
      fy += t[1];
      fz += t[2];
    }
    if (kDF) {
      // The slots of the cells two vectors on: a row's nodes sit in runs of their particles'
      // slots (a new run per particle), two slots per 64-byte line, lines the loop would otherwise
      // wait on (measured on the N = 2000 job: 10 % of the step without it).
      if (x0 + 3 * kW8 <= nx)
        for (int l = 0; l < kW8; ++l)
          if (const std::int32_t s = dfs[x0 + 2 * kW8 + l]) __builtin_prefetch(pool + kSlot * (static_cast<std::size_t>(s) - 1), 1, 3);
      bool any = false;
      for (int l = 0; l < len; ++l) any = any || dfs[x0 + l] != 0;
      if (any) {    // most vectors hold no particle node; lanes without one get A = B = 0
        V A = V{} + 0.0, B[3] = {V{} + 0.0, V{} + 0.0, V{} + 0.0}, mom[4];
        for (int l = 0; l < len; ++l)
          if (const std::int32_t s = dfs[x0 + l]) {
            const double *q = pool + kSlot * (static_cast<std::size_t>(s) - 1);
            A[l] = q[0];
            for (int d = 0; d < 3; ++d) B[d][l] = q[1 + d];
          }
        direct_forcing(rho, jx, jy, jz, fx, fy, fz, A, B[0], B[1], B[2], mom);
        for (int l = 0; l < len; ++l)
          if (const std::int32_t s = dfs[x0 + l])
            for (int k = 0; k < 4; ++k) pool[kSlot * (static_cast<std::size_t>(s) - 1) + k] = mom[k][l];    // over A, B
      }
    }
    const V u2 = collide_lanes<kFloat>(f, rho, jx, jy, jz, fx, fy, fz, p, drho);
    // What is stored: f itself, or the rounded departures with the rest population last, the
    // density's departure less the other 18 as rounded (store_cell's rule); each vector is
    // written as soon as it is known.
    auto put_all = [&](auto &&put) {
      if constexpr (kFloat) {
        VF v = __builtin_convertvector(f[1], VF);
        put(1, v);
        V others = __builtin_convertvector(v, V);
#pragma GCC unroll 17
        for (int i = 2; i < kQ; ++i) {
          v = __builtin_convertvector(f[i], VF);
          put(i, v);
          others += __builtin_convertvector(v, V);
        }
        put(0, __builtin_convertvector(drho - others, VF));
      } else {
#pragma GCC unroll 19
        for (int i = 0; i < kQ; ++i) put(i, f[i]);
      }
    };
    if (len == kW8) {
      if (aligned)
        put_all([&](int i, const VS &v) { stream_store(dst[i] + x0, v); });
      else
        put_all([&](int i, const VS &v) { __builtin_memcpy(dst[i] + x0, &v, sizeof(VS)); });
      vm += rho;
      vum = u2 > vum ? u2 : vum;
    } else {
      put_all([&](int i, const VS &v) {
        for (int l = 0; l < len; ++l) dst[i][x0 + l] = v[l];
      });
      for (int l = 0; l < len; ++l) {
        m += rho[l];
        um = std::max(um, u2[l]);
      }
    }
    x0 += len;
  }
  for (int l = 0; l < kW8; ++l) {
    m += vm[l];
    um = std::max(um, vum[l]);
  }
#if defined(__SSE2__)
  if (aligned) _mm_sfence();    // streaming stores are weakly ordered: publish them
#endif
  mass += m;
  umax2 = std::max(umax2, um);
}

template <class S> KernelStats stream_collide_t(Block &b, const KernelParams &p)
{
  const Int3 e = b.extent();
  const Int3 se = b.stride_extent();
  S *pa = b.pdf_data<S>();
  const S *a = pa;
  S *out = b.pdf_next_data<S>();
  // Face forces of the wall links, per row (summed in row order after the loop, so they do not
  // depend on the number of threads).
  static thread_local std::vector<double> row_ff;
  static thread_local std::vector<unsigned char> row_has_ff;    // set by every row of the sweep
  row_ff.resize(18 * static_cast<std::size_t>(e.y) * e.z);
  row_has_ff.resize(static_cast<std::size_t>(e.y) * e.z);
  if (b.wall_link_rows.empty()) build_wall_links(b);
  double *rff = row_ff.data();    // thread_local: the loop's threads use these pointers
  unsigned char *rhf = row_has_ff.data();
  const Int3 off = b.offset();
  const DomainSpec &dom = b.domain();
  // A box-wall ghost now holds what its neighbours pull from it: it counts as plain liquid.
  auto prefilled_wall = [&](std::uint16_t fl, int x, int y, int z) {
    if (!is_box_wall_type(static_cast<std::uint8_t>(fl & 0xFF))) return false;
    const int g[3] = {off.x + x, off.y + y, off.z + z};
    return outside_axes(dom, g) != 0;
  };
  // liq: per cell of rows of e.x + 2 bytes (x = -1 .. e.x), ghost rows included: bit 0 if the
  // cell can be pulled from as it is (liquid, interface or a prefilled box wall), bit 1 if it is
  // plain liquid. A cell takes the fast path when it is liquid and its 3 x 3 x 3 neighbourhood can
  // be pulled from as it is: a liquid cell next to the interface only reads the interface cells'
  // PDFs (their mass exchange is their own business), so only interface cells, cells next to
  // moving or inner solids and gas rows go the general per-link way. Row flags: row_nb, all
  // cells (ghost ends included) have bit 0; row_ctr, all interior cells are liquid; row_gas, all
  // interior cells are gas (nothing to compute).
  const std::size_t rl = static_cast<std::size_t>(e.x) + 2;
  static thread_local std::vector<unsigned char> liq_buf;
  liq_buf.resize(rl * se.y * se.z);
  unsigned char *liq = liq_buf.data();
  const std::size_t nrows = static_cast<std::size_t>(se.y) * se.z;
  std::vector<unsigned char> row_nb(nrows), row_ctr(nrows), row_gas(nrows);
#pragma omp parallel for schedule(static) if (b.ncells() > kOmpMinCells)
  for (int r = 0; r < se.y * se.z; ++r) {
    const int y = r % se.y - 1, z = r / se.y - 1;
    const std::uint16_t *fl = b.flags.data() + b.index(-1, y, z);
    unsigned char *L = liq + rl * r;
    const bool ghost_row = y < 0 || z < 0 || y >= e.y || z >= e.z;
    auto code = [](std::uint16_t f) {
      const unsigned t = f & 0xFFu;
      return static_cast<unsigned char>((t == kLiquid ? 3u : 0u) | (t == kInterface ? 1u : 0u));
    };
    // Inner cells first, branch-free (vectorised); walls can only be ghost cells.
    unsigned char all = 3, gas = 1;
    for (std::size_t x = 1; x + 1 < rl; ++x) {
      const unsigned char v = code(fl[x]);
      L[x] = v;
      all &= v;
      gas &= static_cast<unsigned char>((fl[x] & 0xFF) == kGas);
    }
    if (ghost_row) {
      all = 3;
      for (std::size_t x = 1; x + 1 < rl; ++x) {
        if (!L[x] && prefilled_wall(fl[x], static_cast<int>(x) - 1, y, z)) L[x] = 1;
        all &= L[x];
      }
    }
    for (std::size_t x : {std::size_t(0), rl - 1}) {
      unsigned char v = code(fl[x]);
      if (!v && prefilled_wall(fl[x], static_cast<int>(x) - 1, y, z)) v = 1;
      L[x] = v;
      all &= v | 2;    // the ends are never the centre of a cell's neighbourhood
    }
    row_nb[r] = all & 1;
    row_ctr[r] = (all >> 1) & 1;
    row_gas[r] = gas;
  }
  const double *nf = b.node_force.empty() ? nullptr : b.node_force.data();
  const bool df = !b.df_slot.empty();

  // The sums of a row, added up in row order after the sweep: the planes run upwards or
  // downwards (Block::pdf_ascending), and the totals must not depend on that or on the threads.
  struct RowSums {
    double lm, im, um;
    long long nif;
    bool bad, has_of;
    double of[3];
  };
  static thread_local std::vector<RowSums> row_sums_buf;
  row_sums_buf.resize(static_cast<std::size_t>(e.y) * e.z);
  RowSums *rsum = row_sums_buf.data();
  const bool ascending = b.pdf_ascending();
  // One plane after the other (Block::pdf): a plane's writes overwrite the current state two
  // planes behind it, which the barrier of the loop over the plane's rows keeps out of reach.
  // Rows are shared out dynamically: a plane through the surface or the impactor has rows of
  // general cells several times as costly as bulk rows, and every thread waits for the plane's
  // slowest at the barrier (each row's sums have their own slot: the result does not change).
#pragma omp parallel if (b.ncells() > kOmpMinCells)
  for (int zz = 0; zz < e.z; ++zz) {
    const int z = ascending ? zz : e.z - 1 - zz;
#pragma omp for schedule(dynamic, 4)
    for (int y = 0; y < e.y; ++y) {
      const std::size_t ri = static_cast<std::size_t>(y) + static_cast<std::size_t>(e.y) * z;
      RowSums &rs = rsum[ri];
      rs = RowSums{0.0, 0.0, 0.0, 0, false, false, {0.0, 0.0, 0.0}};
      rhf[ri] = 0;
      const std::size_t rc = static_cast<std::size_t>(y + 1) + se.y * (z + 1);    // this row
      if (row_gas[rc]) continue;
      double *rf = rff + 18 * ri;
      for (int k = 0; k < 18; ++k) rf[k] = 0.0;
      rhf[ri] = prefill_row_walls(b, pa, ri, p, rf);
      bool whole = row_ctr[rc];
      for (int dz = 0; dz < 3; ++dz)
        for (int dy = 0; dy < 3; ++dy) whole = whole && row_nb[static_cast<std::size_t>(y + dy) + se.y * (z + dz)];
      const std::size_t base = b.index(0, y, z);
      auto run_fast = [&](int x0, int len) {
        double m = 0.0, u2 = 0.0;
        if (df) {
          if (nf)
            fast_row<S, true, true>(b, a, out, base + x0, len, p, nf, m, u2);
          else
            fast_row<S, false, true>(b, a, out, base + x0, len, p, nullptr, m, u2);
        } else if (nf) {
          fast_row<S, true, false>(b, a, out, base + x0, len, p, nf, m, u2);
        } else {
          fast_row<S, false, false>(b, a, out, base + x0, len, p, nullptr, m, u2);
        }
        rs.lm += m;
        rs.um = std::max(rs.um, u2);
        if (!std::isfinite(m) || !std::isfinite(u2)) rs.bad = true;
      };
      if (whole) {
        run_fast(0, e.x);
        continue;
      }
      // Per-cell mask of this row, then alternate fast spans and general cells.
      static thread_local std::vector<unsigned char> mask_buf;
      mask_buf.resize(static_cast<std::size_t>(e.x));
      unsigned char *mask = mask_buf.data();
      const unsigned char *Lc = liq + rl * rc;
      for (int x = 0; x < e.x; ++x) mask[x] = (Lc[x + 1] >> 1) & 1;
      for (int dz = 0; dz < 3; ++dz)
        for (int dy = 0; dy < 3; ++dy) {
          const unsigned char *L = liq + rl * (static_cast<std::size_t>(y + dy) + se.y * (z + dz));
          for (int x = 0; x < e.x; ++x) mask[x] &= L[x] & L[x + 1] & L[x + 2];
        }
      KernelStats st;
      for (int x = 0; x < e.x;) {
        if (mask[x]) {
          int x1 = x;
          while (x1 < e.x && mask[x1]) ++x1;
          run_fast(x, x1 - x);
          x = x1;
          continue;
        }
        const std::uint8_t t = b.type(base + x);
        if (t == kLiquid || t == kInterface) general_cell(b, a, out, base + x, x, y, z, p, st);
        ++x;
      }
      rs.lm += st.liquid_mass;
      rs.im += st.interface_mass;
      rs.um = std::max(rs.um, st.umax2);
      rs.nif += st.n_interface;
      for (int k = 0; k < 18; ++k)
        if (st.face_force[k] != 0.0) {
          rf[k] += st.face_force[k];
          rhf[ri] = 1;
        }
      for (int k = 0; k < 3; ++k) rs.of[k] = st.obstacle_force[k];
      rs.has_of = st.obstacle_force[0] != 0.0 || st.obstacle_force[1] != 0.0 || st.obstacle_force[2] != 0.0;
      rs.bad = rs.bad || st.non_finite;
    }
  }
  KernelStats total;
  for (std::size_t ri = 0; ri < static_cast<std::size_t>(e.y) * e.z; ++ri) {
    const RowSums &rs = rsum[ri];
    total.liquid_mass += rs.lm;
    total.interface_mass += rs.im;
    total.umax2 = std::max(total.umax2, rs.um);
    total.n_interface += rs.nif;
    total.non_finite = total.non_finite || rs.bad;
    if (rhf[ri])
      for (int k = 0; k < 18; ++k) total.face_force[k] += rff[18 * ri + k];
    if (rs.has_of)
      for (int k = 0; k < 3; ++k) total.obstacle_force[k] += rs.of[k];
  }
  total.non_finite = total.non_finite || !std::isfinite(total.liquid_mass) ||
                     !std::isfinite(total.interface_mass);
  return total;
}

}    // namespace

KernelStats stream_collide(Block &b, const KernelParams &p)
{
  return b.pdf_precision() == PdfPrecision::kFloat ? stream_collide_t<float>(b, p) : stream_collide_t<double>(b, p);
}

void mark_interface_neighbourhood(Block &b, const unsigned char *active_rows)
{
  const Int3 e = b.extent();
#pragma omp parallel for collapse(2) schedule(static) if (b.ncells() > kOmpMinCells)
  for (int z = 0; z < e.z; ++z)
    for (int y = 0; y < e.y; ++y) {
      if (active_rows && !active_rows[static_cast<std::size_t>(y) + static_cast<std::size_t>(e.y) * z]) continue;
      for (int x = 0; x < e.x; ++x) {
        const std::size_t c = b.index(x, y, z);
        if (b.type(c) != kInterface) continue;
        bool gas = false, liq = false;
        for (int i = 1; i < kQ; ++i) {
          const std::uint8_t t = b.type(c + b.neighbour_offset(i));
          gas = gas || t == kGas;
          liq = liq || t == kLiquid;
        }
        std::uint16_t fl = static_cast<std::uint16_t>(b.flags[c] & ~(state::kNoGasNb | state::kNoLiquidNb));
        if (!gas) fl |= state::kNoGasNb;
        if (!liq) fl |= state::kNoLiquidNb;
        b.flags[c] = fl;
      }
    }
}

extern const KernelTable kernel_table;
const KernelTable kernel_table = {&stream_collide, &pair_step_applies, &stream_collide_pair,
                                  &mark_interface_neighbourhood};

}    // namespace LBFS_SIMD_NS
}    // namespace lbfs
LBFS_SIMD_TARGET_END
