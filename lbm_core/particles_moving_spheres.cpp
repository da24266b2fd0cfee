#include "particles_moving_spheres.h"

#include "kernels.h"
#include "particles_geometry.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace lbfs {

using namespace d3q19;
using particles::cross;
using particles::displacement;

void MovingSphereOptions::validate() const
{
  if (!(uncovered_interface_fill >= 0.0 && uncovered_interface_fill <= 1.0))
    throw Error("lbfs::MovingSphereOptions: uncovered_interface_fill must lie in [0, 1]");
  if (!(load_release_steps >= 1.0 && std::isfinite(load_release_steps)))
    throw Error("lbfs::MovingSphereOptions: load_release_steps must be >= 1 (1: at once)");
}

MovingSpheres::MovingSpheres(Fluid &fluid, MovingSphereOptions options) : opt_(options)
{
  opt_.validate();
  fluid.enable_moving_solids();
  for (const Block &b : fluid.blocks()) {
    BlockState s;
    s.owner.init(1, static_cast<std::size_t>(b.stride_extent().x), b.nrows());
    s.next.init(1, static_cast<std::size_t>(b.stride_extent().x), b.nrows());
    state_.push_back(std::move(s));
  }
}

namespace {

// Squared radius r*^2 whose ball around x holds exactly N0 = round(4/3 pi R^3) lattice nodes
// (fewer only where node distances tie at the threshold, i.e. at symmetric positions): the
// midpoint between the N0-th and the (N0+1)-th smallest squared node distance. A function of x
// and R alone (the infinite lattice, walls ignored), so every process and a restarted run
// voxelise the same.
double constant_volume_r2(const Eigen::Vector3d &x, double radius)
{
  const long long n0 = std::max(1LL, std::llround(4.0 / 3.0 * M_PI * radius * radius * radius));
  const double reach = radius + 2.0, reach2 = reach * reach;
  std::vector<double> d2;
  for (int z = static_cast<int>(std::ceil(x[2] - reach)); z <= static_cast<int>(std::floor(x[2] + reach)); ++z)
    for (int y = static_cast<int>(std::ceil(x[1] - reach)); y <= static_cast<int>(std::floor(x[1] + reach)); ++y)
      for (int xx = static_cast<int>(std::ceil(x[0] - reach)); xx <= static_cast<int>(std::floor(x[0] + reach)); ++xx) {
        const double dx = xx - x[0], dy = y - x[1], dz = z - x[2];
        const double r2 = dx * dx + dy * dy + dz * dz;
        if (r2 < reach2) d2.push_back(r2);
      }
  if (static_cast<long long>(d2.size()) <= n0) return radius * radius;    // not for R > 0
  const auto nth = d2.begin() + n0;
  std::nth_element(d2.begin(), nth, d2.end());
  return 0.5 * (*nth + *std::max_element(d2.begin(), nth));
}

}    // namespace

void MovingSpheres::set_spheres(const SphereState *spheres, std::size_t n)
{
  if (!spheres_.empty() && n != spheres_.size())
    throw Error("lbfs::MovingSpheres::set_spheres: the number of spheres changed (" +
                std::to_string(spheres_.size()) + " -> " + std::to_string(n) + ")");
  for (std::size_t k = 0; k < n; ++k) {
    const SphereState &s = spheres[k];
    bool ok = std::isfinite(s.radius) && s.radius > 0.0;
    for (int d = 0; d < 3; ++d)
      ok = ok && std::isfinite(s.x[d]) && std::isfinite(s.v[d]) && std::isfinite(s.omega[d]);
    if (!ok)
      throw Error("lbfs::MovingSpheres::set_spheres: sphere " + std::to_string(k) +
                  " has a non-finite state or radius <= 0");
  }
  spheres_.assign(spheres, spheres + n);
  loads_.assign(n, SphereLoad{});
  held_.resize(n);
}

void MovingSpheres::set_held(const std::vector<SphereLoad> &h)
{
  if (h.size() != spheres_.size())
    throw Error("lbfs::MovingSpheres::set_held: " + std::to_string(h.size()) + " entries for " +
                std::to_string(spheres_.size()) + " spheres");
  held_ = h;
}

long long MovingSpheres::solid_cells(std::size_t k) const
{
  long long cnt = 0;
  // state_ and the fluid's blocks are in the same order; cells lists hold ghosts too, so count
  // by the owner array over interior cells through the stored indices.
  for (const BlockState &s : state_)
    for (const SolidCell &e : s.cells)
      if (s.owner.get(0, e.c) == static_cast<int>(k) && s.next.get(0, e.c) == -2) ++cnt;    // marked interior
  return cnt;
}

void MovingSpheres::body_velocity(const Block &b, Int3 l, int k, double u[3]) const
{
  const SphereState &s = spheres_[k];
  const Int3 o = b.offset();
  const DomainSpec &dom = b.domain();
  double r[3];
  for (int d = 0; d < 3; ++d)
    r[d] = displacement(o[d] + l[d], s.x[d], dom.size[d], dom.periodic(d));
  double w[3];
  cross(s.omega, r, w);
  for (int d = 0; d < 3; ++d) u[d] = s.v[d] + w[d];
}

// next[c] = sphere covering c (lowest index wins), for all cells of the block (ghosts included)
// that are fluid, gas or already ours; walls, static obstacles and foreign solids are left alone.
void MovingSpheres::voxelise_block(const Block &b, BlockState &s)
{
  const DomainSpec &dom = b.domain();
  const Int3 e = b.extent(), o = b.offset();
  s.next_cells.clear();
  for (std::size_t k = 0; k < spheres_.size(); ++k) {
    const SphereState &sp = spheres_[k];
    const double r2 = cover_r2_[k];
    // Periodic images of the centre that can touch the block (ghosts included).
    particles::for_each_image_box(dom, o, e, 1, sp.x, opt_.constant_volume ? std::sqrt(r2) : sp.radius, [&](const double cen[3], const int lo[3], const int hi[3]) {
      for (int z = lo[2]; z <= hi[2]; ++z)
        for (int y = lo[1]; y <= hi[1]; ++y) {
          const double dy = y + o.y - cen[1], dz = z + o.z - cen[2];
          std::size_t c = b.index(lo[0], y, z);
          for (int x = lo[0]; x <= hi[0]; ++x, ++c) {
            const double dx = x + o.x - cen[0];
            if (dx * dx + dy * dy + dz * dz >= r2) continue;
            if (s.next.get(0, c) >= 0) continue;
            const std::uint8_t t = b.type(c);
            if (is_solid(t) && s.owner.get(0, c) < 0) continue;    // wall, obstacle, foreign solid
            s.next.set(0, c, static_cast<int>(k));
            s.next_cells.push_back(SolidCell{c, Int3{x, y, z}});
          }
        }
    });
  }
}

void MovingSpheres::place(Fluid &fluid) { revoxelise(fluid, false); }

// exchange_[k] += scale * j (the momentum of cell c) and its moment about the centre of sphere k.
void MovingSpheres::add_exchange(const Block &b, Int3 l, int k, const double j[3], double scale)
{
  const SphereState &sp = spheres_[k];
  const Int3 o = b.offset();
  const DomainSpec &dom = b.domain();
  double r[3], p[3], t[3];
  for (int d = 0; d < 3; ++d) {
    r[d] = displacement(o[d] + l[d], sp.x[d], dom.size[d], dom.periodic(d));
    p[d] = scale * j[d];
  }
  cross(r, p, t);
  SphereLoad &e = exchange_[k];
  for (int d = 0; d < 3; ++d) {
    e.force[d] += p[d];
    e.torque[d] += t[d];
  }
}

// solid_velocity = the body velocity of each cell c of list whose owner(c) >= 0, exactly as
// set() would leave it: a row is allocated (serially) where a value is not zero, then the cells
// are written in parallel into held rows (a large impactor has ~50 000 cells per step, serial
// they left the second thread waiting).
template <class Owner>
void MovingSpheres::set_body_velocities(Block &b, const std::vector<SolidCell> &list, Owner owner)
{
  const long long n = static_cast<long long>(list.size());
  vel_.resize(3 * list.size());
  vel_owner_.resize(list.size());
  const bool par = n >= 16384;
#pragma omp parallel for schedule(static) if (par)
  for (long long j = 0; j < n; ++j) {
    const std::size_t i = static_cast<std::size_t>(j);
    const int k = owner(list[i].c);
    vel_owner_[i] = k;
    if (k >= 0) body_velocity(b, list[i].l, k, &vel_[3 * i]);
  }
  BasicRowField<double> &sv = b.solid_velocity;
  for (std::size_t i = 0; i < list.size(); ++i) {
    if (vel_owner_[i] < 0) continue;
    const double *u = &vel_[3 * i];
    if (!(u[0] == 0.0 && u[1] == 0.0 && u[2] == 0.0) && !sv.held(sv.row_of(list[i].c))) sv.at(0, list[i].c);
  }
#pragma omp parallel for schedule(static) if (par)
  for (long long j = 0; j < n; ++j) {
    const std::size_t i = static_cast<std::size_t>(j), c = list[i].c;
    if (vel_owner_[i] < 0 || !sv.held(sv.row_of(c))) continue;    // not held: all zero, reads so
    double *q = sv.ref_cell(c);
    for (int d = 0; d < 3; ++d) q[d * sv.row_len()] = vel_[3 * i + d];
  }
}

void MovingSpheres::before_stream(Fluid &fluid)
{
  revoxelise(fluid, true);
  compute_loads(fluid);
}

void MovingSpheres::revoxelise(Fluid &fluid, bool conserve)
{
  std::vector<Block> &blocks = fluid.blocks();
  HaloExchange &halo = fluid.halo();
  const double rho_gas = fluid.params().rho_gas;
  stats_ = MovingSphereStats{};
  exchange_.assign(spheres_.size(), SphereLoad{});
  cover_r2_.resize(spheres_.size());
  for (std::size_t k = 0; k < spheres_.size(); ++k)
    cover_r2_[k] = opt_.constant_volume ? constant_volume_r2(spheres_[k].x, spheres_[k].radius)
                                        : spheres_[k].radius * spheres_[k].radius;
  long long changed = 0;
  std::vector<std::vector<SolidCell>> candidates(blocks.size());

  // Phase 1: new voxelisation; covered cells give their mass to the pool; uncovered cells are
  // set to gas for now ("pending": owner >= 0, next < 0).
  for (std::size_t bi = 0; bi < blocks.size(); ++bi) {
    Block &b = blocks[bi];
    const Block &fb = b;    // PDF reads through the const accessor (the storage type is the block's)
    BlockState &s = state_[bi];
    for (const SolidCell &e : s.cells) s.next.set(0, e.c, -1);    // clear the interior marks of solid_cells()
    voxelise_block(b, s);
    for (const SolidCell &e : s.next_cells) {
      const std::size_t c = e.c;
      if (s.owner.get(0, c) >= 0) continue;    // covered before: only its velocity changes (below)
      const Int3 l = e.l;
      const int k = s.next.get(0, c);
      const bool interior = b.is_interior(l.x, l.y, l.z);
      const std::uint8_t t = b.type(c);
      if (interior) {
        double m = 0.0;
        if (t == kLiquid)
          for (int i = 0; i < kQ; ++i) m += fb.f(i, c);
        else if (t == kInterface)
          m = b.mass[c];
        stats_.covered_mass += m;
        ++stats_.covered;
        // Its momentum goes to the body: sum f c of a liquid cell, the share m/rho of it of
        // an interface cell (it holds m of a cell of density rho), nothing of gas.
        if (conserve && is_fluid(t)) {
          double rho = 0.0, j[3] = {0.0, 0.0, 0.0};
          for (int i = 0; i < kQ; ++i) {
            const double fi = fb.f(i, c);
            rho += fi;
            j[0] += fi * kCx[i];
            j[1] += fi * kCy[i];
            j[2] += fi * kCz[i];
          }
          const double share = t == kLiquid ? 1.0 : (rho > 0.0 ? m / rho : 0.0);
          for (double &jd : j) jd *= share;
          add_exchange(b, l, k, j, 1.0);
        }
      }
      b.set_type(c, kMovingSolid);
      b.fill[c] = 0.0;
      b.mass[c] = 0.0;
      ++changed;
    }
    set_body_velocities(b, s.next_cells, [&s](std::size_t c) { return s.next.get(0, c); });
    for (const SolidCell &e : s.cells) {
      const std::size_t c = e.c;
      if (s.next.get(0, c) >= 0) continue;    // still covered
      b.set_type(c, kGas);
      b.fill[c] = 0.0;
      b.mass[c] = 0.0;
      for (int d = 0; d < 3; ++d) b.solid_velocity.set(d, c, 0.0);
      b.solid_velocity.release_if_empty(b.solid_velocity.row_of(c));
      ++changed;
    }
  }
  changed = halo.sum(changed);

  auto pending = [](const BlockState &s, std::size_t c) { return s.owner.get(0, c) >= 0 && s.next.get(0, c) < 0; };
  if (changed > 0) {
    // Phase 2: an uncovered interior cell with a fluid neighbour that was fluid before this
    // call becomes fluid (provisionally kLiquid), otherwise it stays gas.
    for (std::size_t bi = 0; bi < blocks.size(); ++bi) {
      Block &b = blocks[bi];
      BlockState &s = state_[bi];
      for (const SolidCell &e : s.cells) {
        const std::size_t c = e.c;
        if (!pending(s, c)) continue;
        if (!b.is_interior(e.l.x, e.l.y, e.l.z)) continue;
        bool fluid_nb = false;
        for (int i = 1; i < kQ && !fluid_nb; ++i) {
          const std::size_t nb = c + b.neighbour_offset(i);
          fluid_nb = is_fluid(b.type(nb)) && !pending(s, nb);
        }
        if (fluid_nb) {
          b.set_type(c, kLiquid);
          candidates[bi].push_back(e);
        } else {
          for (int i = 0; i < kQ; ++i) b.f(i, c) = 0.0;
          ++stats_.uncovered;
          ++stats_.uncovered_gas;
        }
      }
    }
    halo.exchange(Field::kFlags);
    // Phase 3: a fluid candidate touching gas (old gas or uncovered gas) becomes interface, else
    // liquid; PDFs f^eq(mean rho of the old fluid neighbours, body velocity); mass from the pool.
    for (std::size_t bi = 0; bi < blocks.size(); ++bi) {
      Block &b = blocks[bi];
      const Block &fb = b;
      BlockState &s = state_[bi];
      for (const SolidCell &e : candidates[bi]) {
        const std::size_t c = e.c;
        bool gas_nb = false;
        double rho = 0.0;
        double fneq[kQ] = {};
        int cnt = 0;
        for (int i = 1; i < kQ; ++i) {
          const std::size_t nb = c + b.neighbour_offset(i);
          const std::uint8_t t = b.type(nb);
          gas_nb = gas_nb || t == kGas;
          if (is_fluid(t) && !pending(s, nb)) {
            double r = 0.0, j[3] = {0.0, 0.0, 0.0};
            for (int q = 0; q < kQ; ++q) {
              const double fq = fb.f(q, nb);
              r += fq;
              j[0] += fq * kCx[q];
              j[1] += fq * kCy[q];
              j[2] += fq * kCz[q];
            }
            rho += r;
            if (opt_.refill_nonequilibrium && r > 0.0)
              for (int q = 0; q < kQ; ++q) fneq[q] += fb.f(q, nb) - feq(q, r, j[0] / r, j[1] / r, j[2] / r);
            ++cnt;
          }
        }
        rho = cnt > 0 ? rho / cnt : rho_gas;
        double u[3];
        body_velocity(b, e.l, s.owner.get(0, c), u);
        double m = 0.0;
        for (int i = 0; i < kQ; ++i) {
          b.f(i, c) = feq(i, rho, u[0], u[1], u[2]) + (cnt > 0 ? fneq[i] / cnt : 0.0);
          m += fb.f(i, c);
        }
        b.macro.at(0, c) = m;
        for (int d = 0; d < 3; ++d) b.macro.at(d + 1, c) = u[d];
        // The new fluid's momentum (sum f^eq c = m u, times the fill of an interface cell) comes
        // from the body.
        double j[3] = {0.0, 0.0, 0.0};
        for (int i = 0; i < kQ; ++i) {
          j[0] += fb.f(i, c) * kCx[i];
          j[1] += fb.f(i, c) * kCy[i];
          j[2] += fb.f(i, c) * kCz[i];
        }
        if (conserve)
          add_exchange(b, e.l, s.owner.get(0, c), j, gas_nb ? -opt_.uncovered_interface_fill : -1.0);
        if (gas_nb) {
          const double phi = opt_.uncovered_interface_fill;
          b.set_type(c, kInterface);
          b.fill[c] = phi;
          b.mass[c] = phi * m;
          stats_.uncovered_mass += phi * m;
          ++stats_.uncovered_interface;
        } else {
          b.fill[c] = 1.0;
          b.mass[c] = m;
          stats_.uncovered_mass += m;
          ++stats_.uncovered_liquid;
        }
        ++stats_.uncovered;
      }
    }
    halo.exchange(Field::kFlags);
    // Neighbourhood bits: only a cell next to a cell whose type changed can change its bits, and
    // every such cell (ghosts included) is in the old or the new list of the bodies' cells, so
    // the interior rows within one row of theirs are re-marked (elsewhere the bits are still
    // those of the last step's own sweep); at the first voxelisation, every row.
    for (std::size_t bi = 0; bi < blocks.size(); ++bi) {
      Block &b = blocks[bi];
      if (!conserve) {
        mark_interface_neighbourhood(b);
        continue;
      }
      std::vector<unsigned char> &act = state_[bi].rows;
      const Int3 e = b.extent();
      act.assign(static_cast<std::size_t>(e.y) * e.z, 0);
      for (const std::vector<SolidCell> *list : {&state_[bi].cells, &state_[bi].next_cells}) {
        int ly = -2, lz = -2;    // the last row marked (lists are in row order, mostly)
        for (const SolidCell &c : *list) {
          if (c.l.y == ly && c.l.z == lz) continue;
          ly = c.l.y;
          lz = c.l.z;
          for (int z = std::max(0, lz - 1); z <= std::min(e.z - 1, lz + 1); ++z)
            for (int y = std::max(0, ly - 1); y <= std::min(e.y - 1, ly + 1); ++y)
              act[static_cast<std::size_t>(y) + static_cast<std::size_t>(e.y) * z] = 1;
        }
      }
      mark_interface_neighbourhood(b, act.data());
    }
    for (Field f : {Field::kFlags, Field::kFill, Field::kMass, Field::kPdf}) halo.exchange(f);
  }

  for (std::size_t bi = 0; bi < blocks.size(); ++bi) {
    Block &b = blocks[bi];
    BlockState &s = state_[bi];
    for (const SolidCell &e : s.cells)
      if (s.next.get(0, e.c) < 0) s.owner.set(0, e.c, -1);
    for (const SolidCell &e : s.next_cells) s.owner.set(0, e.c, s.next.get(0, e.c));
    std::swap(s.cells, s.next_cells);
    // Mark interior solid cells (next = -2) for solid_cells(); cleared at the next call.
    for (const SolidCell &e : s.cells) s.next.set(0, e.c, b.is_interior(e.l.x, e.l.y, e.l.z) ? -2 : -1);
    // Rows left with no cell of a body read -1 without being held (lists are in row order,
    // so each row is checked about once).
    for (const std::vector<SolidCell> *list : {&s.cells, &s.next_cells}) {
      std::size_t last = static_cast<std::size_t>(-1);
      for (const SolidCell &e : *list) {
        const std::size_t r = s.owner.row_of(e.c);
        if (r == last) continue;
        last = r;
        s.owner.release_if_empty(r);
        s.next.release_if_empty(r);
      }
    }
  }
  if (conserve) fluid.add_to_excess_pool(stats_.covered_mass - stats_.uncovered_mass);
}

// Implicit Ladd term (Lowe, Frenkel & Masters 1995; Ladd & Verberg 2001). The loads computed
// with the given motion u0 = (v, omega) are F(u0) = F_e - K u0; the body's velocity during the
// step is u* = u0 + h M^-1 (F_other + F(u*)), i.e. (1 + h M^-1 K) (u* - u0) = h M^-1 (F_other +
// F(u0)), with K, F summed over processes (one reduction). The fluid then sees u* (its
// solid_velocity is rewritten) and the loads are F(u*) = F(u0) - K (u* - u0), so fluid and body
// exchange the same momentum. Returns the change of the Ladd mass of this process's links.
double MovingSpheres::solve_implicit(Fluid &fluid, const std::vector<double> &kl)
{
  const std::size_t ns = spheres_.size();
  std::vector<double> tot(48 * ns);    // per sphere: F(u0) (6), K (36), padding
  for (std::size_t k = 0; k < ns; ++k) {
    for (int d = 0; d < 3; ++d) {
      tot[48 * k + d] = loads_[k].force[d];
      tot[48 * k + 3 + d] = loads_[k].torque[d];
    }
    for (int x = 0; x < 36; ++x) tot[48 * k + 6 + x] = kl[42 * k + x];
  }
  fluid.halo().sum(tot.data(), static_cast<int>(tot.size()));
  double dladd = 0.0;
  for (std::size_t k = 0; k < ns; ++k) {
    const SphereResponse &rs = response_[k];
    if (!(rs.mass > 0.0)) continue;
    if (!(rs.inertia > 0.0))
      throw Error("lbfs::MovingSpheres: implicit sphere " + std::to_string(k) +
                  " needs a moment of inertia > 0");
    const double *F = &tot[48 * k], *K = &tot[48 * k + 6];
    double A[6][7];    // augmented system, Gaussian elimination with partial pivoting
    for (int x = 0; x < 6; ++x) {
      const double minv = 1.0 / (x < 3 ? rs.mass : rs.inertia);
      for (int y = 0; y < 6; ++y) A[x][y] = (x == y ? 1.0 : 0.0) + rs.h * minv * K[6 * x + y];
      A[x][6] = rs.h * minv * ((x < 3 ? rs.force[x] : rs.torque[x - 3]) + F[x]);
    }
    for (int c = 0; c < 6; ++c) {
      int piv = c;
      for (int x = c + 1; x < 6; ++x)
        if (std::abs(A[x][c]) > std::abs(A[piv][c])) piv = x;
      for (int y = 0; y < 7; ++y) std::swap(A[c][y], A[piv][y]);
      for (int x = c + 1; x < 6; ++x) {
        const double m = A[x][c] / A[c][c];
        for (int y = c; y < 7; ++y) A[x][y] -= m * A[c][y];
      }
    }
    double du[6];
    for (int x = 5; x >= 0; --x) {
      double v = A[x][6];
      for (int y = x + 1; y < 6; ++y) v -= A[x][y] * du[y];
      du[x] = v / A[x][x];
    }
    // This process's loads and Ladd mass at u*.
    const double *Kl = &kl[42 * k], *l = &kl[42 * k + 36];
    for (int x = 0; x < 6; ++x) {
      double dk = 0.0;
      for (int y = 0; y < 6; ++y) dk += Kl[6 * x + y] * du[y];
      (x < 3 ? loads_[k].force[x] : loads_[k].torque[x - 3]) -= dk;
      dladd += l[x] * du[x];
    }
    for (int d = 0; d < 3; ++d) {
      spheres_[k].v[d] += du[d];
      spheres_[k].omega[d] += du[3 + d];
    }
  }
  // The fluid sees u*: rewrite the wall velocity of every cell (ghosts included) of the bodies.
  std::vector<Block> &blocks = fluid.blocks();
  for (std::size_t bi = 0; bi < blocks.size(); ++bi) {
    Block &b = blocks[bi];
    const BlockState &s = state_[bi];
    set_body_velocities(b, s.cells, [&](std::size_t c) {
      const int k = s.owner.get(0, c);
      return response_[k].mass > 0.0 ? k : -1;
    });
  }
  return dladd;
}

}    // namespace lbfs
