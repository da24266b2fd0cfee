#include "particles_direct_forcing.h"

#include "particles_geometry.h"

#include <Eigen/Geometry>    // cross()

#include <emmintrin.h>    // SSE2 streaming stores
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace lbfs {

namespace {

constexpr int kRowsAhead = 3;

// Two doubles in one SSE2 register (GCC/Clang vector extension): each lane's operations are the
// scalar ones, bit for bit (-ffp-contract=off: no fused multiply-add).
typedef double V2 __attribute__((vector_size(16)));

// Whether the node at local x of a row (ry2 = ry^2, rz2 = rz^2) lies inside the sphere: the
// voxelisation's test, rx^2 + ry^2 + rz^2 < a^2 with rx = x + ox - c, evaluated in the same order.
struct RowTest {
  double ry2, rz2, r2, c;    // c: the image centre's x
  int ox;                    // the block's x offset
  bool operator()(int x) const
  {
    const double rx = x + ox - c;
    return rx * rx + ry2 + rz2 < r2;
  }
};

}    // namespace

DirectForcing::DirectForcing(Fluid &fluid, DirectForcingOptions options) : opt_(options)
{
  fluid.enable_direct_forcing();
  nblocks_ = fluid.blocks().size();
  // Slots left by an earlier DirectForcing on this fluid point into a pool this one resizes.
  for (Block &b : fluid.blocks()) std::fill(b.df_slot.begin(), b.df_slot.end(), 0);
  for (const Block &b : fluid.blocks())
    if (b.ncells() > 0xFFFFFFFFu)
      throw Error("lbfs::DirectForcing: a block of " + std::to_string(b.ncells()) +
                  " cells (ghosts included); at most 2^32 - 1 are supported (split the lattice over more blocks)");
  shared_.resize(nblocks_);
}

void DirectForcing::set_particles(const SphereState *p, std::size_t n)
{
  for (std::size_t k = 0; k < n; ++k) {
    const bool ok = std::isfinite(p[k].radius) && p[k].radius > 0.0 && p[k].x.allFinite() &&
                    p[k].v.allFinite() && p[k].omega.allFinite();
    if (!ok)
      throw Error("lbfs::DirectForcing::set_particles: particle " + std::to_string(k) +
                  " has a non-finite state or radius <= 0");
  }
  parts_.assign(p, p + n);
  loads_.assign(n, SphereLoad{});
  stresslets_.assign(n, SphereStresslet{});
  interior_.assign(n, SphereLoad{});
  immersion_.assign(n, SphereImmersion{});
  prev_.clear();
  outside_.assign(n, 0);
}

void DirectForcing::set_previous_motion(const SphereState *p, std::size_t n)
{
  if (n != parts_.size())
    throw Error("lbfs::DirectForcing::set_previous_motion: " + std::to_string(n) +
                " previous states for " + std::to_string(parts_.size()) + " particles");
  for (std::size_t k = 0; k < n; ++k)
    if (!p[k].v.allFinite() || !p[k].omega.allFinite())
      throw Error("lbfs::DirectForcing::set_previous_motion: particle " + std::to_string(k) +
                  " has a non-finite velocity");
  prev_.assign(p, p + n);
}

SphereLoad buoyancy_load(const SphereImmersion &im, double volume, double rho0, const Eigen::Vector3d &g)
{
  SphereLoad b;
  if (!(im.nodes > 0.0)) return b;
  const double s = rho0 * volume / im.nodes, frac = im.weight / im.nodes;
  b.force = -s * im.weight * g;
  const Eigen::Vector3d arm = im.weighted_r - frac * im.r;
  b.torque = -s * arm.cross(g);
  return b;
}

std::size_t DirectForcing::bytes(const Fluid &fluid) const
{
  std::size_t sum = 0;
  for (const Block &b : fluid.blocks()) sum += b.df_slot.capacity() * sizeof(std::int32_t) + b.df_pool.capacity() * sizeof(double);
  for (const std::vector<ParticleNodes> *v : {&nodes_, &old_}) {
    sum += v->capacity() * sizeof(ParticleNodes);
    for (const ParticleNodes &pn : *v) sum += pn.boxes.capacity() * sizeof(ImageBox) + pn.spans.capacity() * sizeof(int);
  }
  for (const std::vector<std::vector<Shared>> *v : {&shared_, &shared_thread_})
    for (const std::vector<Shared> &l : *v) sum += l.capacity() * sizeof(Shared);
  for (const std::vector<unsigned char> &l : outside_thread_) sum += l.capacity();
  sum += split_.capacity() * sizeof(std::size_t) + mids_.capacity() * sizeof(mids_[0]);
  return sum;
}

const std::vector<SphereLoad> &DirectForcing::loads() const
{
  if (pending_)
    throw Error("lbfs::DirectForcing::loads: before_stream ran without after_stream (set both "
                "StepHooks: the loads are summed after the kernel applied the forcing)");
  return loads_;
}

const std::vector<SphereStresslet> &DirectForcing::stresslets() const
{
  if (pending_)
    throw Error("lbfs::DirectForcing::stresslets: before_stream ran without after_stream (set "
                "both StepHooks: the stresslets are summed after the kernel applied the forcing)");
  return stresslets_;
}

void DirectForcing::before_stream(Fluid &fluid)
{
  std::vector<Block> &blocks = fluid.blocks();
  const std::size_t np = parts_.size();
  stats_ = DirectForcingStats{};
  std::fill(outside_.begin(), outside_.end(), 0);
  nodes_.swap(old_);    // last call's nodes: their slots are cleared below
  nodes_.resize(nblocks_ * np);
  const long long npl = static_cast<long long>(np);
#pragma omp parallel for schedule(dynamic, 16)
  for (long long k = 0; k < npl; ++k) span_particle(fluid, static_cast<std::size_t>(k));
  // Node j of particle k owns slot first(k) + j (slots in particle order per block; slots of
  // nodes in gas or solid cells, or of later particles on a shared cell, stay unused).
  for (std::size_t bi = 0; bi < blocks.size(); ++bi) {
    std::size_t total = 0;
    for (std::size_t k = 0; k < np; ++k) {
      ParticleNodes &pn = nodes_[bi * np + k];
      for (ImageBox &bx : pn.boxes) bx.first += total;
      total += pn.nodes;
    }
    if (total >= 0x7FFFFFFFu)
      throw Error("lbfs::DirectForcing: " + std::to_string(total) +
                  " particle nodes on one block; at most 2^31 - 2 are supported (split the lattice over more blocks)");
    // The pool is rebuilt every call: when it must grow, free it before allocating the larger
    // one (a plain resize holds both, a transient of the whole pool: 83 MB, 19 B per cell, on
    // the N = 2000 main job), with 1/8 headroom so that a growing contact zone reallocates rarely.
    std::vector<double> &pool = blocks[bi].df_pool;
    constexpr std::size_t kSlot = Block::kDfSlot;
    if (kSlot * total > pool.capacity()) {
      std::vector<double>().swap(pool);
      pool.reserve(kSlot * total + kSlot * total / 8);
    }
    pool.resize(kSlot * total);
    fill_block(blocks[bi], bi);
  }
  for (unsigned char f : outside_) stats_.particles_outside_liquid += f;
  pending_ = true;
}

void DirectForcing::after_stream(Fluid &fluid)
{
  const long long npl = static_cast<long long>(parts_.size());
#pragma omp parallel for schedule(dynamic, 16)
  for (long long k = 0; k < npl; ++k) sum_loads(fluid, static_cast<std::size_t>(k));
  pending_ = false;
}

// The nodes of particle k on every block as row spans (geometry only: no field is read). Each row
// of a sphere is an interval of x: rx grows with x and rounding is monotone, so |r|^2 falls, then
// rises along the row; the span is found from the analytic chord and corrected by the exact test.
void DirectForcing::span_particle(const Fluid &fluid, std::size_t k)
{
  const std::vector<Block> &blocks = fluid.blocks();
  const std::size_t np = parts_.size();
  const SphereState &p = parts_[k];
  const double r2 = p.radius * p.radius;
  for (std::size_t bi = 0; bi < blocks.size(); ++bi) {
    const Block &b = blocks[bi];
    const Int3 e = b.extent(), o = b.offset();
    ParticleNodes &pn = nodes_[bi * np + k];
    pn.boxes.clear();
    pn.spans.clear();
    pn.nodes = 0;
    pn.cmin = static_cast<std::size_t>(-1);
    pn.cmax = 0;
    particles::for_each_image_box(b.domain(), o, e, 0, p.x, p.radius, [&](const double cen[3], const int lo[3], const int hi[3]) {
      ImageBox bx{{cen[0], cen[1], cen[2]}, {lo[0], lo[1], lo[2]}, {hi[0], hi[1], hi[2]}, pn.nodes, pn.spans.size()};
      const double c = cen[0] - o.x;
      const int xf = std::clamp(static_cast<int>(std::floor(c)), lo[0], hi[0]);
      const int xc = std::clamp(static_cast<int>(std::ceil(c)), lo[0], hi[0]);
      for (int z = lo[2]; z <= hi[2]; ++z)
        for (int y = lo[1]; y <= hi[1]; ++y) {
          const double ry = y + o.y - cen[1], rz = z + o.z - cen[2];
          const RowTest in{ry * ry, rz * rz, r2, cen[0], o.x};
          // the nearest x to the centre is inside if any is
          const int xm = in(xf) ? xf : in(xc) ? xc : lo[0] - 1;
          int xa = 0, xb = -1;
          if (xm >= lo[0]) {
            const double h = std::sqrt(std::max(0.0, r2 - ry * ry - rz * rz));
            xa = std::clamp(static_cast<int>(std::ceil(c - h)), lo[0], xm);
            while (xa > lo[0] && in(xa - 1)) --xa;
            while (!in(xa)) ++xa;
            xb = std::clamp(static_cast<int>(std::floor(c + h)), xm, hi[0]);
            while (xb < hi[0] && in(xb + 1)) ++xb;
            while (!in(xb)) --xb;
            pn.nodes += static_cast<std::size_t>(xb - xa + 1);
            pn.cmin = std::min(pn.cmin, b.index(xa, y, z));
            pn.cmax = std::max(pn.cmax, b.index(xb, y, z));
          }
          pn.spans.push_back(xa);
          pn.spans.push_back(xb);
        }
      pn.boxes.push_back(bx);
    });
  }
}

// split_[0 .. nt]: cell ranges [split_[t], split_[t + 1]) of nt threads holding about equal shares
// of the nodes of block bi (each particle's nodes counted at the middle of its cell range), not
// equal shares of the cells: the suspension fills the lower part of the lattice, and equal cell
// ranges left one of two threads ~3/4 of the work. Any split gives the same sums (each cell's
// contributions are added in particle order by the one thread that owns it).
void DirectForcing::split_cells(std::size_t bi, std::size_t n, std::size_t nt)
{
  const std::size_t np = parts_.size();
  mids_.clear();
  std::size_t total = 0;
  for (std::size_t k = 0; k < np; ++k) {
    const ParticleNodes &pn = nodes_[bi * np + k];
    if (pn.nodes == 0) continue;
    mids_.emplace_back(pn.cmin + (pn.cmax - pn.cmin) / 2, pn.nodes);
    total += pn.nodes;
  }
  std::sort(mids_.begin(), mids_.end());
  split_.assign(nt + 1, n);
  split_[0] = 0;
  std::size_t acc = 0, t = 1;
  for (const auto &[mid, nodes] : mids_) {
    acc += nodes;
    for (; t < nt && acc * nt >= t * total; ++t) split_[t] = mid + 1;
  }
}

// Slots of block bi: clear last call's, then fill this call's. The first particle (in index
// order) covering a cell claims it with its node's own slot (A = w, B = w u_p); later particles
// add their w and w u_p to that slot and are listed as shared nodes. Threads own disjoint ranges
// of cell indices and walk all particles in index order, so every cell receives its
// contributions in particle order whatever the number of threads; no atomics. Reads flags and
// fill after the moving solids were re-voxelised: the types the kernel will see.
void DirectForcing::fill_block(Block &b, std::size_t bi)
{
  const std::size_t n = b.ncells();
  const Int3 o = b.offset();
  std::int32_t *S = b.df_slot.data();
  double *P = b.df_pool.data();
  const std::size_t np = parts_.size();
  const std::size_t nold = old_.size() / std::max<std::size_t>(nblocks_, 1);
  const bool par = n > kOmpMinCells;
  const bool stream = reinterpret_cast<std::uintptr_t>(P) % 16 == 0;    // slots 16-byte aligned
  const std::size_t maxt = static_cast<std::size_t>(par ? omp_get_max_threads() : 1);
  if (shared_thread_.size() < maxt) shared_thread_.resize(maxt);
  if (outside_thread_.size() < maxt) outside_thread_.resize(maxt);
  long long nl = 0, ni = 0, ns = 0;
#pragma omp parallel if (par) reduction(+ : nl, ni, ns)
  {
    const std::size_t nt = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t t = static_cast<std::size_t>(omp_get_thread_num());
#pragma omp single
    split_cells(bi, n, nt);
    const std::size_t clo = split_[t], chi = split_[t + 1];
    auto mine = [&](const ParticleNodes &pn) { return pn.nodes != 0 && pn.cmax >= clo && pn.cmin < chi; };
    // Calls fn(box, y, z, c0, xa, xb, j0) for each non-empty row span: cells c0 .. c0 + xb - xa,
    // the first being node j0 (slot box.first + j0 - ...) of the particle.
    auto rows = [&](const ParticleNodes &pn, auto &&fn) {
      for (const ImageBox &bx : pn.boxes) {
        const int *sp = pn.spans.data() + bx.rows;
        std::size_t g = bx.first;
        for (int z = bx.lo[2]; z <= bx.hi[2]; ++z)
          for (int y = bx.lo[1]; y <= bx.hi[1]; ++y, sp += 2) {
            const int xa = sp[0], xb = sp[1];
            if (xb < xa) continue;
            fn(bx, y, z, b.index(xa, y, z), xa, xb, g, sp);
            g += static_cast<std::size_t>(xb - xa + 1);
          }
      }
    };
    for (std::size_t k = 0; k < nold; ++k) {
      const ParticleNodes &pn = old_[bi * nold + k];
      if (!mine(pn)) continue;
      rows(pn, [&](const ImageBox &, int, int, std::size_t c0, int xa, int xb, std::size_t, const int *) {
        const std::size_t lo = std::max(c0, clo), hi = std::min(c0 + static_cast<std::size_t>(xb - xa) + 1, chi);
        for (std::size_t c = lo; c < hi; ++c) S[c] = 0;
      });
    }
#pragma omp barrier
    std::vector<Shared> &sh = shared_thread_[t];
    sh.clear();
    std::vector<unsigned char> &out = outside_thread_[t];
    out.assign(np, 0);
    for (std::size_t k = 0; k < np; ++k) {
      const ParticleNodes &pn = nodes_[bi * np + k];
      if (!mine(pn)) continue;
      const SphereState &p = parts_[k];
      unsigned char outside = 0;
      rows(pn, [&](const ImageBox &bx, int y, int z, std::size_t c0, int xa, int xb, std::size_t g0, const int *sp) {
        if (c0 + static_cast<std::size_t>(xb - xa) < clo || c0 >= chi) return;
        // Rows are far apart in memory: ask for the flags and slots of the box's row kRowsAhead
        // rows on (a row is ~10 nodes, less work than one memory latency).
        {
          const int ny = bx.hi[1] - bx.lo[1] + 1;
          const int ra = (z - bx.lo[2]) * ny + (y - bx.lo[1]) + kRowsAhead;
          const int za = bx.lo[2] + ra / ny;
          const int *sa = sp + 2 * kRowsAhead;
          if (za <= bx.hi[2] && sa[0] <= sa[1]) {
            const std::size_t ca = b.index(sa[0], bx.lo[1] + ra % ny, za);
            __builtin_prefetch(b.flags.data() + ca);
            __builtin_prefetch(S + ca, 1);
          }
        }
        const double ry = y + o.y - bx.cen[1], rz = z + o.z - bx.cen[2];
        // u_p = v + omega x r with omega x r = (om1 rz - om2 ry, om2 rx - om0 rz, om0 ry - om1 rx):
        // the row-constant parts once per row (the same operations as Eigen's cross()).
        const double u0 = p.v[0] + (p.omega[1] * rz - p.omega[2] * ry), om0rz = p.omega[0] * rz,
                     om0ry = p.omega[0] * ry;
        // This thread's part of the row: cells clo <= c0 + (x - xa) < chi.
        const int xlo = c0 >= clo ? xa : xa + static_cast<int>(clo - c0);
        const int xhi = c0 + static_cast<std::size_t>(xb - xa) < chi ? xb : xa + static_cast<int>(chi - 1 - c0);
        for (int x = xlo; x <= xhi; ++x) {
          const std::size_t c = c0 + static_cast<std::size_t>(x - xa);
          double *q = P + Block::kDfSlot * (g0 + static_cast<std::size_t>(x - xa));
          const std::uint8_t ty = b.type(c);
          if (ty == kLiquid) {
            ++nl;
          } else if (ty == kInterface) {
            ++ni;
            outside = 1;
          } else {
            ++ns;
            outside = 1;
            continue;    // no fluid to push: no weight, no slot
          }
          // A node of weight 0 (an interface cell with fill <= 0) adds exactly +-0 to every sum
          // (A, B, the loads and the immersion, none of which can be -0): no slot either.
          const double w = node_weight(b, c, ty);
          if (!(w > 0.0)) continue;
          const double rx = x + o.x - bx.cen[0];
          const double u[3] = {u0, p.v[1] + (p.omega[2] * rx - om0rz), p.v[2] + (om0ry - p.omega[1] * rx)};    // u_p at the node
          const std::int32_t s = S[c];
          if (s == 0) {
            const std::size_t g = g0 + static_cast<std::size_t>(x - xa);
            S[c] = static_cast<std::int32_t>(g + 1);
            // A = 0.0 + w, B = 0.0 + w u_p (the same additions as onto a cleared cell), until the
            // kernel overwrites them with the moments. In streaming stores: the pool (45 MB on the
            // N = 2000 job) is far beyond the caches, a particle's slots are consecutive (whole
            // lines), and a plain store would first read each line from memory.
            const double q0 = 0.0 + w, q1 = 0.0 + w * u[0], q2 = 0.0 + w * u[1], q3 = 0.0 + w * u[2];
            if (stream) {
              _mm_stream_pd(q, _mm_set_pd(q1, q0));
              _mm_stream_pd(q + 2, _mm_set_pd(q3, q2));
            } else {
              q[0] = q0;
              q[1] = q1;
              q[2] = q2;
              q[3] = q3;
            }
          } else {
            const std::size_t ps = static_cast<std::size_t>(s) - 1;
            double *qp = P + Block::kDfSlot * ps;
            // The claiming node becomes a shared node too, with its weight, which is the cell's
            // as this node's (listed again by every later sharer: duplicates go after the sort).
            sh.push_back(Shared{ps, w, ps});
            sh.push_back(Shared{g0 + static_cast<std::size_t>(x - xa), w, ps});
            qp[0] += w;
            for (int d = 0; d < 3; ++d) qp[1 + d] += w * u[d];
          }
        }
      });
      out[k] = outside;
    }
    _mm_sfence();    // the streamed slots are seen by every thread after the region
  }
  stats_.nodes_liquid += nl;
  stats_.nodes_interface += ni;
  stats_.nodes_skipped += ns;
  std::vector<Shared> &shb = shared_[bi];
  shb.clear();
  for (std::size_t t = 0; t < maxt; ++t) {
    shb.insert(shb.end(), shared_thread_[t].begin(), shared_thread_[t].end());
    shared_thread_[t].clear();
    if (!outside_thread_[t].empty())
      for (std::size_t k = 0; k < np; ++k) outside_[k] |= outside_thread_[t][k];
    outside_thread_[t].clear();
  }
  std::sort(shb.begin(), shb.end(), [](const Shared &x, const Shared &y) { return x.node < y.node; });
  shb.erase(std::unique(shb.begin(), shb.end(), [](const Shared &x, const Shared &y) { return x.node == y.node; }),
            shb.end());
}

// Force and torque on particle k from the moments the kernel stored in the slots of its nodes:
// each node gives w rho (u_f - u_p), summed in visiting order (block, image, z, y, x); the
// interior loads and the immersion sums in the same order, in the same walk. Every sum adds the
// same terms in the same order as the vector formulas of the header (each term computed by the
// same operations, the row-constant ones once per row), so the bits do not depend on how the
// loop is arranged (one walk, not one per group of sums: 25 % less time). Not Eigen: its 2-wide
// packets over 3-vectors stored and reloaded overlapping halves on the stack (a store-forwarding
// stall per node); our own pairs of lanes (V2) hold two sums each.
void DirectForcing::sum_loads(const Fluid &fluid, std::size_t k)
{
  if (prev_.empty())
    sum_loads_impl<false>(fluid, k);
  else
    sum_loads_impl<true>(fluid, k);
}

template <bool Interior>
void DirectForcing::sum_loads_impl(const Fluid &fluid, std::size_t k)
{
  const std::vector<Block> &blocks = fluid.blocks();
  const std::size_t np = parts_.size();
  const SphereState &p = parts_[k];
  const double v[3] = {p.v[0], p.v[1], p.v[2]}, om[3] = {p.omega[0], p.omega[1], p.omega[2]};
  double dv[3] = {0, 0, 0}, dw[3] = {0, 0, 0};
  if (Interior)
    for (int d = 0; d < 3; ++d) {
      dv[d] = p.v[d] - prev_[k].v[d];
      dw[d] = p.omega[d] - prev_[k].omega[d];
    }
  // The sums in pairs of lanes (two per SSE2 register: 15 registers of sums instead of 29, which
  // spilled to the stack), each lane the same scalar sum (x - y as x + (-y), which is exact):
  //   loads     f = w rho (u_f - (v + omega x r)): force, torque r x f, S -= r f^T;
  //   interior  fi = w rho (dv + dw x r): force, torque r x fi;
  //   immersion every node 1 and r, a forced one w and w r.
  const V2 zero = {0.0, 0.0};
  V2 a0 = zero;     // fs0, fi0
  V2 fs = zero;     // fs1, fs2
  V2 sc0 = zero;    // ss10, ss20
  V2 s0 = zero, s1 = zero, s2 = zero;    // ss[i][1], ss[i][2]
  V2 t12 = zero, tt0 = zero;             // ts1, ts2; ts0, ti0
  V2 fis = zero, ti12 = zero;            // fi1, fi2; ti1, ti2
  V2 n0 = zero, nyz = zero, w0 = zero, wyz = zero;    // nr0, nn; nr1, nr2; nwr0, nw; nwr1, nwr2
  double ss00 = 0.0;
  const V2 v12 = {v[1], v[2]}, om21 = {om[2], om[1]}, dv12 = {dv[1], dv[2]}, dw21 = {dw[2], dw[1]};
  for (std::size_t bi = 0; bi < blocks.size(); ++bi) {
    const Block &b = blocks[bi];
    const Int3 o = b.offset();
    const double *P = b.df_pool.data();
    const ParticleNodes &pn = nodes_[bi * np + k];
    if (pn.nodes == 0) continue;
    const std::vector<Shared> &shb = shared_[bi];
    auto sh = std::lower_bound(shb.begin(), shb.end(), pn.boxes.front().first,
                               [](const Shared &x, std::size_t g) { return x.node < g; });
    for (const ImageBox &bx : pn.boxes) {
      const int *sp = pn.spans.data() + bx.rows;
      std::size_t g = bx.first;
      for (int z = bx.lo[2]; z <= bx.hi[2]; ++z)
        for (int y = bx.lo[1]; y <= bx.hi[1]; ++y, sp += 2) {
          if (sp[1] < sp[0]) continue;
          const double ry = y + o.y - bx.cen[1], rz = z + o.z - bx.cen[2];
          // Row constants of omega x r = (om1 rz - om2 ry, om2 rx - om0 rz, om0 ry - om1 rx)
          // and of dw x r.
          const double vc0 = v[0] + (om[1] * rz - om[2] * ry), dc0 = dv[0] + (dw[1] * rz - dw[2] * ry);
          const V2 kom = {om[0] * rz, om[0] * ry}, kdw = {dw[0] * rz, dw[0] * ry};
          const V2 yz = {ry, rz}, ryy = {ry, ry}, rzz = {rz, rz};
          const std::size_t c0 = b.index(sp[0], y, z);
          for (int x = sp[0]; x <= sp[1]; ++x, ++g) {
            const double rx = x + o.x - bx.cen[0];
            double w;
            std::size_t ms = g;
            if (sh != shb.end() && sh->node == g) {
              w = sh->w;
              ms = sh->slot;
              ++sh;
            } else {
              // the node's own weight (its slot's A before the kernel), 0 where not forced
              const std::size_t c = c0 + static_cast<std::size_t>(x - sp[0]);
              w = node_weight(b, c, b.type(c));
            }
            const V2 x1 = {rx, 1.0};
            n0 += x1;
            nyz += yz;
            if (w == 0.0) continue;    // not forced: no weight (gas, solid) or weight 0
            const V2 ww = {w, w};
            w0 += ww * x1;
            wyz += ww * yz;
            const double *mc = P + Block::kDfSlot * ms;    // rho, u_f (over A, B)
            const double wr = w * mc[0];
            const V2 wr2 = {wr, wr}, rxx = {rx, rx};
            // (omega x r)_y,z = (om2 rx - om0 rz, om0 ry - om1 rx)
            const V2 pr = om21 * rxx;
            const V2 c12 = __builtin_shufflevector(pr, kom, 0, 3) - __builtin_shufflevector(kom, pr, 0, 3);
            const V2 u12 = {mc[2], mc[3]};
            const double f0 = wr * (mc[1] - vc0);
            const V2 f12 = wr2 * (u12 - (v12 + c12)), ff0 = {f0, f0};
            fs += f12;
            ss00 -= rx * f0;
            const V2 pyz0 = yz * ff0, px = rxx * f12;
            sc0 -= pyz0;
            s0 -= px;
            s1 -= ryy * f12;
            s2 -= rzz * f12;
            // torque_y,z += (rz f0 - rx f2, rx f1 - ry f0)
            t12 += __builtin_shufflevector(pyz0, px, 1, 2) - __builtin_shufflevector(px, pyz0, 1, 2);
            V2 fi12 = zero;
            double fi0 = 0.0;
            if (Interior) {
              const V2 pd = dw21 * rxx;
              const V2 ci12 = __builtin_shufflevector(pd, kdw, 0, 3) - __builtin_shufflevector(kdw, pd, 0, 3);
              fi0 = wr * dc0;
              fi12 = wr2 * (dv12 + ci12);
              fis += fi12;
              const V2 fff0 = {fi0, fi0};
              const V2 qyz0 = yz * fff0, qx = rxx * fi12;
              ti12 += __builtin_shufflevector(qyz0, qx, 1, 2) - __builtin_shufflevector(qx, qyz0, 1, 2);
            }
            const V2 f0i0 = {f0, fi0};
            a0 += f0i0;
            // (ts0, ti0) += ry (f2, fi2) - rz (f1, fi1)
            tt0 += ryy * __builtin_shufflevector(f12, fi12, 1, 3) - rzz * __builtin_shufflevector(f12, fi12, 0, 2);
          }
        }
    }
  }
  SphereLoad &load = loads_[k], &inner = interior_[k];
  SphereStresslet &st = stresslets_[k];
  SphereImmersion &im = immersion_[k];
  load.force = Eigen::Vector3d(a0[0], fs[0], fs[1]);
  load.torque = Eigen::Vector3d(tt0[0], t12[0], t12[1]);
  st.s << ss00, s0[0], s0[1], sc0[0], s1[0], s1[1], sc0[1], s2[0], s2[1];
  inner.force = Interior ? Eigen::Vector3d(a0[1], fis[0], fis[1]) : Eigen::Vector3d::Zero();
  inner.torque = Interior ? Eigen::Vector3d(tt0[1], ti12[0], ti12[1]) : Eigen::Vector3d::Zero();
  im.nodes = n0[1];
  im.weight = w0[1];
  im.r = Eigen::Vector3d(n0[0], nyz[0], nyz[1]);
  im.weighted_r = Eigen::Vector3d(w0[0], wyz[0], wyz[1]);
}

}    // namespace lbfs
