// Compiled once per SIMD level (lbm_core/simd.h): everything below the includes is this
// copy's, in namespace lbfs::LBFS_SIMD_NS; kernels_dispatch.cpp calls the copy of the level
// chosen at run time.
#include "kernels_simd.h"
#include "simd.h"

#include <algorithm>
#include <cstdint>
#if defined(__SSE2__)
#include <immintrin.h>
#endif
#include <cmath>
#include <vector>

LBFS_SIMD_TARGET_BEGIN
namespace lbfs {
namespace LBFS_SIMD_NS {

using namespace d3q19;

namespace {

// TRT collision with Guo forcing, pair-wise over opposite directions; BGK is wp == wm.
// u must already contain the F/2 shift.
// T is double or a GCC vector of doubles (the explicit-SIMD fast path); scalars broadcast.
template <class T>
inline void collide(T *f, T rho, T ux, T uy, T uz, T fx, T fy, T fz, double wp, double wm)
{
  const T uu = ux * ux + uy * uy + uz * uz;
  const T uf = ux * fx + uy * fy + uz * fz;
  const double kp = 1.0 - 0.5 * wp, km = 1.0 - 0.5 * wm;
#pragma GCC unroll 9
  for (int k = 1; k < kQ; k += 2) {
    const double cx = kCx[k], cy = kCy[k], cz = kCz[k];
    const T cu = cx * ux + cy * uy + cz * uz;
    const T cf = cx * fx + cy * fy + cz * fz;
    const double w = kW[k];
    const T fp = 0.5 * (f[k] + f[k + 1]), fm = 0.5 * (f[k] - f[k + 1]);
    const T eqp = w * rho * (1.0 + 4.5 * cu * cu - 1.5 * uu);
    const T eqm = w * rho * 3.0 * cu;
    const T dp = wp * (eqp - fp) + kp * w * (9.0 * cu * cf - 3.0 * uf);
    const T dm = wm * (eqm - fm) + km * w * 3.0 * cf;
    f[k] += dp + dm;
    f[k + 1] += dp - dm;
  }
  // The rest population closes the mass balance: collision conserves rho exactly in exact
  // arithmetic; taking f0 = rho - sum(others) keeps the rounding of a steady state from
  // adding up step after step (it otherwise drifts ~1e-16 relative per step).
  T others = f[1];
#pragma GCC unroll 17
  for (int k = 2; k < kQ; ++k) others += f[k];
  f[0] = rho - others;
}

#if LBFS_SIMD_LEVEL >= 2
constexpr int kW8 = 8;
#elif LBFS_SIMD_LEVEL >= 1
constexpr int kW8 = 4;
#else
constexpr int kW8 = 2;    // SSE2: 16 registers; wider vectors would spill the 19 PDFs
#endif
typedef double V __attribute__((vector_size(kW8 * sizeof(double))));

// Streaming (non-temporal) store of one full vector to an aligned address: skips the
// write-allocate read of the destination line (456 -> 304 B of traffic per update).
inline void stream_store(double *p, const V &v)
{
#if LBFS_SIMD_LEVEL >= 2
  _mm512_stream_pd(p, reinterpret_cast<const __m512d &>(v));
#elif LBFS_SIMD_LEVEL >= 1
  _mm256_stream_pd(p, reinterpret_cast<const __m256d &>(v));
#elif defined(__SSE2__)
  _mm_stream_pd(p, reinterpret_cast<const __m128d &>(v));
#else
  __builtin_memcpy(p, &v, sizeof(V));
#endif
}

// Lanes 0..len-1 of a vector from / to memory. A memcpy of run-time length is a library call
// (measured: 3 calls per vector for the node force were a tenth of the tank's kernel time).
inline void load_lanes(V &v, const double *p, int len)
{
  if (len == kW8) {
    __builtin_memcpy(&v, p, sizeof(V));
    return;
  }
  for (int l = 0; l < len; ++l) v[l] = p[l];
}
inline void store_lanes(double *p, const V &v, int len)
{
  if (len == kW8) {
    __builtin_memcpy(p, &v, sizeof(V));
    return;
  }
  for (int l = 0; l < len; ++l) p[l] = v[l];
}

// Whole row of cells whose 3x3 neighbour rows are all plain liquid: no branches per link.
// Density and momentum of kW8 cells (the same operations in the same order for every path).
inline void moments(const V f[kQ], V &rho, V &jx, V &jy, V &jz)
{
  rho = f[0];
  jx = f[1] - f[2];
  jy = f[3] - f[4];
  jz = f[5] - f[6];
#pragma GCC unroll 18
  for (int i = 1; i < kQ; ++i) rho += f[i];
#pragma GCC unroll 12
  for (int i = 7; i < kQ; ++i) {
    if (kCx[i]) jx += double(kCx[i]) * f[i];
    if (kCy[i]) jy += double(kCy[i]) * f[i];
    if (kCz[i]) jz += double(kCz[i]) * f[i];
  }
}

// Velocity with the F/2 shift and the collision of kW8 cells; returns |u|^2.
inline V collide_lanes(V f[kQ], V rho, V jx, V jy, V jz, V fx, V fy, V fz, const KernelParams &p)
{
  const V inv = 1.0 / rho;
  const V ux = (jx + 0.5 * fx) * inv, uy = (jy + 0.5 * fy) * inv, uz = (jz + 0.5 * fz) * inv;
  collide(f, rho, ux, uy, uz, fx, fy, fz, p.omega_plus, p.omega_minus);
  return ux * ux + uy * uy + uz * uz;
}

// Direct forcing of one cell (or kW8 lanes) inside the collision: with A = sum of the node
// weights and B = sum of w u_p of the particles covering it (Block::df_coef), u_f the velocity
// of the collision without the particles, the particles get w rho (u_f - u_p) each and the fluid
// the reaction -rho (A u_f - B) (particles_direct_forcing.h). Writes rho, u_f to df_moments.
// Lanes with A = 0 get a reaction of exactly +-0, so their force is unchanged bit for bit.
template <class T>
inline void direct_forcing(T rho, T jx, T jy, T jz, T &fx, T &fy, T &fz, T A, T bx, T by, T bz, T mom[4])
{
  const T ufx = (jx + 0.5 * fx) / rho, ufy = (jy + 0.5 * fy) / rho, ufz = (jz + 0.5 * fz) / rho;
  mom[0] = rho;
  mom[1] = ufx;
  mom[2] = ufy;
  mom[3] = ufz;
  fx -= rho * (A * ufx - bx);
  fy -= rho * (A * ufy - by);
  fz -= rho * (A * ufz - bz);
}

template <bool kNodeForce, bool kDF>
void fast_row(const Block &b, const double *a, double *out, std::size_t base, int nx,
              const KernelParams &p, const double *nf, double &mass, double &umax2)
{
  const std::size_t n = b.ncells();
  const double *src[kQ];
  double *dst[kQ];
  for (int i = 0; i < kQ; ++i) {
    src[i] = a + i * n + base - b.neighbour_offset(i);
    dst[i] = out + i * n + base;
  }
  const double *nfx = kNodeForce ? nf + base : nullptr;
  const double *nfy = kNodeForce ? nf + n + base : nullptr;
  const double *nfz = kNodeForce ? nf + 2 * n + base : nullptr;
  const double *dfc = kDF ? b.df_coef.data() + base : nullptr;
  const double *dfb = kDF ? b.df_coef.data() + n + 3 * base : nullptr;
  double *dfm = kDF ? const_cast<double *>(b.df_moments.data()) + 4 * base : nullptr;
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
  const std::size_t mis = (reinterpret_cast<std::uintptr_t>(dst[0]) / sizeof(double)) % kW8;
  const int head = mis ? std::min<int>(nx, static_cast<int>(kW8 - mis)) : 0;
  const bool aligned = (reinterpret_cast<std::uintptr_t>(dst[0] + head) % sizeof(V)) == 0;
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
#pragma GCC unroll 19
      for (int i = 0; i < kQ; ++i) __builtin_memcpy(&f[i], src[i] + x0, sizeof(V));
    } else {
      for (int i = 0; i < kQ; ++i) {
        f[i] = V{} + kW[i];    // padding lanes: fluid at rest, rho = 1 (no division by 0)
        load_lanes(f[i], src[i] + x0, len);
      }
    }
    V rho, jx, jy, jz;
    moments(f, rho, jx, jy, jz);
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
      V A = V{} + 0.0;
      load_lanes(A, dfc + x0, len);
      bool any = false;
      for (int l = 0; l < kW8; ++l) any = any || A[l] != 0.0;
      if (any) {    // most vectors hold no particle node: skip the other 7 streams
        V B[3] = {V{} + 0.0, V{} + 0.0, V{} + 0.0}, mom[4];
        for (int l = 0; l < len; ++l)
          for (int d = 0; d < 3; ++d) B[d][l] = dfb[3 * (x0 + l) + d];
        direct_forcing(rho, jx, jy, jz, fx, fy, fz, A, B[0], B[1], B[2], mom);
        for (int l = 0; l < len; ++l)
          for (int k = 0; k < 4; ++k) dfm[4 * (x0 + l) + k] = mom[k][l];
      }
    }
    const V u2 = collide_lanes(f, rho, jx, jy, jz, fx, fy, fz, p);
    if (len == kW8) {
      if (aligned) {
#pragma GCC unroll 19
        for (int i = 0; i < kQ; ++i) stream_store(dst[i] + x0, f[i]);
      } else {
#pragma GCC unroll 19
        for (int i = 0; i < kQ; ++i) __builtin_memcpy(dst[i] + x0, &f[i], sizeof(V));
      }
      vm += rho;
      vum = u2 > vum ? u2 : vum;
    } else {
      for (int i = 0; i < kQ; ++i) store_lanes(dst[i] + x0, f[i], len);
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

// Class of an interface cell for Thuerey's modified mass exchange.
inline int fs_class(std::uint16_t fl)
{
  const bool no_liq = fl & state::kNoLiquidNb, no_gas = fl & state::kNoGasNb;
  if (no_liq && !no_gas) return 1;    // should empty
  if (no_gas && !no_liq) return 2;    // should fill
  return 0;
}

// Mass flowing into x across one interface-interface link (Thuerey 2007, table 4.1).
inline double exchange_ii(int cx, int cs, double in, double out)
{
  if (cx == cs) return in - out;
  if (cx == 0) return cs == 1 ? in : -out;
  if (cx == 1) return -out;
  return in;    // cx == 2
}

inline int dir_of(int cx, int cy, int cz)
{
  for (int i = 0; i < kQ; ++i)
    if (kCx[i] == cx && kCy[i] == cy && kCz[i] == cz) return i;
  return -1;
}

struct DirTable {
  int flip[8][kQ];    // flip[mask][i]: direction i with the components in mask (bit d) negated
  DirTable()
  {
    for (int m = 0; m < 8; ++m)
      for (int i = 0; i < kQ; ++i)
        flip[m][i] = dir_of((m & 1) ? -kCx[i] : kCx[i], (m & 2) ? -kCy[i] : kCy[i],
                            (m & 4) ? -kCz[i] : kCz[i]);
  }
};
const DirTable kDirs;

// Momentum to a box wall: each component goes to the face of its axis if the source lies
// beyond that face, else to the first face the source lies beyond (edges are split by axis).
// Returns the face-force slot (3 * face + component) of component d.
inline int face_slot(int mask_out, const int gs[3], int d)
{
  int first = -1;
  for (int k = 0; k < 3; ++k)
    if (mask_out & (1 << k)) {
      first = k;
      break;
    }
  const int ax = (mask_out & (1 << d)) ? d : first;
  return 3 * (2 * ax + (gs[ax] < 0 ? 0 : 1)) + d;
}
inline void add_face(double *face_force, int mask_out, const int gs[3], const double mom[3])
{
  for (int d = 0; d < 3; ++d) face_force[face_slot(mask_out, gs, d)] += mom[d];
}

// Free slip: the population entering through a link in direction i from a wall ghost beyond
// the faces in `outside` comes, by specular reflection over the free-slip axes, from the cell
// at offset m of the receiver, in direction *im.
inline void free_slip_mirror(const DomainSpec &dom, int outside, const int gs[3], int i, int *im, int m[3])
{
  int mask = 0;
  for (int d = 0; d < 3; ++d)
    if ((outside & (1 << d)) && dom.faces[2 * d + (gs[d] < 0 ? 0 : 1)] == FaceType::kFreeSlip) mask |= 1 << d;
  *im = kDirs.flip[mask][i];
  m[0] = (mask & 1) ? 0 : -kCx[i];
  m[1] = (mask & 2) ? 0 : -kCy[i];
  m[2] = (mask & 4) ? 0 : -kCz[i];
}

// Axes (bit d) along which global cell gs lies beyond a wall face. Beyond a periodic face the
// ghost is an image of an inner cell, so only wall axes count.
inline int outside_axes(const DomainSpec &dom, const int gs[3])
{
  int outside = 0;
  for (int d = 0; d < 3; ++d)
    if (!dom.periodic(d) && (gs[d] < 0 || gs[d] >= dom.size[d])) outside |= 1 << d;
  return outside;
}

inline bool is_box_wall_type(std::uint8_t t) { return t == kNoSlipWall || t == kFreeSlipWall; }

// A link into fluid cell c (local lx, ly, lz) in direction i from a static box-wall cell of type
// ts beyond the faces in `outside` (global coordinates gs): the population that enters c and the
// gauge momentum the link gives the wall. general_cell uses it; prefill_row_walls computes the
// same from the link list of build_wall_links, so a cell gets the same value either way.
struct WallLink {
  double f = 0.0;
  double mom[3] = {0, 0, 0};
  bool mirrored = false;    // free slip: f came from fluid cell `mirror` through the mirror
  std::size_t mirror = 0;
};
inline WallLink box_wall_link(const Block &b, const double *a, std::size_t c, int lx, int ly, int lz,
                              int i, std::uint8_t ts, int outside, const int gs[3],
                              const KernelParams &p)
{
  const std::size_t n = b.ncells();
  const double out_pop = a[opposite(i) * n + c];    // leaves c towards the wall
  const double cin[3] = {double(kCx[i]), double(kCy[i]), double(kCz[i])};
  WallLink w;
  if (ts == kFreeSlipWall) {
    // Specular reflection: mirror the free-slip axes back onto our own plane.
    int im, m[3];
    free_slip_mirror(b.domain(), outside, gs, i, &im, m);
    const std::size_t sm = b.index(lx + m[0], ly + m[1], lz + m[2]);
    if (is_fluid(b.type(sm))) {
      w.f = a[im * n + sm];
      w.mirrored = true;
      w.mirror = sm;
      const double g = w.f - kW[i] * p.rho_gas;
      w.mom[0] = g * (kCx[im] - cin[0]);
      w.mom[1] = g * (kCy[im] - cin[1]);
      w.mom[2] = g * (kCz[im] - cin[2]);
      return w;
    }
    // Mirror source not fluid (corner with a no-slip face): fall back to bounce-back.
  }
  w.f = out_pop;
  // Gauge momentum given to the wall: out (towards it) minus in (back), ambient removed.
  const double g = -(out_pop + w.f) + 2.0 * kW[i] * p.rho_gas;
  for (int d = 0; d < 3; ++d) w.mom[d] = g * cin[d];
  return w;
}

// Lists every link from a box-wall ghost cell s into the block (receiver c = s + c_i), grouped
// by the receiver's row, in the order x, then direction: Block::wall_links (see block.h).
void build_wall_links(Block &b)
{
  const Int3 e = b.extent(), off = b.offset();
  const DomainSpec &dom = b.domain();
  // Directions whose source lies beyond the block for a cell on the given sides (k = sx + 3 sy
  // + 9 sz; side 0 inside, 1 at the low end, 2 at the high end), in ascending order.
  int cn[27], cdir[27][kQ];
  for (int k = 0; k < 27; ++k) {
    cn[k] = 0;
    const int side[3] = {k % 3, (k / 3) % 3, k / 9};
    for (int i = 1; i < kQ; ++i) {
      const int c[3] = {kCx[i], kCy[i], kCz[i]};
      bool out = false;
      for (int d = 0; d < 3; ++d) out = out || (side[d] == 1 && c[d] == 1) || (side[d] == 2 && c[d] == -1);
      if (out) cdir[k][cn[k]++] = i;
    }
  }
  const bool thin = e.x < 2 || e.y < 2 || e.z < 2;    // a cell at both ends of an axis
  auto side = [](int v, int ext) { return v == 0 ? 1 : (v == ext - 1 ? 2 : 0); };
  b.wall_links.clear();
  b.wall_link_rows.assign(static_cast<std::size_t>(e.y) * e.z + 1, 0);
  auto visit = [&](int x, int y, int z) {
    const int k = side(x, e.x) + 3 * side(y, e.y) + 9 * side(z, e.z);
    const int nd = thin ? kQ - 1 : cn[k];
    for (int m = 0; m < nd; ++m) {
      const int i = thin ? m + 1 : cdir[k][m];
      const int sx = x - kCx[i], sy = y - kCy[i], sz = z - kCz[i];
      if (b.is_interior(sx, sy, sz)) continue;
      const std::size_t s = b.index(sx, sy, sz);
      const std::uint8_t ts = b.type(s);
      if (!is_box_wall_type(ts)) continue;
      const int gs[3] = {off.x + sx, off.y + sy, off.z + sz};
      const int outside = outside_axes(dom, gs);
      if (!outside) continue;
      Block::WallLinkRec r{};
      r.s = s;
      r.c = b.index(x, y, z);
      r.sm = r.c;
      r.i = static_cast<std::uint8_t>(i);
      r.io = static_cast<std::uint8_t>(opposite(i));
      r.im = r.i;
      r.ts = ts;
      if (ts == kFreeSlipWall) {    // as box_wall_link
        int im, mo[3];
        free_slip_mirror(dom, outside, gs, i, &im, mo);
        r.im = static_cast<std::uint8_t>(im);
        r.sm = b.index(x + mo[0], y + mo[1], z + mo[2]);
      }
      for (int d = 0; d < 3; ++d) r.face[d] = static_cast<std::uint8_t>(face_slot(outside, gs, d));
      b.wall_links.push_back(r);
    }
  };
  for (int z = 0; z < e.z; ++z)
    for (int y = 0; y < e.y; ++y) {
      if (y == 0 || z == 0 || y == e.y - 1 || z == e.z - 1) {
        for (int x = 0; x < e.x; ++x) visit(x, y, z);
      } else {
        visit(0, y, z);
        if (e.x > 1) visit(e.x - 1, y, z);
      }
      b.wall_link_rows[static_cast<std::size_t>(y) + static_cast<std::size_t>(e.y) * z + 1] =
          static_cast<std::uint32_t>(b.wall_links.size());
    }
}

// For the fluid cells of row ri next to a box wall: writes into each box-wall ghost slot (i, s)
// they pull from the population they receive (bounce-back or free-slip mirror, as
// box_wall_link) and adds the link's momentum to ff (this row's face forces). A wall slot is
// read only by s + c_i, so after this the fast SIMD path treats liquid next to a wall like bulk
// liquid; doing it row by row inside the kernel's loop is race-free and finds the row's PDFs
// in cache. Reads: pdf of the row's cells and of mirror cells, flags. Writes: wall-ghost slots.
// Returns whether any link was found.
bool prefill_row_walls(Block &b, double *a, std::size_t ri, const KernelParams &p, double ff[18])
{
  const std::size_t n = b.ncells();
  const std::uint32_t lo = b.wall_link_rows[ri], hi = b.wall_link_rows[ri + 1];
  bool any = false;
  for (std::uint32_t k = lo; k < hi; ++k) {
    const Block::WallLinkRec &r = b.wall_links[k];
    if (b.type(r.s) != r.ts || !is_fluid(b.type(r.c))) continue;
    const int i = r.i;
    const double cin[3] = {double(kCx[i]), double(kCy[i]), double(kCz[i])};
    double f, mom[3];
    if (r.ts == kFreeSlipWall && is_fluid(b.type(r.sm))) {
      f = a[r.im * n + r.sm];
      const double g = f - kW[i] * p.rho_gas;
      mom[0] = g * (kCx[r.im] - cin[0]);
      mom[1] = g * (kCy[r.im] - cin[1]);
      mom[2] = g * (kCz[r.im] - cin[2]);
    } else {
      const double out_pop = a[r.io * n + r.c];
      f = out_pop;
      const double g = -(out_pop + f) + 2.0 * kW[i] * p.rho_gas;
      for (int d = 0; d < 3; ++d) mom[d] = g * cin[d];
    }
    a[i * n + r.s] = f;
    for (int d = 0; d < 3; ++d) ff[r.face[d]] += mom[d];
    any = true;
  }
  return any;
}

// General cell: any mix of neighbour kinds.
void general_cell(Block &b, const double *a, double *out, std::size_t c, int lx, int ly, int lz,
                  const KernelParams &p, KernelStats &st)
{
  const std::size_t n = b.ncells();
  const std::uint16_t fl = b.flags[c];
  const std::uint8_t t = static_cast<std::uint8_t>(fl & 0xFF);
  const bool iface = t == kInterface;
  const DomainSpec &dom = b.domain();
  const Int3 off = b.offset();
  // Previous (post-collision) state of the cell, computed only if a link needs it.
  bool have_old = false;
  double rho_old = 0.0, uo[3] = {0, 0, 0};
  auto old_state = [&]() {
    if (have_old) return;
    double r = 0.0, j[3] = {0, 0, 0};
    for (int i = 0; i < kQ; ++i) {
      const double v = a[i * n + c];
      r += v;
      j[0] += kCx[i] * v;
      j[1] += kCy[i] * v;
      j[2] += kCz[i] * v;
    }
    rho_old = r;
    for (int d = 0; d < 3; ++d) uo[d] = r > 0.0 ? j[d] / r : 0.0;
    have_old = true;
  };
  const int cls = iface ? fs_class(fl) : 0;
  const double phi = b.fill[c];
  double f[kQ];
  double dm = 0.0;
  f[0] = a[c];
  for (int i = 1; i < kQ; ++i) {
    const int io = opposite(i);
    const std::size_t s = c - b.neighbour_offset(i);
    const std::uint16_t fs = b.flags[s];
    const std::uint8_t ts = static_cast<std::uint8_t>(fs & 0xFF);
    const double out_pop = a[io * n + c];    // leaves x towards s
    if (ts == kLiquid || ts == kInterface) {
      f[i] = a[i * n + s];
      if (iface) {
        if (ts == kLiquid)
          dm += f[i] - out_pop;
        else {
          const double alpha = 0.5 * (phi + b.fill[s]);
          dm += alpha * (p.thurey_exchange ? exchange_ii(cls, fs_class(fs), f[i], out_pop)
                                           : f[i] - out_pop);
        }
      }
      continue;
    }
    if (ts == kGas) {
      // Koerner: the gas side is in equilibrium at the atmosphere density and our velocity.
      old_state();
      f[i] = feq(i, p.rho_gas, uo[0], uo[1], uo[2]) + feq(io, p.rho_gas, uo[0], uo[1], uo[2]) -
             out_pop;
      continue;
    }
    // Solid neighbour: global coordinates of the source tell box walls from inner solids.
    const int gs[3] = {off.x + lx - kCx[i], off.y + ly - kCy[i], off.z + lz - kCz[i]};
    const int outside = outside_axes(dom, gs);
    const double cin[3] = {double(kCx[i]), double(kCy[i]), double(kCz[i])};
    if (outside && is_box_wall_type(ts)) {
      // The link's face force is counted by prefill_row_walls (same value).
      const WallLink w = box_wall_link(b, a, c, lx, ly, lz, i, ts, outside, gs, p);
      f[i] = w.f;
      // Through the mirror this is a fluid link between c and the mirror cell: track its mass
      // like one (that cell does the same with the roles swapped, so the pair stays antisymmetric).
      if (iface && w.mirrored) {
        const std::uint16_t fm = b.flags[w.mirror];
        if ((fm & 0xFF) == kLiquid)
          dm += f[i] - out_pop;
        else {
          const double alpha = 0.5 * (phi + b.fill[w.mirror]);
          dm += alpha * (p.thurey_exchange ? exchange_ii(cls, fs_class(fm), f[i], out_pop) : f[i] - out_pop);
        }
      }
      continue;
    }
    f[i] = out_pop;
    double uw_dot = 0.0;
    if (is_moving_solid(ts) && !b.solid_velocity.empty()) {
      old_state();
      uw_dot = cin[0] * b.solid_velocity[s] + cin[1] * b.solid_velocity[n + s] +
               cin[2] * b.solid_velocity[2 * n + s];
      f[i] += 6.0 * kW[i] * rho_old * uw_dot;
    }
    // Gauge momentum given to the solid: out (towards it) minus in (back), ambient removed.
    const double g = -(out_pop + f[i]) + 2.0 * kW[i] * p.rho_gas;
    const double mom[3] = {g * cin[0], g * cin[1], g * cin[2]};
    if (outside) {
      add_face(st.face_force.data(), outside, gs, mom);
    } else if (is_moving_solid(ts) && !b.solid_force.empty()) {
      for (int d = 0; d < 3; ++d) {
#pragma omp atomic
        b.solid_force[d * n + s] += mom[d];
      }
    } else {
      for (int d = 0; d < 3; ++d) st.obstacle_force[d] += mom[d];
    }
  }
  double rho = 0.0, j[3] = {0, 0, 0};
  for (int i = 0; i < kQ; ++i) {
    rho += f[i];
    j[0] += kCx[i] * f[i];
    j[1] += kCy[i] * f[i];
    j[2] += kCz[i] * f[i];
  }
  const double wf = iface && p.fill_weighted_gravity ? std::clamp(phi, 0.0, 1.0) : 1.0;
  double F[3] = {p.force[0] * wf, p.force[1] * wf, p.force[2] * wf};
  if (!b.node_force.empty())
    for (int d = 0; d < 3; ++d) F[d] += b.node_force[d * n + c];
  if (!b.df_coef.empty() && b.df_coef[c] != 0.0) {
    double mom[4];
    direct_forcing(rho, j[0], j[1], j[2], F[0], F[1], F[2], b.df_coef[c], b.df_coef[n + 3 * c],
                   b.df_coef[n + 3 * c + 1], b.df_coef[n + 3 * c + 2], mom);
    for (int k = 0; k < 4; ++k) b.df_moments[4 * c + k] = mom[k];
  }
  const double inv = 1.0 / rho;
  const double ux = (j[0] + 0.5 * F[0]) * inv, uy = (j[1] + 0.5 * F[1]) * inv,
               uz = (j[2] + 0.5 * F[2]) * inv;
  collide(f, rho, ux, uy, uz, F[0], F[1], F[2], p.omega_plus, p.omega_minus);
  for (int i = 0; i < kQ; ++i) out[i * n + c] = f[i];
  const double u2 = ux * ux + uy * uy + uz * uz;
  st.umax2 = std::max(st.umax2, u2);
  if (!std::isfinite(rho) || !std::isfinite(u2) || !(rho > 0.0)) st.non_finite = true;
  if (iface) {
    b.mass[c] += dm;
    b.macro[c] = rho;
    b.macro[n + c] = ux;
    b.macro[2 * n + c] = uy;
    b.macro[3 * n + c] = uz;
    st.interface_mass += b.mass[c];
    ++st.n_interface;
  } else {
    st.liquid_mass += rho;
  }
}

}    // namespace

KernelStats stream_collide(Block &b, const KernelParams &p)
{
  const Int3 e = b.extent();
  const Int3 se = b.stride_extent();
  double *pa = b.pdf();
  const double *a = pa;
  double *out = b.pdf_next();
  // Face forces of the wall links, per row (summed in row order after the loop, so they do not
  // depend on the number of threads).
  static thread_local std::vector<double> row_ff;
  static thread_local std::vector<unsigned char> row_has_ff;
  row_ff.resize(18 * static_cast<std::size_t>(e.y) * e.z);
  row_has_ff.assign(static_cast<std::size_t>(e.y) * e.z, 0);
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
  const bool df = !b.df_coef.empty();

  KernelStats total;
  double lm = 0.0, im = 0.0, um = 0.0, ff[18] = {}, of[3] = {};
  long long nif = 0;
  bool bad = false;
#pragma omp parallel for collapse(2) schedule(static) reduction(+ : lm, im, nif, ff[:18], of[:3]) \
    reduction(max : um) reduction(|| : bad) if (b.ncells() > kOmpMinCells)
  for (int z = 0; z < e.z; ++z)
    for (int y = 0; y < e.y; ++y) {
      const std::size_t rc = static_cast<std::size_t>(y + 1) + se.y * (z + 1);    // this row
      if (row_gas[rc]) continue;
      {
        const std::size_t ri = static_cast<std::size_t>(y) + static_cast<std::size_t>(e.y) * z;
        double *rf = rff + 18 * ri;
        for (int k = 0; k < 18; ++k) rf[k] = 0.0;
        rhf[ri] = prefill_row_walls(b, pa, ri, p, rf);
      }
      bool whole = row_ctr[rc];
      for (int dz = 0; dz < 3; ++dz)
        for (int dy = 0; dy < 3; ++dy) whole = whole && row_nb[static_cast<std::size_t>(y + dy) + se.y * (z + dz)];
      const std::size_t base = b.index(0, y, z);
      auto run_fast = [&](int x0, int len) {
        double m = 0.0, u2 = 0.0;
        if (df) {
          if (nf)
            fast_row<true, true>(b, a, out, base + x0, len, p, nf, m, u2);
          else
            fast_row<false, true>(b, a, out, base + x0, len, p, nullptr, m, u2);
        } else if (nf) {
          fast_row<true, false>(b, a, out, base + x0, len, p, nf, m, u2);
        } else {
          fast_row<false, false>(b, a, out, base + x0, len, p, nullptr, m, u2);
        }
        lm += m;
        um = std::max(um, u2);
        if (!std::isfinite(m) || !std::isfinite(u2)) bad = true;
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
      lm += st.liquid_mass;
      im += st.interface_mass;
      um = std::max(um, st.umax2);
      nif += st.n_interface;
      for (int k = 0; k < 18; ++k) ff[k] += st.face_force[k];
      for (int k = 0; k < 3; ++k) of[k] += st.obstacle_force[k];
      bad = bad || st.non_finite;
    }
  total.liquid_mass = lm;
  total.interface_mass = im;
  total.umax2 = um;
  total.n_interface = nif;
  double wall_ff[18] = {};
  for (std::size_t ri = 0; ri < static_cast<std::size_t>(e.y) * e.z; ++ri)
    if (rhf[ri])
      for (int k = 0; k < 18; ++k) wall_ff[k] += rff[18 * ri + k];
  for (int k = 0; k < 18; ++k) total.face_force[k] = ff[k] + wall_ff[k];
  for (int k = 0; k < 3; ++k) total.obstacle_force[k] = of[k];
  total.non_finite = bad || !std::isfinite(lm) || !std::isfinite(im);
  return total;
}

bool pair_step_applies(const Block &b)
{
  const DomainSpec &dom = b.domain();
  for (int d = 0; d < 3; ++d)
    if (!dom.periodic(d) || b.extent()[d] != dom.size[d]) return false;    // one periodic block
  if (!b.node_force.empty() || !b.df_coef.empty() || !b.solid_velocity.empty()) return false;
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
