#pragma once
// Internal to the SIMD copies of the stream-collide kernels (lbm_core/simd.h): kernels.cpp
// (stream_collide: row classes, the fast rows), kernels_links.cpp (box-wall links, the general
// per-link cell) and kernels_pair.cpp (the in-place two-step scheme). The lane arithmetic they
// share, and what one of them calls in another. Include it last: what follows its own includes
// belongs to the including copy's level (namespace LBFS_SIMD_NS, target pragma).
#include "kernels_simd.h"
#include "simd.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <type_traits>
#if defined(__SSE2__)
#include <immintrin.h>
#endif

LBFS_SIMD_TARGET_BEGIN
namespace lbfs {
namespace LBFS_SIMD_NS {

using namespace d3q19;

// Each unit's own copy (internal linkage), as when the three were one file.
namespace {

// c.x = cx x + cy y + cz z, left to right, with the terms of zero components left out: the
// compiler must keep a product 0 * x (it is -0 or NaN for some x), and after unrolling the
// collision's components are constants, so this drops 48 of its ~300 operations per cell. The
// result is that of the full sum but for the sign of an exact zero.
template <class T> inline T cdot(int cx, int cy, int cz, const T &x, const T &y, const T &z)
{
  if (cx) {
    T r = double(cx) * x;
    if (cy) r = r + double(cy) * y;
    if (cz) r = r + double(cz) * z;
    return r;
  }
  if (cy) {
    T r = double(cy) * y;
    if (cz) r = r + double(cz) * z;
    return r;
  }
  return double(cz) * z;
}

// TRT collision with Guo forcing, pair-wise over opposite directions; BGK is wp == wm.
// u must already contain the F/2 shift.
// T is double or a GCC vector of doubles (the explicit-SIMD fast path); scalars broadcast.
// kDepartures (float storage, fast rows): f holds s_i = f_i - w_i and drho = rho - 1 = sum s_i;
// the weights cancel from the differences, so no w_i is added on load or taken off on store, the
// symmetric equilibrium's departure is w (drho + rho (4.5 (c.u)^2 - 1.5 u^2)), and f[0] is left
// for the store, which closes the balance on the rounded values (fast_row).
template <bool kDepartures = false, class T>
inline void collide(T *f, T rho, T ux, T uy, T uz, T fx, T fy, T fz, double wp, double wm, T drho = T{})
{
  const T uu = ux * ux + uy * uy + uz * uz;
  const T uf = ux * fx + uy * fy + uz * fz;
  const double kp = 1.0 - 0.5 * wp, km = 1.0 - 0.5 * wm;
#pragma GCC unroll 9
  for (int k = 1; k < kQ; k += 2) {
    const T cu = cdot(kCx[k], kCy[k], kCz[k], ux, uy, uz);
    const T cf = cdot(kCx[k], kCy[k], kCz[k], fx, fy, fz);
    const double w = kW[k];
    const T fp = 0.5 * (f[k] + f[k + 1]), fm = 0.5 * (f[k] - f[k + 1]);
    T eqp;
    if constexpr (kDepartures)
      eqp = w * (drho + rho * (4.5 * cu * cu - 1.5 * uu));
    else
      eqp = w * rho * (1.0 + 4.5 * cu * cu - 1.5 * uu);
    const T eqm = w * rho * 3.0 * cu;
    const T dp = wp * (eqp - fp) + kp * w * (9.0 * cu * cf - 3.0 * uf);
    const T dm = wm * (eqm - fm) + km * w * 3.0 * cf;
    f[k] += dp + dm;
    f[k + 1] += dp - dm;
  }
  if constexpr (!kDepartures) {
    // The rest population closes the mass balance: collision conserves rho exactly in exact
    // arithmetic; taking f0 = rho - sum(others) keeps the rounding of a steady state from
    // adding up step after step (it otherwise drifts ~1e-16 relative per step).
    T others = f[1];
#pragma GCC unroll 17
    for (int k = 2; k < kQ; ++k) others += f[k];
    f[0] = rho - others;
  }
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

// Velocity with the F/2 shift and the collision of kW8 cells (on departures: collide); returns
// |u|^2.
template <bool kDepartures = false>
inline V collide_lanes(V f[kQ], V rho, V jx, V jy, V jz, V fx, V fy, V fz, const KernelParams &p, V drho = V{})
{
  const V inv = 1.0 / rho;
  const V ux = (jx + 0.5 * fx) * inv, uy = (jy + 0.5 * fy) * inv, uz = (jz + 0.5 * fz) * inv;
  collide<kDepartures>(f, rho, ux, uy, uz, fx, fy, fz, p.omega_plus, p.omega_minus, drho);
  return ux * ux + uy * uy + uz * uz;
}

// Direct forcing of one cell (or kW8 lanes) inside the collision: with A = sum of the node
// weights and B = sum of w u_p of the particles covering it (the cell's Block::df_pool slot), u_f
// the velocity of the collision without the particles, the particles get w rho (u_f - u_p) each
// and the fluid the reaction -rho (A u_f - B) (particles_direct_forcing.h). Returns rho, u_f in
// mom (stored in the slot, over A and B).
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

}    // namespace

// PDF values of the array a (storage type S: Block::pdf_data) in double, by direction i and cell c.
template <class S> inline double load_pdf(const S *a, std::size_t n, int i, std::size_t c)
{
  return PdfCodec<S>::load(a[i * n + c], i);
}
template <class S> inline void store_pdf(S *a, std::size_t n, int i, std::size_t c, double v)
{
  a[i * n + c] = PdfCodec<S>::store(v, i);
}
// The post-collision values f of cell c (density rho) into the array out. Float storage rounds
// each departure f_i - w_i and stores the rest population last: the density's departure less the
// other 18 as rounded, so that the stored values still sum to the density but for the rounding
// of that one value (fast_row's put_all, the same rule per lane). collide() closes the balance
// the same way in double.
template <class S> inline void store_cell(S *out, std::size_t n, std::size_t c, const double f[kQ], double rho)
{
  if constexpr (std::is_same_v<S, double>) {
    for (int i = 0; i < kQ; ++i) out[i * n + c] = f[i];
  } else {
    double others = 0.0;
    for (int i = 1; i < kQ; ++i) {
      const S v = PdfCodec<S>::store(f[i], i);
      out[i * n + c] = v;
      others += static_cast<double>(v);
    }
    out[c] = static_cast<S>((rho - 1.0) - others);
  }
}

// kernels_links.cpp (instantiated for S = double and float)
// Lists every link from a box-wall ghost cell into the block (Block::wall_links).
void build_wall_links(Block &b);
// Prefills the box-wall ghost slots that the fluid cells of row ri pull from; adds the links'
// momentum to ff (this row's face forces). Returns whether the row has any such link.
template <class S> bool prefill_row_walls(Block &b, S *a, std::size_t ri, const KernelParams &p, double ff[18]);
// Stream-collide of one liquid or interface cell c (local lx, ly, lz) whose neighbours are of
// any kind, link by link.
template <class S>
void general_cell(Block &b, const S *a, S *out, std::size_t c, int lx, int ly, int lz, const KernelParams &p,
                  KernelStats &st);

// kernels_pair.cpp
bool pair_step_applies(const Block &b);
KernelStats stream_collide_pair(Block &b, const KernelParams &p, KernelStats *first);

}    // namespace LBFS_SIMD_NS
}    // namespace lbfs
LBFS_SIMD_TARGET_END
