#pragma once
// A bounce-back sphere, fixed or free along the stream, in a uniform stream at finite Reynolds
// number (issue 14: terminal velocity against Schiller-Naumann drag at Re ~ 10-30). The box is
// periodic on all faces; a fringe slab at the start of the x axis relaxes the liquid to the
// free stream (rho, U, 0, 0) (Spalart & Watmuff 1993; Nordstroem, Nordin & Henningson 1999,
// SIAM J. Sci. Comput. 20, 1365), so the sphere sees a uniform inflow instead of the wakes of
// its periodic images, and only the transverse images confine it.
#include "particle_scenarios.h"

#include <cmath>
#include <vector>

namespace lbfs::test {

// Standard drag of an isolated sphere (Schiller & Naumann 1933, Clift, Grace & Weber 1978,
// Table 5.2): C_D = 24/Re (1 + 0.15 Re^0.687), Re < ~800.
inline double schiller_naumann_cd(double re) { return 24.0 / re * (1.0 + 0.15 * std::pow(re, 0.687)); }

// Speed U at which Schiller-Naumann gives a sphere of radius a the drag F (liquid density 1,
// kinematic viscosity nu): C_D(2aU/nu) pi a^2 U^2 / 2 = F, increasing in U, by bisection.
inline double schiller_naumann_speed(double force, double a, double nu)
{
  auto drag = [&](double u) { return 0.5 * schiller_naumann_cd(2.0 * a * u / nu) * M_PI * a * a * u * u; };
  double lo = 0.0, hi = 1.0;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (drag(mid) < force ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

struct StreamSpec {
  int lx = 168, lt = 64;      // box: lx along the stream, lt x lt across
  double radius = 5.0;
  double tau = 0.6;
  double re = 10.0;           // U = re nu / (2 radius)
  int fringe = 24;            // fringe slab x in [0, fringe)
  double fringe_max = 0.5;    // relaxation rate at the slab's middle (sin^2 profile)
  // Fringe end -> sphere centre: 16 a. The fringe's uniform inflow acts on the sphere at a
  // distance: at lt = 96, 8 a made the speed 0.70 % lower, at lt = 64 0.28 % (not a 1/lt^2
  // effect, so it would spoil the extrapolation); 24 a changes it by 0.02 % (lt = 96, Re 10).
  int upstream = 80;
  // At least min_steps (the runs settle to 1e-4 per window after 3000-4000 steps, before the
  // transit fringe -> fringe, (lx - fringe) / U = 4300 steps at Re 10, 2900 at Re 30).
  int min_steps = 3000, max_steps = 20000, window = 500;
  double steady = 2e-4;       // stop when two windows' mean forces differ by less (relative)
  // free_rho > 0: the sphere is free along x (density free_rho, the fix's velocity Verlet with
  // the implicit Ladd term and the quiet coupling, as settling_scenario.h), held against the
  // stream by the force hold; it hovers where its drag is hold.
  double free_rho = 0.0, hold = 0.0;
};

struct StreamRun {
  bool finite = true;
  int steps = 0;
  double u = 0.0;             // imposed free stream
  double u_inf = 0.0;         // measured: mean flux per section / (rho C), outside the fringe
  double force = 0.0;         // mean drag of the last window
  double change = 0.0;        // relative change of the last two windows' means
  double lift = 0.0;          // |F_y, F_z| / F_x (symmetry check)
  double v = 0.0;             // free body: mean x velocity of the last window
};

inline StreamRun stream_drag(const StreamSpec &sp)
{
  FluidParams p;
  p.tau = sp.tau;
  const double nu = p.viscosity();
  StreamRun r;
  r.u = sp.re * nu / (2.0 * sp.radius);
  auto fluid = Fluid::make_local(box(sp.lx, sp.lt, sp.lt, FaceType::kPeriodic, FaceType::kPeriodic, FaceType::kPeriodic), p);
  fluid->initialize([&](Int3) {
    CellInit ci;
    ci.u = Vec3(r.u, 0.0, 0.0);
    return ci;
  });
  // Off the lattice's symmetry planes, as in ParticlesDrag.
  const double c = 0.5 * (sp.lt - 1);
  std::vector<SphereState> s{sphere_at(sp.fringe + sp.upstream + 0.2, c - 0.1, c + 0.15, sp.radius)};
  const bool free = sp.free_rho > 0.0;
  MovingSphereOptions quiet;
  if (free) {
    quiet.constant_volume = true;
    quiet.refill_nonequilibrium = true;
    quiet.load_release_steps = 5.0;
  }
  MovingSpheres bb(*fluid, quiet);
  bb.set_spheres(s);
  bb.place(*fluid);
  const double mass = sp.free_rho * 4.0 / 3.0 * M_PI * std::pow(sp.radius, 3);
  if (free) {
    std::vector<SphereResponse> resp(1);
    resp[0].mass = mass;
    resp[0].inertia = 0.4 * mass * sp.radius * sp.radius;
    resp[0].h = 0.5;
    bb.set_response(resp);
  }
  double vx = 0.0, fprev = -sp.hold, vsum = 0.0;
  std::vector<double> sigma(sp.fringe);
  for (int x = 0; x < sp.fringe; ++x) sigma[x] = sp.fringe_max * std::pow(std::sin(M_PI * (x + 0.5) / sp.fringe), 2);
  // After stream-collide (post-collision PDFs, before the halo exchange): f += sigma (f^eq(rho, U) - f).
  StepHooks fringe;
  fringe.after_stream = [&](Fluid &f) {
    for (Block &b : f.blocks())
      b.for_each_interior([&](int x, int, int, std::size_t n) {
        const int gx = b.offset().x + x;
        if (gx >= sp.fringe || b.type(n) != kLiquid) return;
        double rho = 0.0;
        for (int i = 0; i < d3q19::kQ; ++i) rho += b.f(i, n);
        for (int i = 0; i < d3q19::kQ; ++i)
          b.f(i, n) += sigma[gx] * (d3q19::feq(i, rho, r.u, 0.0, 0.0) - b.f(i, n));
      });
  };
  HookCoupling hook(fringe);
  LiquidStepper st(*fluid, Couplings{&bb, &hook});
  double prev = 0.0, sum = 0.0, side = 0.0;
  for (int k = 1; k <= sp.max_steps; ++k) {
    if (free) {    // x only: y, z and the rotation stay 0
      s[0].v[0] = vx + 0.5 * fprev / mass;
      s[0].x[0] += s[0].v[0];
      bb.set_spheres(s);
    }
    try {
      st.step();
    } catch (const UnstableError &) {
      r.finite = false;
      break;
    }
    const SphereLoad &ld = bb.loads()[0];
    if (free) {
      fprev = ld.force[0] - sp.hold;
      vx = s[0].v[0] + 0.5 * fprev / mass;
      vsum += vx;
    }
    sum += ld.force[0];
    side += std::hypot(ld.force[1], ld.force[2]);
    r.steps = k;
    if (k % sp.window) continue;
    const double mean = sum / sp.window;
    r.change = prev != 0.0 ? std::abs(mean / prev - 1.0) : 1.0;
    r.force = mean;
    r.lift = side / sum;
    r.v = vsum / sp.window;
    prev = mean;
    sum = side = vsum = 0.0;
    if (!std::isfinite(mean)) {
      r.finite = false;
      break;
    }
    if (r.change < sp.steady && k >= sp.min_steps) break;
  }
  double j = 0.0, m = 0.0;
  long long cells = 0, liquid = 0;
  fluid->for_each_cell([&](Int3 g, const CellSample &cs) {
    if (g.x < sp.fringe) return;
    ++cells;
    if (cs.type != kLiquid) return;
    ++liquid;
    j += cs.rho * cs.u[0];
    m += cs.rho;
  });
  // Steady: every section carries the same flux; its mean over the sections, per unit density
  // and section area, is the free stream the sphere meets.
  r.u_inf = j / (m / static_cast<double>(liquid)) / static_cast<double>(cells);
  return r;
}

}    // namespace lbfs::test
