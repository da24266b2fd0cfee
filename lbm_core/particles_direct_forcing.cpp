#include "particles_direct_forcing.h"

#include "particles_geometry.h"

#include <Eigen/Geometry>    // cross()

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace lbfs {

// Node lists run along rows of a sphere, a new row every ~10 entries, each somewhere else in
// memory: fetch the data of the entry this far ahead (the loops are latency bound otherwise).
constexpr std::size_t kAhead = 16;

DirectForcing::DirectForcing(Fluid &fluid, DirectForcingOptions options) : opt_(options)
{
  fluid.enable_direct_forcing();
  nblocks_ = fluid.blocks().size();
  for (const Block &b : fluid.blocks())
    if (b.ncells() > 0xFFFFFFFFu)
      throw Error("lbfs::DirectForcing: a block of " + std::to_string(b.ncells()) +
                  " cells (ghosts included); at most 2^32 - 1 are supported (split the lattice over more blocks)");
  claims_.resize(nblocks_);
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
  lists_.resize(nblocks_ * np);

  long long nl = 0, ni = 0, ns = 0;
  const long long npl = static_cast<long long>(np);
#pragma omp parallel for schedule(dynamic, 8) reduction(+ : nl, ni, ns)
  for (long long k = 0; k < npl; ++k) {
    DirectForcingStats st;
    list_particle(fluid, static_cast<std::size_t>(k), st);
    nl += st.nodes_liquid;
    ni += st.nodes_interface;
    ns += st.nodes_skipped;
  }
  stats_.nodes_liquid = nl;
  stats_.nodes_interface = ni;
  stats_.nodes_skipped = ns;
  // Every node gets a slot of its own (the pool is sized by nodes, not by distinct cells: a few
  // slots of overlapping particles stay unused), in particle order per block.
  first_.resize(nblocks_ * np);
  for (std::size_t bi = 0; bi < blocks.size(); ++bi) {
    std::size_t total = 0;
    for (std::size_t k = 0; k < np; ++k) {
      first_[bi * np + k] = total;
      total += lists_[bi * np + k].e.size();
    }
    if (total >= 0x7FFFFFFFu)
      throw Error("lbfs::DirectForcing: " + std::to_string(total) +
                  " particle nodes on one block; at most 2^31 - 2 are supported (split the lattice over more blocks)");
    blocks[bi].df_pool.resize(8 * total);
    scatter_block(blocks[bi], bi);
  }
  for (unsigned char f : outside_) stats_.particles_outside_liquid += f;
  pending_ = true;
}

void DirectForcing::after_stream(Fluid &fluid)
{
  const long long npl = static_cast<long long>(parts_.size());
#pragma omp parallel for schedule(dynamic, 8)
  for (long long k = 0; k < npl; ++k) sum_loads(fluid, static_cast<std::size_t>(k));
  pending_ = false;
}

// Nodes of particle k on every block (this call's lists_) and its outside flag. Only touches
// data of particle k, so particles run in parallel. Reads flags and fill, after the moving
// solids were re-voxelised: the types the kernel will see.
void DirectForcing::list_particle(Fluid &fluid, std::size_t k, DirectForcingStats &st)
{
  std::vector<Block> &blocks = fluid.blocks();
  const std::size_t np = parts_.size();
  const SphereState &p = parts_[k];
  const double r2 = p.radius * p.radius;
  unsigned char outside = 0;
  SphereImmersion im;
  for (std::size_t bi = 0; bi < blocks.size(); ++bi) {
    const Block &b = blocks[bi];
    const Int3 e = b.extent(), o = b.offset();
    NodeList &list = lists_[bi * np + k];
    list.e.clear();
    list.cmin = static_cast<std::size_t>(-1);
    list.cmax = 0;
    particles::for_each_image_box(b.domain(), o, e, 0, p.x, p.radius, [&](const double cen[3], const int lo[3], const int hi[3]) {
      for (int z = lo[2]; z <= hi[2]; ++z)
        for (int y = lo[1]; y <= hi[1]; ++y) {
          // Rows are far apart in memory: ask for the flags (and fill) of the row two ahead.
          {
            const int y2 = y + 2 <= hi[1] ? y + 2 : lo[1] + (y + 2 - hi[1] - 1);
            const int z2 = y + 2 <= hi[1] ? z : z + 1;
            if (z2 <= hi[2]) {
              const std::size_t c2 = b.index(lo[0], y2, z2);
              __builtin_prefetch(b.flags.data() + c2);
              __builtin_prefetch(b.flags.data() + c2 + (hi[0] - lo[0]));
            }
          }
          const double ry = y + o.y - cen[1], rz = z + o.z - cen[2];
          for (int x = lo[0]; x <= hi[0]; ++x) {
            const double rx = x + o.x - cen[0];
            if (!(rx * rx + ry * ry + rz * rz < r2)) continue;    // same expression as the voxelisation
            const std::size_t c = b.index(x, y, z);
            const std::uint8_t t = b.type(c);
            im.nodes += 1.0;
            im.r[0] += rx;
            im.r[1] += ry;
            im.r[2] += rz;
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
            im.weight += w;
            im.weighted_r[0] += w * rx;
            im.weighted_r[1] += w * ry;
            im.weighted_r[2] += w * rz;
            // A node of weight 0 (an interface cell with fill <= 0) adds exactly +-0 to every
            // sum (A, B and the loads, none of which can be -0): it gets no slot.
            if (!(w > 0.0)) continue;
            list.e.push_back(Entry{static_cast<std::uint32_t>(c), 0, w, {rx, ry, rz}});
            list.cmin = std::min(list.cmin, c);
            list.cmax = std::max(list.cmax, c);
          }
        }
    });
  }
  outside_[k] = outside;
  immersion_[k] = im;
}

// Slots of block bi: clear last call's, then give each node of this call its pool slot. The
// first particle (in index order) covering a cell claims it with its own slot, A = w, B = w u_p;
// later particles add their w and w u_p to that slot. Threads own disjoint ranges of cell indices
// and walk all particles in index order, so every cell receives its contributions in particle
// order whatever the number of threads; no atomics.
void DirectForcing::scatter_block(Block &b, std::size_t bi)
{
  const std::size_t n = b.ncells();
  std::int32_t *S = b.df_slot.data();
  double *P = b.df_pool.data();
  const std::size_t np = parts_.size();
  std::vector<std::vector<std::uint32_t>> &claims = claims_[bi];
  const bool par = n > kOmpMinCells;
  if (claims.size() < static_cast<std::size_t>(par ? omp_get_max_threads() : 1))
    claims.resize(static_cast<std::size_t>(par ? omp_get_max_threads() : 1));
  const long long nclaims = static_cast<long long>(claims.size());
#pragma omp parallel if (par)
  {
#pragma omp for schedule(static)
    for (long long t = 0; t < nclaims; ++t) {
      std::vector<std::uint32_t> &cl = claims[static_cast<std::size_t>(t)];
      const std::size_t m = cl.size();
      for (std::size_t j = 0; j < m; ++j) {
        if (j + kAhead < m) __builtin_prefetch(S + cl[j + kAhead], 1);
        S[cl[j]] = 0;
      }
      cl.clear();
    }    // implicit barrier: all of last call's slots are cleared
    const std::size_t nt = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t t = static_cast<std::size_t>(omp_get_thread_num());
    const std::size_t clo = n / nt * t + std::min(t, n % nt);
    const std::size_t chi = clo + n / nt + (t < n % nt ? 1 : 0);
    std::vector<std::uint32_t> &mine = claims[t];
    for (std::size_t k = 0; k < np; ++k) {
      NodeList &l = lists_[bi * np + k];
      if (l.e.empty() || l.cmax < clo || l.cmin >= chi) continue;
      const SphereState &p = parts_[k];
      const std::size_t g0 = first_[bi * np + k];
      const bool whole = l.cmin >= clo && l.cmax < chi;
      const std::size_t m = l.e.size();
      for (std::size_t j = 0; j < m; ++j) {
        Entry &en = l.e[j];
        if (j + kAhead < m) __builtin_prefetch(S + l.e[j + kAhead].cell, 1);
        if (!whole && (en.cell < clo || en.cell >= chi)) continue;
        const Eigen::Vector3d u = p.v + p.omega.cross(en.r);    // u_p at the node
        const std::int32_t s = S[en.cell];
        if (s == 0) {
          const std::size_t g = g0 + j;
          S[en.cell] = static_cast<std::int32_t>(g + 1);
          mine.push_back(en.cell);
          en.slot = static_cast<std::uint32_t>(g);
          double *q = P + 8 * g;
          q[0] = 0.0 + en.w;    // the same additions as onto a cleared cell
          for (int d = 0; d < 3; ++d) q[1 + d] = 0.0 + en.w * u[d];
        } else {
          en.slot = static_cast<std::uint32_t>(s - 1);
          double *q = P + 8 * (static_cast<std::size_t>(s) - 1);
          q[0] += en.w;
          for (int d = 0; d < 3; ++d) q[1 + d] += en.w * u[d];
        }
      }
    }
  }
}

// Force and torque on particle k from the moments the kernel stored at its nodes: each node
// gives w rho (u_f - u_p), summed in the listing order.
void DirectForcing::sum_loads(Fluid &fluid, std::size_t k)
{
  const std::vector<Block> &blocks = fluid.blocks();
  const std::size_t np = parts_.size();
  const SphereState &p = parts_[k];
  const bool interior = !prev_.empty();
  Eigen::Vector3d dv = Eigen::Vector3d::Zero(), dw = Eigen::Vector3d::Zero();
  if (interior) {
    dv = p.v - prev_[k].v;
    dw = p.omega - prev_[k].omega;
  }
  SphereLoad load, inner;
  SphereStresslet st;
  for (std::size_t bi = 0; bi < blocks.size(); ++bi) {
    const Block &b = blocks[bi];
    const double *M = b.df_pool.data() + 4;    // rho, u_f of slot s at M + 8 s
    const std::vector<Entry> &list = lists_[bi * np + k].e;
    const std::size_t m = list.size();
    for (std::size_t j = 0; j < m; ++j) {
      const Entry &en = list[j];
      if (j + kAhead < m) __builtin_prefetch(M + 8 * static_cast<std::size_t>(list[j + kAhead].slot));
      const double *mc = M + 8 * static_cast<std::size_t>(en.slot);
      const double rho = mc[0];
      const Eigen::Map<const Eigen::Vector3d> uf(mc + 1);
      const Eigen::Vector3d f = en.w * rho * (uf - (p.v + p.omega.cross(en.r)));
      load.force += f;
      load.torque += en.r.cross(f);
      st.s -= en.r * f.transpose();
      if (interior) {
        // The rigid-body velocity change of this node's slaved fluid, u_p(r) - u_p^prev(r).
        const Eigen::Vector3d fi = en.w * rho * (dv + dw.cross(en.r));
        inner.force += fi;
        inner.torque += en.r.cross(fi);
      }
    }
  }
  loads_[k] = load;
  stresslets_[k] = st;
  interior_[k] = inner;
}

}    // namespace lbfs
