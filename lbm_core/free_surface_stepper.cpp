#include "free_surface_stepper.h"

#include <cmath>
#include <vector>

namespace lbfs {

using namespace d3q19;

namespace {

constexpr std::uint16_t kConvert = state::kToLiquid | state::kToGas;

// Will the cell be an interface cell after this step's conversions?
inline bool receives_excess(std::uint16_t fl)
{
  const std::uint8_t t = static_cast<std::uint8_t>(fl & 0xFF);
  if (fl & (state::kNewFromGas | state::kNewFromLiquid)) return true;
  return t == kInterface && !(fl & kConvert);
}

// Unit interface normal n = -grad(phi)/|grad(phi)| (points to the gas); zero if undefined.
inline void normal_at(const Block &b, std::size_t c, double n[3])
{
  const double gx = b.fill[c + b.neighbour_offset(1)] - b.fill[c + b.neighbour_offset(2)];
  const double gy = b.fill[c + b.neighbour_offset(3)] - b.fill[c + b.neighbour_offset(4)];
  const double gz = b.fill[c + b.neighbour_offset(5)] - b.fill[c + b.neighbour_offset(6)];
  const double len = std::sqrt(gx * gx + gy * gy + gz * gz);
  const double s = len > 1e-12 ? -1.0 / len : 0.0;
  n[0] = gx * s;
  n[1] = gy * s;
  n[2] = gz * s;
}

// Weight of the link from converted cell x (flags fx, normal n) to the neighbour in direction i.
inline double excess_weight(std::uint16_t fx, const double n[3], int i)
{
  if (n[0] == 0.0 && n[1] == 0.0 && n[2] == 0.0) return 1.0;    // even
  const double nc = n[0] * kCx[i] + n[1] * kCy[i] + n[2] * kCz[i];
  return std::max(0.0, (fx & state::kToLiquid) ? nc : -nc);
}

// Rows that this step's free-surface stages (2-7) can touch: interior rows within one row
// (ghost rows included) of a row that holds an interface cell or a state bit when stage 2
// starts. Conversions happen at interface cells and change only their 3 x 3 x 3 neighbours, so
// every other row is plain liquid (fill 1) or gas (fill 0) and stays so: the stages skip it
// instead of sweeping the whole block seven times (results identical).
void active_rows(const Block &b, std::vector<unsigned char> &act)
{
  const Int3 e = b.extent(), se = b.stride_extent();
  std::vector<unsigned char> has(static_cast<std::size_t>(se.y) * se.z);
#pragma omp parallel for schedule(static) if (b.ncells() > kOmpMinCells)
  for (int r = 0; r < se.y * se.z; ++r) {
    const std::uint16_t *fl = b.flags.data() + b.index(-1, r % se.y - 1, r / se.y - 1);
    unsigned acc = 0;
    for (int x = 0; x < e.x + 2; ++x) acc |= (fl[x] & 0xFF) == kInterface || (fl[x] & state::kAll);
    has[static_cast<std::size_t>(r)] = static_cast<unsigned char>(acc);
  }
  act.assign(static_cast<std::size_t>(e.y) * e.z, 0);
  for (int z = 0; z < e.z; ++z)
    for (int y = 0; y < e.y; ++y) {
      unsigned char a = 0;
      for (int dz = 0; dz < 3; ++dz)
        for (int dy = 0; dy < 3; ++dy) a |= has[static_cast<std::size_t>(y + dy) + se.y * static_cast<std::size_t>(z + dz)];
      act[static_cast<std::size_t>(y) + static_cast<std::size_t>(e.y) * z] = a;
    }
}

template <class Fn> void for_interior(Block &b, const unsigned char *act, Fn fn)
{
  const Int3 e = b.extent();
#pragma omp parallel for collapse(2) schedule(static) if (b.ncells() > kOmpMinCells)
  for (int z = 0; z < e.z; ++z)
    for (int y = 0; y < e.y; ++y) {
      if (!act[static_cast<std::size_t>(y) + static_cast<std::size_t>(e.y) * z]) continue;
      const std::size_t base = b.index(0, y, z);
      for (int x = 0; x < e.x; ++x) fn(base + x);
    }
}

// for_interior summing over the cells: fn(c, sum) adds cell c's part to sum (an OpenMP
// reduction over the rows).
template <class T, class Fn> T sum_interior(Block &b, const unsigned char *act, Fn fn)
{
  const Int3 e = b.extent();
  T sum = 0;
#pragma omp parallel for collapse(2) schedule(static) reduction(+ : sum) if (b.ncells() > kOmpMinCells)
  for (int z = 0; z < e.z; ++z)
    for (int y = 0; y < e.y; ++y) {
      if (!act[static_cast<std::size_t>(y) + static_cast<std::size_t>(e.y) * z]) continue;
      const std::size_t base = b.index(0, y, z);
      for (int x = 0; x < e.x; ++x) fn(base + x, sum);
    }
  return sum;
}

// Like for_interior, but skips every row whose 3 x 3 neighbour rows (ghost rows included) carry
// none of the flag bits in `needed`: the caller guarantees fn changes nothing there. The stages
// that look for a rare neighbour bit (kToLiquid, kToGas) then touch only the rows near the
// surface instead of every cell of the block; results are identical.
template <class Fn> void for_interior_near(Block &b, std::uint16_t needed, Fn fn)
{
  const Int3 e = b.extent();
  const int ry = e.y + 2, rz = e.z + 2;
  static thread_local std::vector<unsigned char> row_buf;
  row_buf.resize(static_cast<std::size_t>(ry) * rz);
  unsigned char *row = row_buf.data();
#pragma omp parallel for schedule(static) if (b.ncells() > kOmpMinCells)
  for (int r = 0; r < ry * rz; ++r) {
    const std::uint16_t *fl = b.flags.data() + b.index(-1, r % ry - 1, r / ry - 1);
    std::uint16_t acc = 0;
    for (int x = 0; x < e.x + 2; ++x) acc |= fl[x];
    row[r] = (acc & needed) != 0;
  }
#pragma omp parallel for collapse(2) schedule(static) if (b.ncells() > kOmpMinCells)
  for (int z = 0; z < e.z; ++z)
    for (int y = 0; y < e.y; ++y) {
      bool any = false;
      for (int dz = 0; dz < 3; ++dz)
        for (int dy = 0; dy < 3; ++dy) any = any || row[static_cast<std::size_t>(y + dy) + ry * static_cast<std::size_t>(z + dz)];
      if (!any) continue;
      const std::size_t base = b.index(0, y, z);
      for (int x = 0; x < e.x; ++x) fn(base + x);
    }
}

}    // namespace

void FreeSurfaceOptions::validate() const
{
  if (!(conversion_eps >= 0.0 && conversion_eps < 0.5))
    throw Error("lbfs::FreeSurfaceOptions: conversion_eps must lie in [0, 0.5)");
  if (!(mass_tolerance >= 0.0)) throw Error("lbfs::FreeSurfaceOptions: mass_tolerance must be >= 0");
  if (excess_model != "even" && excess_model != "normal-weighted")
    throw Error("lbfs::FreeSurfaceOptions: unknown excess_model '" + excess_model +
                "' (known: even, normal-weighted)");
}

FreeSurfaceStepper::FreeSurfaceStepper(Fluid &fluid, FreeSurfaceOptions options, Couplings couplings)
    : fluid_(fluid), opt_(std::move(options)), couplings_(std::move(couplings))
{
  opt_.validate();
  normal_weighted_ = opt_.excess_model == "normal-weighted";
  mass0_ = fluid_.total_mass();
  build_sweeps();
}

FreeSurfaceStepper::FreeSurfaceStepper(Fluid &fluid, FreeSurfaceOptions options, StepHooks hooks)
    : FreeSurfaceStepper(fluid, std::move(options), Couplings{})
{
  hooks_ = std::make_unique<HookCoupling>(std::move(hooks));
  if (!hooks_->empty()) couplings_.push_back(hooks_.get());
  build_sweeps();
}

// Stage 2. Reads mass, macro rho (own cell) and the neighbourhood bits; writes kToLiquid/kToGas.
void FreeSurfaceStepper::mark_conversions(Block &b, const unsigned char *act)
{
  const double eps = opt_.conversion_eps;
  const bool forced = opt_.forced_conversion;
  for_interior(b, act, [&](std::size_t c) {
    std::uint16_t fl = b.flags[c];
    if ((fl & 0xFF) != kInterface) return;
    const double rho = b.macro.get(0, c), m = b.mass[c];
    const bool no_gas = fl & state::kNoGasNb, no_liq = fl & state::kNoLiquidNb;
    if (m > (1.0 + eps) * rho || (forced && no_gas && !no_liq))
      fl |= state::kToLiquid;
    else if (m < -eps * rho || (forced && no_liq && !no_gas))
      fl |= state::kToGas;
    b.flags[c] = fl;
  });
}

// Stage 3. Reads neighbour flags; a cell next to a filling cell does not empty (filling wins),
// and gas cells next to a filling cell become new interface cells.
void FreeSurfaceStepper::resolve_conflicts(Block &b)
{
  // Only cells with a filling neighbour change: rows far from every kToLiquid cell are skipped.
  for_interior_near(b, state::kToLiquid, [&](std::size_t c) {
    std::uint16_t fl = b.flags[c];
    const std::uint8_t t = fl & 0xFF;
    if (!((t == kInterface && (fl & state::kToGas)) || t == kGas)) return;
    bool filling_nb = false;
    for (int i = 1; i < kQ; ++i) filling_nb = filling_nb || (b.flags[c + b.neighbour_offset(i)] & state::kToLiquid);
    if (!filling_nb) return;
    if (t == kGas)
      fl |= state::kNewFromGas;
    else
      fl &= static_cast<std::uint16_t>(~state::kToGas);
    b.flags[c] = fl;
  });
}

// Stage 4. Reads neighbour flags and macro (rho, u of interface neighbours); liquid cells next
// to an emptying cell become interface (keep PDFs), new cells from gas get f^eq(mean rho, u).
// Writes flags (kNewFromLiquid) and the PDFs of kNewFromGas cells.
void FreeSurfaceStepper::close_layer(Block &b)
{
  // Changes only liquid cells next to an emptying cell and kNewFromGas cells themselves.
  for_interior_near(b, static_cast<std::uint16_t>(state::kToGas | state::kNewFromGas), [&](std::size_t c) {
    const std::uint16_t fl = b.flags[c];
    const std::uint8_t t = fl & 0xFF;
    if (t == kLiquid) {
      bool emptying_nb = false;
      for (int i = 1; i < kQ; ++i) emptying_nb = emptying_nb || (b.flags[c + b.neighbour_offset(i)] & state::kToGas);
      if (emptying_nb) b.flags[c] = fl | state::kNewFromLiquid;
      return;
    }
    if (!(fl & state::kNewFromGas)) return;
    double rho = 0.0, u[3] = {0, 0, 0};
    int cnt = 0;
    for (int i = 1; i < kQ; ++i) {
      const std::size_t s = c + b.neighbour_offset(i);
      const std::uint16_t fs = b.flags[s];
      if ((fs & 0xFF) != kInterface || (fs & state::kNewFromGas)) continue;
      rho += b.macro.get(0, s);
      for (int d = 0; d < 3; ++d) u[d] += b.macro.get(d + 1, s);
      ++cnt;
    }
    if (cnt == 0) {    // cannot happen (a filling neighbour exists); keep the run defined
      rho = fluid_.params().rho_gas;
      cnt = 1;
    }
    rho /= cnt;
    for (double &v : u) v /= cnt;
    // Post-collision state of a cell moving with u: momentum rho u + F/2 (as in initialize).
    const FluidParams &fp = fluid_.params();
    const double wf = 0.5 * fp.rho0 * fp.gravity_weight(true, 0.0);
    for (int i = 0; i < kQ; ++i)
      b.set_f(i, c, feq(i, rho, u[0], u[1], u[2]) +
                        3.0 * kW[i] * wf * (kCx[i] * fp.gravity[0] + kCy[i] * fp.gravity[1] + kCz[i] * fp.gravity[2]));
    b.macro.ref(0, c) = rho;
    for (int d = 0; d < 3; ++d) b.macro.ref(d + 1, c) = u[d];
  });
}

// Stage 5. Reads flags, mass, macro, fill (normals); writes excess = (excess/total weight, n)
// of converting cells. Excess with no receiver goes to the process's pool. Returns that amount.
double FreeSurfaceStepper::compute_excess(Block &b, const unsigned char *act)
{
  return sum_interior<double>(b, act, [&](std::size_t c, double &pooled) {
    const std::uint16_t fl = b.flags[c];
    // Only converting cells' excess is read (gather_excess checks kConvert first, and
    // writes every receiver's slot itself), so no other cell needs its slots cleared.
    if ((fl & 0xFF) != kInterface || !(fl & kConvert)) return;
    for (int k = 0; k < 4; ++k) b.excess.ref(k, c) = 0.0;
    const double ex = (fl & state::kToLiquid) ? b.mass[c] - b.macro.get(0, c) : b.mass[c];
    double nrm[3] = {0, 0, 0};
    if (normal_weighted_) normal_at(b, c, nrm);
    double w = 0.0;
    for (int i = 1; i < kQ; ++i)
      if (receives_excess(b.flags[c + b.neighbour_offset(i)])) w += excess_weight(fl, nrm, i);
    if (!(w > 0.0) && normal_weighted_) {    // no receiver along the normal: share evenly
      nrm[0] = nrm[1] = nrm[2] = 0.0;
      for (int i = 1; i < kQ; ++i) w += receives_excess(b.flags[c + b.neighbour_offset(i)]);
    }
    if (!(w > 0.0)) {
      pooled += ex;
      return;
    }
    b.excess.ref(0, c) = ex / w;
    for (int d = 0; d < 3; ++d) b.excess.ref(d + 1, c) = nrm[d];
  });
}

// Stage 6a. Each future interface cell pulls its shares from converting neighbours (a gather,
// so the sum order is fixed and does not depend on the decomposition). Reads excess, flags.
void FreeSurfaceStepper::gather_excess(Block &b, const unsigned char *act)
{
  for_interior(b, act, [&](std::size_t c) {
    if (!receives_excess(b.flags[c])) return;
    double add = 0.0;
    for (int i = 1; i < kQ; ++i) {
      const std::size_t s = c + b.neighbour_offset(i);    // converting neighbour at c + c_i
      const std::uint16_t fs = b.flags[s];
      if ((fs & 0xFF) != kInterface || !(fs & kConvert)) continue;
      const double per_w = b.excess.get(0, s);
      if (per_w == 0.0) continue;
      const double nrm[3] = {b.excess.get(1, s), b.excess.get(2, s), b.excess.get(3, s)};
      add += per_w * excess_weight(fs, nrm, opposite(i));    // link s -> c is direction -c_i
    }
    b.excess.ref(0, c) = add;    // own slot is free: receivers never convert
  });
}

// Stage 6b. Applies the conversions. Reads flags, excess (gathered), macro; writes flags, mass.
long long FreeSurfaceStepper::apply_conversions(Block &b, const unsigned char *act)
{
  const Block &cb = b;
  return sum_interior<long long>(b, act, [&](std::size_t c, long long &conv) {
    const std::uint16_t fl = b.flags[c];
    const std::uint8_t t = fl & 0xFF;
    const std::uint16_t keep = fl & (state::kNoGasNb | state::kNoLiquidNb);
    if (t == kInterface && (fl & state::kToLiquid)) {
      b.flags[c] = kLiquid;
      b.mass[c] = b.macro.get(0, c);
      ++conv;
    } else if (t == kInterface && (fl & state::kToGas)) {
      b.flags[c] = kGas;
      b.mass[c] = 0.0;
      ++conv;
    } else if (fl & state::kNewFromGas) {
      b.flags[c] = kInterface;
      b.mass[c] = b.excess.get(0, c);
    } else if (fl & state::kNewFromLiquid) {
      double rho = 0.0;
      for (int i = 0; i < kQ; ++i) rho += cb.f(i, c);
      b.flags[c] = kInterface;
      b.mass[c] = rho + b.excess.get(0, c);
      b.macro.ref(0, c) = rho;
    } else if (t == kInterface) {
      b.flags[c] = static_cast<std::uint16_t>(kInterface | keep);
      b.mass[c] += b.excess.get(0, c);
    }
  });
}

// Stage 7. Spreads the pool share over interface cells and sets fill = m / rho.
void FreeSurfaceStepper::finish_fill(Block &b, double share, const unsigned char *act)
{
  for_interior(b, act, [&](std::size_t c) {
    const std::uint8_t t = b.type(c);
    if (t == kInterface) {
      b.mass[c] += share;
      b.fill[c] = b.mass[c] / b.macro.get(0, c);
    } else if (t == kLiquid) {
      b.fill[c] = 1.0;
    } else {
      b.fill[c] = 0.0;
    }
  });
}

// The time step, top to bottom. Couplings first (moving solids re-voxelised, node forces
// written), then the fused stream-collide sweep, the couplings' after-stream sweeps, and the
// free-surface stages 2-7 with the exchange each one needs.
void FreeSurfaceStepper::build_sweeps()
{
  sweeps_.clear();
  std::vector<Block> &blocks = fluid_.blocks();
  for (Coupling *c : couplings_)
    sweeps_.push_back({std::string(c->name()) + ": before stream", c->reads(), c->writes(),
                       [this, c] { c->before_stream(fluid_); }, {}});
  // 1. Stream-collide with mass exchange and gas reconstruction (kernels.h); the step's mass
  //    invariant and wall forces come from this sweep.
  sweeps_.push_back({"stream-collide", "pdf+ghosts, flags+ghosts, fill+ghosts",
                     "next pdf grid (swapped in), mass, macro of interface cells",
                     [this] { stream_collide_sweep(); }, {}});
  for (Coupling *c : couplings_)
    if (c->has_after_stream())
      sweeps_.push_back({std::string(c->name()) + ": after stream", c->reads(), c->writes(),
                         [this, c] { c->after_stream(fluid_); }, {}});
  auto act = [this](std::size_t bi) { return active_[bi].data(); };
  // 2. Hysteresis and forced conversions (rows near the interface only).
  sweeps_.push_back({"mark conversions", "fill, mass, macro, flags", "flags (to liquid/gas)",
                     [this, &blocks, act] {
                       active_.resize(blocks.size());
                       for (std::size_t bi = 0; bi < blocks.size(); ++bi) active_rows(blocks[bi], active_[bi]);
                       for (std::size_t bi = 0; bi < blocks.size(); ++bi) mark_conversions(blocks[bi], act(bi));
                     },
                     {Field::kFlags, Field::kMacro}});
  // 3. Filling wins over emptying; gas next to filling cells is marked new.
  sweeps_.push_back({"resolve conflicts", "flags+ghosts", "flags",
                     [this, &blocks] {
                       for (Block &b : blocks) resolve_conflicts(b);
                     },
                     {Field::kFlags}});
  // 4. Close the layer: liquid next to emptying cells, refill new cells.
  sweeps_.push_back({"close layer", "flags+ghosts, pdf, macro+ghosts", "flags, pdf of new cells",
                     [this, &blocks] {
                       for (Block &b : blocks) close_layer(b);
                     },
                     {Field::kFlags}});
  // 5. Excess mass of converting cells, per unit weight (or to the pool).
  sweeps_.push_back({"excess mass", "flags+ghosts, mass, macro, fill", "excess, pool",
                     [this, &blocks, act] {
                       pooled_ = 0.0;
                       for (std::size_t bi = 0; bi < blocks.size(); ++bi) pooled_ += compute_excess(blocks[bi], act(bi));
                       fluid_.add_to_excess_pool(pooled_);
                     },
                     {Field::kExcess}});
  // 6. Receivers gather their shares, then conversions are applied (own cells only).
  sweeps_.push_back({"gather excess, convert", "excess+ghosts, flags", "mass, flags (types)",
                     [this, &blocks, act] {
                       conv_ = 0;
                       for (std::size_t bi = 0; bi < blocks.size(); ++bi) gather_excess(blocks[bi], act(bi));
                       for (std::size_t bi = 0; bi < blocks.size(); ++bi) conv_ += apply_conversions(blocks[bi], act(bi));
                     },
                     {Field::kFlags}});
  // 7. Pool spread over all interface cells once there are any; fill levels; neighbourhood bits.
  sweeps_.push_back({"pool, fill levels, neighbourhood", "flags+ghosts, mass, macro, pool",
                     "fill, flags (neighbourhood bits), mass", [this] { pool_and_fill_sweep(); },
                     {Field::kFlags, Field::kFill, Field::kPdf}});
}

void FreeSurfaceStepper::step()
{
  if (seconds_.size() != sweeps_.size()) reset_timing();
  run_sweeps(sweeps_, fluid_.halo(), seconds_.data());
  stats_.step = ++step_;
}

std::vector<std::pair<std::string, double>> FreeSurfaceStepper::sweep_times() const
{
  std::vector<std::pair<std::string, double>> out;
  for (std::size_t k = 0; k < sweeps_.size(); ++k)
    out.emplace_back(sweeps_[k].name, k < seconds_.size() ? seconds_[k] : 0.0);
  return out;
}

void FreeSurfaceStepper::stream_collide_sweep()
{
  const KernelParams kp = make_kernel_params(fluid_.params(), opt_.thurey_exchange);
  // The rows whose moments / excess this step writes (after the couplings changed the types).
  for (Block &b : fluid_.blocks()) b.hold_surface_rows();
  stats_ = stream_collide_all(fluid_, kp);
  if (opt_.mass_tolerance > 0.0 && std::abs(stats_.mass - mass0_) > opt_.mass_tolerance * std::abs(mass0_))
    throw Error("lbfs: mass invariant violated at step " + std::to_string(step_ + 1) + ": M = " +
                std::to_string(stats_.mass) + ", M0 = " + std::to_string(mass0_) + " (relative " +
                std::to_string((stats_.mass - mass0_) / mass0_) + ", tolerance " +
                std::to_string(opt_.mass_tolerance) + ")");
}

void FreeSurfaceStepper::pool_and_fill_sweep()
{
  std::vector<Block> &blocks = fluid_.blocks();
  auto act = [&](std::size_t bi) { return active_[bi].data(); };
  long long n_if = 0;
  for (std::size_t bi = 0; bi < blocks.size(); ++bi) {
    const Block &b = blocks[bi];
    mark_interface_neighbourhood(blocks[bi], act(bi));
    const Int3 e = b.extent();
    for (int z = 0; z < e.z; ++z)
      for (int y = 0; y < e.y; ++y) {
        if (!act(bi)[static_cast<std::size_t>(y) + static_cast<std::size_t>(e.y) * z]) continue;
        for (int x = 0; x < e.x; ++x) n_if += b.type(b.index(x, y, z)) == kInterface;
      }
  }
  // One collective: interface count, pool and the conversions of stage 6 (counts as doubles,
  // exact below 2^53).
  double red[3] = {static_cast<double>(n_if), fluid_.excess_pool(), static_cast<double>(conv_)};
  fluid_.halo().sum(red, 3);
  n_if = static_cast<long long>(red[0]);
  const double pool = red[1];
  double share = 0.0;
  if (pool != 0.0 && n_if > 0) {
    share = pool / static_cast<double>(n_if);
    fluid_.pool_ref() = 0.0;
  }
  for (std::size_t bi = 0; bi < blocks.size(); ++bi) finish_fill(blocks[bi], share, act(bi));
  stats_.conversions = static_cast<long long>(red[2]);
}

}    // namespace lbfs
