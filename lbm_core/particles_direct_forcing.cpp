#include "particles_direct_forcing.h"

#include "particles_geometry.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace lbfs {

using namespace d3q19;
using particles::cross;

DirectForcing::DirectForcing(Fluid &fluid, DirectForcingOptions options) : opt_(options)
{
  fluid.enable_node_force();
  nblocks_ = fluid.blocks().size();
}

void DirectForcing::set_particles(const SphereState *p, std::size_t n)
{
  for (std::size_t k = 0; k < n; ++k) {
    bool ok = std::isfinite(p[k].radius) && p[k].radius > 0.0;
    for (int d = 0; d < 3; ++d)
      ok = ok && std::isfinite(p[k].x[d]) && std::isfinite(p[k].v[d]) && std::isfinite(p[k].omega[d]);
    if (!ok)
      throw Error("lbfs::DirectForcing::set_particles: particle " + std::to_string(k) +
                  " has a non-finite state or radius <= 0");
  }
  parts_.assign(p, p + n);
  loads_.assign(n, SphereLoad{});
  outside_.assign(n, 0);
}

void DirectForcing::before_stream(Fluid &fluid)
{
  std::vector<Block> &blocks = fluid.blocks();
  const std::size_t np = parts_.size();
  stats_ = DirectForcingStats{};
  // This call's lists become last call's; the new lists reuse the capacity of older ones.
  lists_.swap(old_);
  std::swap(old_n_, last_n_);
  last_n_ = np;
  lists_.resize(nblocks_ * np);

  long long nl = 0, ni = 0, ns = 0;
  const long long npl = static_cast<long long>(np);
#pragma omp parallel for schedule(dynamic, 8) reduction(+ : nl, ni, ns)
  for (long long k = 0; k < npl; ++k) {
    DirectForcingStats st;
    gather_particle(fluid, static_cast<std::size_t>(k), st);
    nl += st.nodes_liquid;
    ni += st.nodes_interface;
    ns += st.nodes_skipped;
  }
  stats_.nodes_liquid = nl;
  stats_.nodes_interface = ni;
  stats_.nodes_skipped = ns;
  // Scatter the reaction (after every node was gathered: the gather reads no node force, but the
  // order keeps this stage free of read/write overlaps).
  for (std::size_t bi = 0; bi < blocks.size(); ++bi) scatter_block(blocks[bi], bi);
  for (unsigned char f : outside_) stats_.particles_outside_liquid += f;
}

// Nodes of particle k on every block: entries (this call's lists_), load and outside flag. Only
// touches data of particle k, so particles run in parallel; the sums run in the fixed order
// block, image, z, y, x, and per node over the directions 0..18.
void DirectForcing::gather_particle(Fluid &fluid, std::size_t k, DirectForcingStats &st)
{
  std::vector<Block> &blocks = fluid.blocks();
  const FluidParams &fp = fluid.params();
  const double g[3] = {fp.rho0 * fp.gravity[0], fp.rho0 * fp.gravity[1], fp.rho0 * fp.gravity[2]};
  const double rho_gas = fp.rho_gas;
  const std::size_t np = parts_.size();
  const SphereState &p = parts_[k];
  const double r2 = p.radius * p.radius;
  SphereLoad &load = loads_[k];
  load = SphereLoad{};
  unsigned char outside = 0;
  constexpr int kChunk = 32;
  for (std::size_t bi = 0; bi < blocks.size(); ++bi) {
    const Block &b = blocks[bi];
    const std::size_t n = b.ncells();
    const double *a = b.pdf();
    const Int3 e = b.extent(), o = b.offset();
    NodeList &list = lists_[bi * np + k];
    list.e.clear();
    list.cmin = static_cast<std::size_t>(-1);
    list.cmax = 0;
    particles::for_each_image_box(b.domain(), o, e, 0, p.x, p.radius, [&](const double cen[3], const int lo[3], const int hi[3]) {
      for (int z = lo[2]; z <= hi[2]; ++z)
        for (int y = lo[1]; y <= hi[1]; ++y) {
          const double ry = y + o.y - cen[1], rz = z + o.z - cen[2];
          auto inside = [&](int x) {
            const double rx = x + o.x - cen[0];
            return rx * rx + ry * ry + rz * rz < r2;    // same expression as the voxelisation
          };
          int xa = lo[0], xb = hi[0];
          while (xa <= xb && !inside(xa)) ++xa;
          while (xb >= xa && !inside(xb)) --xb;
          if (xa > xb) continue;
          // The PDFs were last written by the kernel's streaming stores (not in cache) and a
          // row of a small sphere is too short for the hardware prefetcher: fetch the next
          // row's 19 source rows while this one is summed.
          {
            const int yn = y < hi[1] ? y + 1 : lo[1], zn = y < hi[1] ? z : z + 1;
            if (zn <= hi[2]) {
              const std::size_t cn = b.index(xa, yn, zn);
              for (int i = 0; i < kQ; ++i) {
                const double *pr = a + i * n + (cn - b.neighbour_offset(i));
                __builtin_prefetch(pr);
                __builtin_prefetch(pr + (xb - xa));
              }
            }
          }
          for (int x0 = xa; x0 <= xb; x0 += kChunk) {
            const int len = std::min(kChunk, xb - x0 + 1);
            const std::size_t c0 = b.index(x0, y, z);
            // Pre-collision moments of the coming step: pull the post-collision PDFs as
            // stream_collide will: links from gas reconstructed exactly as the kernel does
            // (f_i^eq + f_ib^eq at rho_G and the cell's post-collision velocity, minus the
            // outgoing PDF), links from solids approximated by bounce-back. A bounce-back
            // guess for the gas links of an interface node mispredicts u_f, so the forcing is
            // not dead-beat there and a node at a trapped gas pocket grew unstable.
            double rho[kChunk], jx[kChunk], jy[kChunk], jz[kChunk];
            // Fast path: every source cell of the chunk (its 3 x 3 neighbour rows, one cell
            // beyond each end) is fluid, so each node is a plain sum of 19 pulled PDFs. Summed
            // direction by direction over the chunk (vectorised), each node in the order 0..18
            // as below (terms with c = 0 dropped: adding 0 * v is exact), so bitwise the same.
            bool all_fluid = true;
            for (int dz = -1; dz <= 1 && all_fluid; ++dz)
              for (int dy = -1; dy <= 1; ++dy) {
                const std::uint16_t *fr = b.flags.data() + b.index(x0 - 1, y + dy, z + dz);
                unsigned bad = 0;
                for (int q = 0; q < len + 2; ++q) bad |= static_cast<unsigned>((fr[q] & 0xFF) - kLiquid) > 1u;
                if (bad) {
                  all_fluid = false;
                  break;
                }
              }
            if (all_fluid) {
              for (int q = 0; q < len; ++q) rho[q] = jx[q] = jy[q] = jz[q] = 0.0;
#pragma GCC unroll 19
              for (int i = 0; i < kQ; ++i) {
                const double *src = a + i * n + (c0 - b.neighbour_offset(i));
                for (int q = 0; q < len; ++q) rho[q] += src[q];
                if (kCx[i]) for (int q = 0; q < len; ++q) jx[q] += kCx[i] > 0 ? src[q] : -src[q];
                if (kCy[i]) for (int q = 0; q < len; ++q) jy[q] += kCy[i] > 0 ? src[q] : -src[q];
                if (kCz[i]) for (int q = 0; q < len; ++q) jz[q] += kCz[i] > 0 ? src[q] : -src[q];
              }
            }
            for (int q = 0; q < len && !all_fluid; ++q) {
              const std::size_t c = c0 + q;
              double sr = 0.0, sx = 0.0, sy = 0.0, sz = 0.0;
              bool have_old = false;
              double uo[3] = {0.0, 0.0, 0.0};
              for (int i = 0; i < kQ; ++i) {
                const std::size_t src = c - b.neighbour_offset(i);
                const std::uint8_t ts = b.type(src);
                const int io = opposite(i);
                double v;
                if (is_fluid(ts)) {
                  v = a[i * n + src];
                } else if (ts == kGas) {
                  if (!have_old) {    // same operands and order as the kernel's old_state()
                    double r0 = 0.0, j0[3] = {0.0, 0.0, 0.0};
                    for (int m = 0; m < kQ; ++m) {
                      const double fm = a[m * n + c];
                      r0 += fm;
                      j0[0] += kCx[m] * fm;
                      j0[1] += kCy[m] * fm;
                      j0[2] += kCz[m] * fm;
                    }
                    for (int d = 0; d < 3; ++d) uo[d] = r0 > 0.0 ? j0[d] / r0 : 0.0;
                    have_old = true;
                  }
                  v = feq(i, rho_gas, uo[0], uo[1], uo[2]) + feq(io, rho_gas, uo[0], uo[1], uo[2]) -
                      a[io * n + c];
                } else {
                  v = a[io * n + c];
                }
                sr += v;
                sx += kCx[i] * v;
                sy += kCy[i] * v;
                sz += kCz[i] * v;
              }
              rho[q] = sr;
              jx[q] = sx;
              jy[q] = sy;
              jz[q] = sz;
            }
            for (int q = 0; q < len; ++q) {
              const int x = x0 + q;
              if (!inside(x)) continue;
              const std::size_t c = c0 + q;
              const std::uint8_t t = b.type(c);
              double w = 1.0;
              if (t == kLiquid) {
                ++st.nodes_liquid;
              } else if (t == kInterface) {
                w = opt_.weight_interface_by_fill ? std::clamp(b.fill[c], 0.0, 1.0) : 1.0;
                ++st.nodes_interface;
                outside = 1;
              } else {
                ++st.nodes_skipped;
                outside = 1;
                continue;
              }
              const double r[3] = {x + o.x - cen[0], ry, rz};
              const double j[3] = {jx[q], jy[q], jz[q]};
              const double wg = t == kInterface ? std::clamp(b.fill[c], 0.0, 1.0) : 1.0;
              double wr[3];
              cross(p.omega, r, wr);
              Entry en{c, {0, 0, 0}};
              for (int d = 0; d < 3; ++d) {
                const double uf = (j[d] + 0.5 * g[d] * wg) / rho[q];    // u of the collision, no DF
                en.f[d] = w * rho[q] * (uf - p.v[d] - wr[d]);
                load.force[d] += en.f[d];
              }
              double tq[3];
              cross(r, en.f, tq);
              for (int d = 0; d < 3; ++d) load.torque[d] += tq[d];
              list.e.push_back(en);
              list.cmin = std::min(list.cmin, c);
              list.cmax = std::max(list.cmax, c);
            }
          }
        }
    });
  }
  outside_[k] = outside;
}

// node_force of block bi: remove last call's contribution (owns_node_force), add this call's.
// Threads own disjoint ranges of cell indices and walk all particles in index order, so every
// cell receives its contributions in particle order whatever the number of threads.
void DirectForcing::scatter_block(Block &b, std::size_t bi)
{
  const std::size_t n = b.ncells();
  double *nf = b.node_force.data();
  const std::size_t np = parts_.size();
#pragma omp parallel
  {
    const std::size_t nt = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t t = static_cast<std::size_t>(omp_get_thread_num());
    const std::size_t clo = n / nt * t + std::min(t, n % nt);
    const std::size_t chi = clo + n / nt + (t < n % nt ? 1 : 0);
    auto visit = [&](const NodeList &l, auto &&op) {
      if (l.e.empty() || l.cmax < clo || l.cmin >= chi) return;
      if (l.cmin >= clo && l.cmax < chi) {
        for (const Entry &en : l.e) op(en);
      } else {
        for (const Entry &en : l.e)
          if (en.cell >= clo && en.cell < chi) op(en);
      }
    };
    if (opt_.owns_node_force && old_n_ > 0)
      for (std::size_t k = 0; k < old_n_; ++k)
        visit(old_[bi * old_n_ + k], [&](const Entry &en) {
          for (int d = 0; d < 3; ++d) nf[d * n + en.cell] = 0.0;
        });
    for (std::size_t k = 0; k < np; ++k)
      visit(lists_[bi * np + k], [&](const Entry &en) {
        for (int d = 0; d < 3; ++d) nf[d * n + en.cell] -= en.f[d];
      });
  }
}

}    // namespace lbfs
