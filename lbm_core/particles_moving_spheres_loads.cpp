// MovingSpheres, the loads (particles_moving_spheres.h): the link-wise momentum exchange of the
// solid cells. The voxelisation, its cover/uncover rules, the body velocities and the implicit
// Ladd solve are in particles_moving_spheres.cpp.
#include "particles_moving_spheres.h"

#include "particles_geometry.h"

#include <algorithm>
#include <cmath>

namespace lbfs {

using namespace d3q19;
using particles::cross;
using particles::displacement;

// Link-wise momentum exchange. The links of each solid cell are summed by one thread into the
// cell's partial load (OpenMP over the solid cells); the partial loads are then added to the
// spheres serially in the order of the cell list, so loads() are bitwise the same for any
// number of threads.
void MovingSpheres::compute_loads(Fluid &fluid)
{
  const double rho_gas = fluid.params().rho_gas;
  for (SphereLoad &l : loads_) l = SphereLoad{};
  double ladd = 0.0;
  long long links = 0;
  const bool implicit = response_.size() == spheres_.size() &&
                        std::any_of(response_.begin(), response_.end(),
                                    [](const SphereResponse &r) { return r.mass > 0.0; });
  std::vector<double> kl(implicit ? 42 * spheres_.size() : 0, 0.0);    // per sphere: K, l
  std::vector<Block> &blocks = fluid.blocks();
  for (std::size_t bi = 0; bi < blocks.size(); ++bi) {
    const Block &b = blocks[bi];
    BlockState &s = state_[bi];
    const DomainSpec &dom = b.domain();
    const Int3 o = b.offset();
    const long long ncell = static_cast<long long>(s.cells.size());
    s.partial.resize(s.cells.size());
    s.links.resize(s.cells.size());
    // Threads only pay off for many solid cells (one a = 10 impactor has ~4000: ~1 ms serial,
    // and a contended 2-thread barrier cost more than that in benchmark (c)).
#pragma omp parallel for schedule(static) if (ncell >= 32768)
    for (long long j = 0; j < ncell; ++j) {
      const std::size_t sc = s.cells[static_cast<std::size_t>(j)].c;
      CellLoad cl;
      const SphereState &sp = spheres_[s.owner.get(0, sc)];
      const Int3 ls = s.cells[static_cast<std::size_t>(j)].l;
      const double us[3] = {b.solid_velocity.get(0, sc), b.solid_velocity.get(1, sc), b.solid_velocity.get(2, sc)};
      double rs[3] = {0.0, 0.0, 0.0};    // the cell's position relative to the centre (implicit only)
      if (implicit)
        for (int d = 0; d < 3; ++d) rs[d] = displacement(o[d] + ls[d], sp.x[d], dom.size[d], dom.periodic(d));
      for (int i = 1; i < kQ; ++i) {
        // Fluid cell c = s + c_i pulls direction i from the solid s (as in stream_collide).
        const Int3 lc{ls.x + kCx[i], ls.y + kCy[i], ls.z + kCz[i]};
        if (!b.is_interior(lc.x, lc.y, lc.z)) continue;
        const std::size_t c = sc + b.neighbour_offset(i);
        const std::uint8_t t = b.type(c);
        if (!is_fluid(t)) continue;
        const int io = opposite(i);
        const double out_pop = b.f(io, c);
        double rho = 0.0;
        for (int q = 0; q < kQ; ++q) rho += b.f(q, c);
        const double uw_dot = kCx[i] * us[0] + kCy[i] * us[1] + kCz[i] * us[2];
        const double ladd_term = d3q19::ladd_term(i, rho, uw_dot);
        const double f_in = out_pop + ladd_term;
        const double g = d3q19::bounce_back_gauge(i, out_pop, f_in, rho_gas);
        const double mom[3] = {g * kCx[i], g * kCy[i], g * kCz[i]};
        double r[3];
        for (int d = 0; d < 3; ++d)
          r[d] = displacement(o[d] + ls[d] + 0.5 * (d == 0 ? kCx[i] : (d == 1 ? kCy[i] : kCz[i])),
                              sp.x[d], dom.size[d], dom.periodic(d));
        double tq[3];
        cross(r, mom, tq);
        for (int d = 0; d < 3; ++d) {
          cl.force[d] += mom[d];
          cl.torque[d] += tq[d];
        }
        if (t == kLiquid) cl.ladd += ladd_term;
        if (implicit) {
          // Ladd term 6 w rho c.(v + omega x r_s) = 6 w rho (c, r_s x c).(v, omega): its load
          // is -6 w rho (c, r x c) (c, r_s x c)^T (v, omega), r the link mid-point.
          const double ci[3] = {double(kCx[i]), double(kCy[i]), double(kCz[i])};
          double q[3], rc[3];
          cross(rs, ci, q);
          cross(r, ci, rc);
          const double wr = 6.0 * kW[i] * rho;
          const double row[6] = {ci[0], ci[1], ci[2], rc[0], rc[1], rc[2]};
          const double col[6] = {ci[0], ci[1], ci[2], q[0], q[1], q[2]};
          for (int x = 0; x < 6; ++x)
            for (int y = 0; y < 6; ++y) cl.k[6 * x + y] += wr * row[x] * col[y];
          if (t == kLiquid)
            for (int y = 0; y < 6; ++y) cl.l[y] += wr * col[y];
        }
        ++cl.links;
      }
      s.links[static_cast<std::size_t>(j)] = static_cast<int>(cl.links);
      if (cl.links > 0) s.partial[static_cast<std::size_t>(j)] = cl;
    }
    for (std::size_t j = 0; j < s.cells.size(); ++j) {
      if (s.links[j] == 0) continue;
      const CellLoad &cl = s.partial[j];
      SphereLoad &load = loads_[s.owner.get(0, s.cells[j].c)];
      for (int d = 0; d < 3; ++d) {
        load.force[d] += cl.force[d];
        load.torque[d] += cl.torque[d];
      }
      ladd += cl.ladd;
      links += cl.links;
      if (implicit) {
        double *q = &kl[42 * static_cast<std::size_t>(s.owner.get(0, s.cells[j].c))];
        for (int x = 0; x < 36; ++x) q[x] += cl.k[x];
        for (int x = 0; x < 6; ++x) q[36 + x] += cl.l[x];
      }
    }
  }
  // Momentum of the cells covered (+) and uncovered (-) in this call (revoxelise); then the
  // release of the load through what is held (load_release_steps).
  for (std::size_t k = 0; k < loads_.size() && k < exchange_.size(); ++k) {
    SphereLoad &l = loads_[k];
    for (int d = 0; d < 3; ++d) {
      l.force[d] += exchange_[k].force[d];
      l.torque[d] += exchange_[k].torque[d];
    }
    if (opt_.load_release_steps == 1.0) continue;
    SphereLoad &h = held_[k];
    const double rate = 1.0 / opt_.load_release_steps;
    for (int d = 0; d < 3; ++d) {
      h.force[d] += l.force[d];
      h.torque[d] += l.torque[d];
      l.force[d] = rate * h.force[d];
      l.torque[d] = rate * h.torque[d];
      h.force[d] -= l.force[d];
      h.torque[d] -= l.torque[d];
    }
  }
  if (implicit) ladd += solve_implicit(fluid, kl);
  stats_.ladd_mass = ladd;
  stats_.links = links;
  fluid.add_to_excess_pool(-ladd);
}

}    // namespace lbfs
