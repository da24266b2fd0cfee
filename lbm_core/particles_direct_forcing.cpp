#include "particles_direct_forcing.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace lbfs {

using namespace d3q19;
using particles::cross;

DirectForcing::DirectForcing(Fluid &fluid, DirectForcingOptions options) : opt_(options)
{
  fluid.enable_node_force();
  entries_.resize(fluid.blocks().size());
  written_.resize(fluid.blocks().size());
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
  const FluidParams &fp = fluid.params();
  const double g[3] = {fp.rho0 * fp.gravity[0], fp.rho0 * fp.gravity[1], fp.rho0 * fp.gravity[2]};
  stats_ = DirectForcingStats{};
  for (SphereLoad &l : loads_) l = SphereLoad{};
  std::fill(outside_.begin(), outside_.end(), 0);

  for (std::size_t bi = 0; bi < blocks.size(); ++bi) {
    Block &b = blocks[bi];
    const std::size_t n = b.ncells();
    const double *a = b.pdf();
    const DomainSpec &dom = b.domain();
    const Int3 e = b.extent(), o = b.offset();
    std::vector<Entry> &ent = entries_[bi];
    ent.clear();
    for (std::size_t k = 0; k < parts_.size(); ++k) {
      const SphereState &p = parts_[k];
      const double r2 = p.radius * p.radius;
      SphereLoad &load = loads_[k];
      int img0[3], nimg[3];
      for (int d = 0; d < 3; ++d) {
        img0[d] = dom.periodic(d) ? -1 : 0;
        nimg[d] = dom.periodic(d) ? 3 : 1;
      }
      for (int iz = 0; iz < nimg[2]; ++iz)
        for (int iy = 0; iy < nimg[1]; ++iy)
          for (int ix = 0; ix < nimg[0]; ++ix) {
            const int im[3] = {img0[0] + ix, img0[1] + iy, img0[2] + iz};
            double cen[3];
            int lo[3], hi[3];
            bool empty = false;
            for (int d = 0; d < 3; ++d) {
              cen[d] = p.x[d] + im[d] * dom.size[d];
              lo[d] = std::max(0, static_cast<int>(std::ceil(cen[d] - o[d] - p.radius)));
              hi[d] = std::min(e[d] - 1, static_cast<int>(std::floor(cen[d] - o[d] + p.radius)));
              empty = empty || lo[d] > hi[d];
            }
            if (empty) continue;
            for (int z = lo[2]; z <= hi[2]; ++z)
              for (int y = lo[1]; y <= hi[1]; ++y)
                for (int x = lo[0]; x <= hi[0]; ++x) {
                  const double r[3] = {x + o.x - cen[0], y + o.y - cen[1], z + o.z - cen[2]};
                  if (r[0] * r[0] + r[1] * r[1] + r[2] * r[2] >= r2) continue;
                  const std::size_t c = b.index(x, y, z);
                  const std::uint8_t t = b.type(c);
                  double w = 1.0;
                  if (t == kLiquid) {
                    ++stats_.nodes_liquid;
                  } else if (t == kInterface) {
                    w = opt_.weight_interface_by_fill ? std::clamp(b.fill[c], 0.0, 1.0) : 1.0;
                    ++stats_.nodes_interface;
                    outside_[k] = 1;
                  } else {
                    ++stats_.nodes_skipped;
                    outside_[k] = 1;
                    continue;
                  }
                  // Pre-collision state of the coming step: pull the post-collision PDFs as
                  // stream_collide will (links from solids and gas approximated by bounce-back).
                  double rho = 0.0, j[3] = {0, 0, 0};
                  for (int i = 0; i < kQ; ++i) {
                    const std::size_t src = c - b.neighbour_offset(i);
                    const double v = is_fluid(b.type(src)) ? a[i * n + src] : a[opposite(i) * n + c];
                    rho += v;
                    j[0] += kCx[i] * v;
                    j[1] += kCy[i] * v;
                    j[2] += kCz[i] * v;
                  }
                  const double wg = t == kInterface ? std::clamp(b.fill[c], 0.0, 1.0) : 1.0;
                  double wr[3];
                  cross(p.omega, r, wr);
                  Entry en{c, {0, 0, 0}};
                  for (int d = 0; d < 3; ++d) {
                    const double uf = (j[d] + 0.5 * g[d] * wg) / rho;    // u of the collision, no DF
                    en.f[d] = w * rho * (uf - p.v[d] - wr[d]);
                    load.force[d] += en.f[d];
                  }
                  double tq[3];
                  cross(r, en.f, tq);
                  for (int d = 0; d < 3; ++d) load.torque[d] += tq[d];
                  ent.push_back(en);
                }
          }
    }
  }
  // Scatter the reaction only after every node read the old node force.
  for (std::size_t bi = 0; bi < blocks.size(); ++bi) {
    Block &b = blocks[bi];
    const std::size_t n = b.ncells();
    if (opt_.owns_node_force) {
      for (std::size_t c : written_[bi])
        for (int d = 0; d < 3; ++d) b.node_force[d * n + c] = 0.0;
      written_[bi].clear();
    }
    for (const Entry &en : entries_[bi]) {
      for (int d = 0; d < 3; ++d) b.node_force[d * n + en.cell] -= en.f[d];
      if (opt_.owns_node_force) written_[bi].push_back(en.cell);
    }
  }
  for (unsigned char f : outside_) stats_.particles_outside_liquid += f;
}

}    // namespace lbfs
