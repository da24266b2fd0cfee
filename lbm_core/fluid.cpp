#include "fluid.h"

#include "kernels.h"

#include <cmath>
#include <sstream>

namespace lbfs {

using namespace d3q19;

void FluidParams::validate() const
{
  auto fail = [](const std::string &what) { throw Error("lbfs::FluidParams: " + what); };
  if (!(tau > 0.5)) fail("tau must be > 0.5 (viscosity (tau-1/2)/3 > 0), got " + std::to_string(tau));
  if (tau > 5.0) fail("tau > 5 is far outside the accurate range, got " + std::to_string(tau));
  if (!(trt_magic > 0.0)) fail("trt_magic must be > 0");
  if (!(rho0 > 0.0)) fail("rho0 must be > 0");
  if (!(rho_gas > 0.0)) fail("rho_gas (atmosphere density) must be > 0");
  if (!(max_velocity > 0.0) || max_velocity > 0.577)
    fail("max_velocity must lie in (0, 0.577] (the lattice speed of sound)");
  for (int d = 0; d < 3; ++d)
    if (!std::isfinite(gravity[d]) || std::abs(gravity[d]) > 0.01)
      fail("|gravity| component must be finite and <= 0.01");
}

Fluid::Fluid(const DomainSpec &domain, const FluidParams &params, std::unique_ptr<HaloExchange> halo)
    : domain_(domain), params_(params), halo_(std::move(halo))
{
  params_.validate();
  for (int d = 0; d < 3; ++d) {
    if (domain.size[d] < 1) throw Error("lbfs::Fluid: box size must be >= 1 on every axis");
    if ((domain.faces[2 * d] == FaceType::kPeriodic) != (domain.faces[2 * d + 1] == FaceType::kPeriodic))
      throw Error("lbfs::Fluid: a periodic face needs a periodic opposite face (axis " +
                  std::to_string(d) + ")");
  }
  if (!halo_) throw Error("lbfs::Fluid: no halo exchange given");
  for (Block &b : blocks()) {
    b.set_pdf_precision(params_.precision);
    set_wall_ghosts(b);
  }
}

std::unique_ptr<Fluid> Fluid::make_local(const DomainSpec &domain, const FluidParams &params, Int3 parts)
{
  return std::make_unique<Fluid>(domain, params, std::make_unique<LocalHaloExchange>(domain, parts));
}

void Fluid::set_wall_ghosts(Block &b)
{
  const Int3 e = b.extent(), o = b.offset();
  for (int z = -1; z <= e.z; ++z)
    for (int y = -1; y <= e.y; ++y)
      for (int x = -1; x <= e.x; ++x) {
        const int g[3] = {o.x + x, o.y + y, o.z + z};
        bool noslip = false, freeslip = false;
        for (int d = 0; d < 3; ++d) {
          const int side = g[d] < 0 ? 0 : (g[d] >= domain_.size[d] ? 1 : -1);
          if (side < 0) continue;
          const FaceType ft = domain_.faces[2 * d + side];
          noslip = noslip || ft == FaceType::kNoSlip;
          freeslip = freeslip || ft == FaceType::kFreeSlip;
        }
        if (noslip || freeslip) b.set_type(b.index(x, y, z), noslip ? kNoSlipWall : kFreeSlipWall);
      }
}

void Fluid::initialize(const std::function<CellInit(Int3)> &init)
{
  for (Block &b : blocks()) {
    const Int3 o = b.offset();
    b.for_each_interior([&](int x, int y, int z, std::size_t c) {
      const CellInit ci = init({o.x + x, o.y + y, o.z + z});
      if (ci.type == kNoSlipWall || ci.type == kFreeSlipWall || (ci.type > kMovingSolid && ci.type < kUserSolid))
        throw Error("lbfs::Fluid::initialize: cell type " + std::to_string(ci.type) +
                    " cannot be set inside the box (use kObstacle, kMovingSolid or a user kind)");
      if (is_fluid(ci.type) && !(ci.rho > 0.0))
        throw Error("lbfs::Fluid::initialize: fluid cell with density <= 0");
      if (ci.type == kInterface && !(ci.fill >= 0.0 && ci.fill <= 1.0))
        throw Error("lbfs::Fluid::initialize: interface fill level must lie in [0, 1]");
      b.set_type(c, ci.type);
      const double rho = is_fluid(ci.type) ? ci.rho : 0.0;
      // The stored PDFs are post-collision: their momentum is rho u + F/2. Starting from
      // f^eq alone would kick every cell by -F/(2 rho) and ring the acoustic modes.
      const double wf = params_.gravity_weight(ci.type == kInterface, ci.fill);
      double half_f[3];
      for (int d = 0; d < 3; ++d) half_f[d] = 0.5 * params_.rho0 * params_.gravity[d] * wf;
      for (int i = 0; i < kQ; ++i)
        b.f(i, c) = is_fluid(ci.type) ? feq(i, rho, ci.u[0], ci.u[1], ci.u[2]) +
                                            3.0 * kW[i] * (kCx[i] * half_f[0] + kCy[i] * half_f[1] + kCz[i] * half_f[2])
                                      : 0.0;
      b.fill[c] = ci.type == kLiquid ? 1.0 : (ci.type == kInterface ? ci.fill : 0.0);
      b.mass[c] = b.fill[c] * rho;
      // Moments are read for interface cells only (and rewritten by every stream-collide).
      if (ci.type == kInterface) {
        b.macro.at(0, c) = rho;
        for (int d = 0; d < 3; ++d) b.macro.at(d + 1, c) = ci.u[d];
      }
    });
  }
  halo_->exchange(Field::kFlags);
  halo_->exchange(Field::kPdf);
  // Close the interface layer: liquid must never touch gas.
  for (Block &b : blocks()) {
    std::vector<std::size_t> make_if;
    b.for_each_interior([&](int, int, int, std::size_t c) {
      if (b.type(c) != kGas) return;
      for (int i = 1; i < kQ; ++i)
        if (b.type(c + b.neighbour_offset(i)) == kLiquid) {
          make_if.push_back(c);
          break;
        }
    });
    for (std::size_t c : make_if) {
      double rho = 0.0, u[3] = {0, 0, 0};
      int cnt = 0;
      for (int i = 1; i < kQ; ++i) {
        const std::size_t s = c + b.neighbour_offset(i);
        if (b.type(s) != kLiquid) continue;
        double r = 0.0, j[3] = {0, 0, 0};
        for (int q = 0; q < kQ; ++q) {
          r += b.f(q, s);
          j[0] += kCx[q] * b.f(q, s);
          j[1] += kCy[q] * b.f(q, s);
          j[2] += kCz[q] * b.f(q, s);
        }
        rho += r;
        for (int d = 0; d < 3; ++d) u[d] += j[d] / r;
        ++cnt;
      }
      rho /= cnt;
      for (double &v : u) v /= cnt;
      b.set_type(c, kInterface);
      for (int i = 0; i < kQ; ++i) b.f(i, c) = feq(i, rho, u[0], u[1], u[2]);
      b.fill[c] = 0.0;
      b.mass[c] = 0.0;
      b.macro.at(0, c) = rho;
      for (int d = 0; d < 3; ++d) b.macro.at(d + 1, c) = u[d];
    }
  }
  halo_->exchange(Field::kFlags);
  for (Block &b : blocks()) mark_interface_neighbourhood(b);
  for (Field f : {Field::kFlags, Field::kPdf, Field::kFill, Field::kMass, Field::kMacro}) halo_->exchange(f);
  if (has_moving_solids_) halo_->exchange(Field::kSolidVelocity);
}

void Fluid::enable_node_force()
{
  for (Block &b : blocks()) b.enable_node_force();
}

void Fluid::enable_direct_forcing()
{
  for (Block &b : blocks()) b.enable_direct_forcing();
}

void Fluid::enable_moving_solids()
{
  for (Block &b : blocks()) b.enable_moving_solids();
  has_moving_solids_ = true;
}

void Fluid::record_solid_force()
{
  for (Block &b : blocks()) b.enable_solid_force();
  records_solid_force_ = true;
}

bool Fluid::owns(Int3 g) const
{
  for (const Block &b : blocks())
    if (b.contains_global(g)) return true;
  return false;
}

CellSample Fluid::sample(const Block &b, std::size_t c) const
{
  CellSample s;
  s.type = b.type(c);
  if (!is_fluid(s.type)) return s;
  const std::size_t n = b.ncells();
  double r = 0.0, j[3] = {0, 0, 0};
  for (int i = 0; i < kQ; ++i) {
    const double v = b.f(i, c);
    r += v;
    j[0] += kCx[i] * v;
    j[1] += kCy[i] * v;
    j[2] += kCz[i] * v;
  }
  s.rho = r;
  s.fill = b.fill[c];
  s.mass = s.type == kLiquid ? r : b.mass[c];
  const double wf = params_.gravity_weight(s.type == kInterface, s.fill);
  for (int d = 0; d < 3; ++d) {
    // The stored PDFs are post-collision: their momentum is rho u + F/2.
    double F = params_.rho0 * params_.gravity[d] * wf;
    if (!b.node_force.empty()) F += b.node_force[d * n + c];
    s.u[d] = (j[d] - 0.5 * F) / r;
    // Direct forcing's reaction R of the last step, as the kernel applied it: its slot holds
    // the velocity u_f the collision had without it, the stored momentum is rho u_f + R + F/2
    // and the collision's velocity u_f + R/(2 rho), the mean of u_f and (j - F/2)/rho.
    if (const double *q = b.df_node(c)) s.u[d] = 0.5 * (s.u[d] + q[1 + d]);
  }
  return s;
}

CellSample Fluid::sample(Int3 g) const
{
  for (const Block &b : blocks())
    if (b.contains_global(g)) {
      const Int3 o = b.offset();
      return sample(b, b.index(g.x - o.x, g.y - o.y, g.z - o.z));
    }
  throw Error("lbfs::Fluid::sample: cell (" + std::to_string(g.x) + "," + std::to_string(g.y) +
              "," + std::to_string(g.z) + ") is not owned by this process");
}

void Fluid::for_each_cell(const std::function<void(Int3, const CellSample &)> &fn) const
{
  for (const Block &b : blocks()) {
    const Int3 o = b.offset();
    b.for_each_interior([&](int x, int y, int z, std::size_t c) { fn({o.x + x, o.y + y, o.z + z}, sample(b, c)); });
  }
}

double Fluid::total_mass()
{
  double m = 0.0;
  for (const Block &b : blocks()) {
    const Int3 e = b.extent();
    double mb = 0.0;
#pragma omp parallel for collapse(2) reduction(+ : mb) if (b.ncells() > kOmpMinCells)
    for (int z = 0; z < e.z; ++z)
      for (int y = 0; y < e.y; ++y) {
        // Sum per cell, then per row, then rows: adding 19 small PDFs straight onto a large
        // running total loses ~1e-12 relative, more than the invariant we want to check.
        double row = 0.0;
        for (int x = 0; x < e.x; ++x) {
          const std::size_t c = b.index(x, y, z);
          const std::uint8_t t = b.type(c);
          if (t == kInterface) {
            row += b.mass[c];
          } else if (t == kLiquid) {
            double r = 0.0;
            for (int i = 0; i < kQ; ++i) r += b.f(i, c);
            row += r;
          }
        }
        mb += row;
      }
    m += mb;
  }
  return halo_->sum(m + pool_);
}

void Fluid::check_state() const
{
  for (const Block &b : blocks()) {
    const Int3 o = b.offset();
    b.for_each_interior([&](int x, int y, int z, std::size_t c) {
      if (!is_fluid(b.type(c))) return;
      const CellSample s = sample(b, c);
      const double u = std::sqrt(s.u[0] * s.u[0] + s.u[1] * s.u[1] + s.u[2] * s.u[2]);
      const bool finite = std::isfinite(s.rho) && std::isfinite(u) && std::isfinite(s.mass) && s.rho > 0.0;
      if (finite && u <= params_.max_velocity) return;
      std::ostringstream msg;
      msg << "lbfs: fluid unstable at global cell (" << o.x + x << "," << o.y + y << ","
          << o.z + z << ") " << (s.type == kLiquid ? "liquid" : "interface") << ": rho=" << s.rho
          << " u=(" << s.u[0] << "," << s.u[1] << "," << s.u[2] << ") mass=" << s.mass;
      if (finite) msg << "; |u| exceeds max_velocity " << params_.max_velocity
                      << " (lower the forcing or the lattice velocity scale)";
      throw UnstableError(msg.str(), {o.x + x, o.y + y, o.z + z});
    });
  }
}

}    // namespace lbfs
