// lbm_core benchmark (c) of issue 3: a closed no-slip tank with a free surface, N direct-forced
// spheres (bidisperse radii, random non-overlapping, under the surface) and one bounce-back
// impactor crossing the surface at constant speed. Measures STREAM triad and the MLUPS of the
// whole coupled step (FreeSurfaceStepper with MovingSpheres + DirectForcing as before_stream
// hooks) in the same run; prints MLUPS / (bandwidth / 304 B) and the time split
// fluid step / direct forcing / bounce-back (re-voxelisation + momentum exchange).
// Usage: particles_bench [--tank 192x192x192] [--surface 150] [--n 2000] [--radii 5,6]
//                        [--impactor-radius 10] [--impactor-speed 0.03] [--steps 20]
//                        [--threads 1,2] [--repeat R] [--precision double|float]
// --repeat R: then R times the direct forcing's passes alone on the last step's state, the
// spheres given a rigid motion and a previous motion (so the interior-fluid sums run too): the
// best time of before_stream and of after_stream (min over R: robust to a loaded machine).

#include "bench_common.h"

#include "lbm_core/free_surface_stepper.h"
#include "lbm_core/particles_direct_forcing.h"
#include "lbm_core/particles_moving_spheres.h"

#include <omp.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using namespace lbfs;
using lbfs_bench::Clock;

namespace {

using lbfs_bench::seconds_since;
using lbfs_bench::stream_triad_gbs;

double cpu_seconds()
{
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

std::string load_average()
{
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

struct Config {
  Int3 tank{192, 192, 192};
  int surface = 150;    // liquid for z < surface
  int n = 2000;
  double r1 = 5.0, r2 = 6.0;
  double imp_radius = 10.0, imp_speed = 0.03;
  int steps = 20;
  int repeat = 0;
  std::vector<int> threads;
  PdfPrecision precision = PdfPrecision::kDouble;
};

// Random sequential insertion of n spheres (half radius r1, half r2), no overlap, fully inside
// the liquid below the impactor's reach, at least one cell from the walls. Fixed seed.
std::vector<SphereState> make_suspension(const Config &cfg, double zmax)
{
  std::mt19937_64 rng(12345);
  std::vector<SphereState> s;
  s.reserve(cfg.n);
  // Cell list for the overlap test (cell size >= 2 r2).
  const double h = 2.0 * cfg.r2;
  const int gx = static_cast<int>(cfg.tank.x / h) + 1, gy = static_cast<int>(cfg.tank.y / h) + 1,
            gz = static_cast<int>(cfg.tank.z / h) + 1;
  std::vector<std::vector<int>> grid(static_cast<std::size_t>(gx) * gy * gz);
  long long tries = 0;
  for (int k = 0; k < cfg.n; ++k) {
    const double r = k % 2 == 0 ? cfg.r1 : cfg.r2;
    std::uniform_real_distribution<double> ux(r + 1.0, cfg.tank.x - 2.0 - r), uy(r + 1.0, cfg.tank.y - 2.0 - r),
        uz(r + 1.0, zmax - r);
    for (;;) {
      if (++tries > 200LL * cfg.n) throw Error("particles_bench: could not place the suspension (too dense)");
      SphereState p;
      p.x[0] = ux(rng);
      p.x[1] = uy(rng);
      p.x[2] = uz(rng);
      p.radius = r;
      const int cx = static_cast<int>(p.x[0] / h), cy = static_cast<int>(p.x[1] / h), cz = static_cast<int>(p.x[2] / h);
      bool ok = true;
      for (int z = std::max(0, cz - 1); ok && z <= std::min(gz - 1, cz + 1); ++z)
        for (int y = std::max(0, cy - 1); ok && y <= std::min(gy - 1, cy + 1); ++y)
          for (int x = std::max(0, cx - 1); ok && x <= std::min(gx - 1, cx + 1); ++x)
            for (int q : grid[(static_cast<std::size_t>(z) * gy + y) * gx + x]) {
              double d2 = 0.0;
              for (int d = 0; d < 3; ++d) d2 += (p.x[d] - s[q].x[d]) * (p.x[d] - s[q].x[d]);
              const double rr = p.radius + s[q].radius;
              if (d2 < rr * rr) {
                ok = false;
                break;
              }
            }
      if (!ok) continue;
      grid[(static_cast<std::size_t>(cz) * gy + cy) * gx + cx].push_back(k);
      s.push_back(p);
      break;
    }
  }
  return s;
}

void run(const Config &cfg, int threads)
{
  omp_set_num_threads(threads);
  const double bw = stream_triad_gbs(std::size_t(1) << 26);    // 3 x 512 MiB
  const bool fl = cfg.precision == PdfPrecision::kFloat;
  const double bytes = fl ? 152.0 : 304.0;    // 19 values read and written per update
  const double bound = bw * 1e9 / bytes / 1e6;
  std::printf("[%d thread%s] STREAM triad %.2f GB/s -> D3Q19 %s bound %.1f MLUPS (%.0f B/update)\n", threads,
              threads > 1 ? "s" : "", bw, fl ? "float" : "double", bound, bytes);

  FluidParams p;
  p.precision = cfg.precision;
  p.tau = 0.6;
  p.gravity = {0.0, 0.0, -1e-5};
  DomainSpec dom;
  dom.size = cfg.tank;
  dom.faces = {FaceType::kNoSlip, FaceType::kNoSlip, FaceType::kNoSlip,
               FaceType::kNoSlip, FaceType::kNoSlip, FaceType::kNoSlip};
  const auto t_setup = Clock::now();
  auto fluid = Fluid::make_local(dom, p);
  const double g = p.rho0 * p.gravity[2];
  fluid->initialize([&](Int3 c) {
    CellInit ci;
    ci.type = c.z < cfg.surface ? kLiquid : kGas;
    ci.rho = 1.0 - 3.0 * g * (cfg.surface - c.z);    // hydrostatic, c_s^2 = 1/3
    return ci;
  });

  // Impactor: centre on the tank axis, starting one radius above... crossing the surface plane.
  SphereState imp;
  imp.x[0] = 0.5 * cfg.tank.x;
  imp.x[1] = 0.5 * cfg.tank.y;
  imp.x[2] = cfg.surface + 0.3 * cfg.imp_radius;
  imp.v[2] = -cfg.imp_speed;
  imp.radius = cfg.imp_radius;
  const double zmax = imp.x[2] - cfg.imp_radius - cfg.imp_speed * (cfg.steps + 10) - 2.0;
  const std::vector<SphereState> parts = make_suspension(cfg, zmax);
  double solid = 0.0;
  for (const SphereState &q : parts) solid += 4.0 / 3.0 * M_PI * q.radius * q.radius * q.radius;
  const double vliq = static_cast<double>(cfg.tank.x) * cfg.tank.y * cfg.surface;

  MovingSpheres impactor(*fluid);
  DirectForcing suspension(*fluid);
  impactor.set_spheres(&imp, 1);
  impactor.place(*fluid);
  suspension.set_particles(parts);
  double t_bb = 0.0, t_df = 0.0;
  StepHooks hooks;
  hooks.before_stream = [&](Fluid &f) {
    const auto t0 = Clock::now();
    impactor.before_stream(f);
    const auto t1 = Clock::now();
    suspension.before_stream(f);
    t_bb += std::chrono::duration<double>(t1 - t0).count();
    t_df += seconds_since(t1);
  };
  // The forcing itself runs inside the kernel (counted as fluid step); after_stream sums loads.
  hooks.after_stream = [&](Fluid &f) {
    const auto t0 = Clock::now();
    suspension.after_stream(f);
    t_df += seconds_since(t0);
  };
  FreeSurfaceStepper st(*fluid, {}, hooks);
  std::printf("  tank %dx%dx%d (%.2f M cells), liquid below z = %d, %d spheres a = %.0f/%.0f (phi = %.3f of the "
              "liquid, centres z <= %.1f), impactor a = %.0f at %.3f cells/step; set-up %.1f s\n",
              cfg.tank.x, cfg.tank.y, cfg.tank.z, cfg.tank.volume() / 1e6, cfg.surface, cfg.n, cfg.r1, cfg.r2,
              solid / vliq, zmax, cfg.imp_radius, cfg.imp_speed, seconds_since(t_setup));

  auto advance = [&]() {
    imp.x[2] -= cfg.imp_speed;
    impactor.set_spheres(&imp, 1);
    suspension.set_particles(parts);
    st.step();
  };
  for (int s = 0; s < 2; ++s) advance();    // warm-up
  t_bb = t_df = 0.0;
  const auto t0 = Clock::now();
  const double c0 = cpu_seconds();
  for (int s = 0; s < cfg.steps; ++s) advance();
  const double wall = seconds_since(t0), cpu = cpu_seconds() - c0;
  const double work = static_cast<double>(cfg.tank.volume()) * cfg.steps / 1e6;
  const double mlups = work / wall;
  const double t_fluid = wall - t_bb - t_df;
  const double ms = 1e3 / cfg.steps;
  std::printf("  (c) coupled step: %.1f MLUPS (all cells) = %.1f %% of the bound (%.1f MLUPS per CPU-s per "
              "thread); %.1f ms/step\n",
              mlups, 100.0 * mlups / bound, work / (cpu / threads), wall * ms);
  std::printf("      split per step: fluid step %.1f ms (%.0f %%), direct forcing %.1f ms (%.0f %%), bounce-back "
              "re-voxelisation + loads %.1f ms (%.0f %%)\n",
              t_fluid * ms, 100.0 * t_fluid / wall, t_df * ms, 100.0 * t_df / wall, t_bb * ms,
              100.0 * t_bb / wall);
  const DirectForcingStats &ds = suspension.stats();
  std::printf("      direct forcing: %lld liquid + %lld interface nodes, %lld skipped, %lld particles outside "
              "liquid; impactor: %lld links, %lld covered / %lld uncovered; %lld interface cells; mass drift "
              "%.1e\n",
              ds.nodes_liquid, ds.nodes_interface, ds.nodes_skipped, ds.particles_outside_liquid,
              impactor.stats().links, impactor.stats().covered, impactor.stats().uncovered,
              st.stats().n_interface, std::abs(st.stats().mass / st.initial_mass() - 1.0));
  const double nodes = static_cast<double>(ds.nodes_liquid + ds.nodes_interface + ds.nodes_skipped);
  std::printf("      direct-forcing storage %.1f MB = %.1f B per lattice cell, %.1f B per node (slots, pool, spans)\n",
              suspension.bytes(*fluid) / 1e6, suspension.bytes(*fluid) / static_cast<double>(cfg.tank.volume()),
              suspension.bytes(*fluid) / std::max(nodes, 1.0));
  double fz = 0.0;
  for (const SphereLoad &l : suspension.loads()) fz += l.force[2];
  // Weighted sum of every particle's force and torque, to full precision: equal checksums
  // before and after a change mean the loads did not change (to the last bit, in practice).
  double check = 0.0;
  for (std::size_t k = 0; k < suspension.loads().size(); ++k)
    for (int d = 0; d < 3; ++d)
      check += (k + 1.0) * (d + 1.0) * (suspension.loads()[k].force[d] + 7.0 * suspension.loads()[k].torque[d]);
  std::printf("      impactor F = (%.3e, %.3e, %.3e); suspension sum Fz = %.3e; loads checksum %.17e\n",
              impactor.loads()[0].force[0], impactor.loads()[0].force[1], impactor.loads()[0].force[2], fz, check);
  if (cfg.repeat < 1) return;
  std::vector<SphereState> moving = parts;
  for (std::size_t k = 0; k < moving.size(); ++k) {
    moving[k].v = Eigen::Vector3d(1e-3, -2e-3, 3e-3) * std::cos(0.1 * k);
    moving[k].omega = Eigen::Vector3d(-2e-4, 1e-4, 3e-4) * std::sin(0.1 * k);
  }
  double best_before = 1e30, best_after = 1e30;
  for (int r = 0; r < cfg.repeat; ++r) {
    suspension.set_particles(moving);
    suspension.set_previous_motion(parts);
    const auto a0 = Clock::now();
    suspension.before_stream(*fluid);
    const auto a1 = Clock::now();
    suspension.after_stream(*fluid);    // on the slots' A and B (no kernel between): timing only
    best_after = std::min(best_after, seconds_since(a1));
    best_before = std::min(best_before, std::chrono::duration<double>(a1 - a0).count());
  }
  std::printf("      direct forcing alone, best of %d: before_stream %.2f ms, after_stream %.2f ms\n", cfg.repeat,
              1e3 * best_before, 1e3 * best_after);
}

}    // namespace

int main(int argc, char **argv)
{
  Config cfg;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    auto next = [&]() { return lbfs_bench::option_value(k, argc, argv); };
    if (a == "--tank") {
      const std::string v = next();
      if (std::sscanf(v.c_str(), "%dx%dx%d", &cfg.tank.x, &cfg.tank.y, &cfg.tank.z) != 3) {
        std::fprintf(stderr, "--tank wants NXxNYxNZ\n");
        return 2;
      }
    } else if (a == "--surface") {
      cfg.surface = std::stoi(next());
    } else if (a == "--n") {
      cfg.n = std::stoi(next());
    } else if (a == "--radii") {
      const std::string v = next();
      if (std::sscanf(v.c_str(), "%lf,%lf", &cfg.r1, &cfg.r2) != 2) {
        std::fprintf(stderr, "--radii wants R1,R2\n");
        return 2;
      }
    } else if (a == "--impactor-radius") {
      cfg.imp_radius = std::stod(next());
    } else if (a == "--impactor-speed") {
      cfg.imp_speed = std::stod(next());
    } else if (a == "--steps") {
      cfg.steps = std::stoi(next());
    } else if (a == "--precision") {
      const std::string v = next();
      if (v != "double" && v != "float") {
        std::fprintf(stderr, "--precision wants double or float\n");
        return 2;
      }
      cfg.precision = v == "float" ? PdfPrecision::kFloat : PdfPrecision::kDouble;
    } else if (a == "--repeat") {
      cfg.repeat = std::stoi(next());
    } else if (a == "--threads") {
      std::stringstream ss(next());
      std::string item;
      while (std::getline(ss, item, ',')) cfg.threads.push_back(std::stoi(item));
    } else {
      std::fprintf(stderr,
                   "usage: particles_bench [--tank NXxNYxNZ] [--surface Z] [--n N] [--radii R1,R2] "
                   "[--impactor-radius R] [--impactor-speed U] [--steps S] [--threads 1,2] [--repeat R] "
                   "[--precision double|float]\n");
      return 2;
    }
  }
  // the impactor starts 0.3 radii above the surface and must fit below the lid
  if (cfg.tank.x < 8 || cfg.tank.y < 8 || cfg.tank.z < 8 || cfg.surface < 1 ||
      cfg.surface + 1.3 * cfg.imp_radius >= cfg.tank.z - 1 || cfg.n < 0 || cfg.steps < 1 || cfg.repeat < 0 ||
      !(cfg.r1 > 0.0 && cfg.r2 > 0.0 && cfg.imp_radius > 0.0)) {
    std::fprintf(stderr,
                 "particles_bench: need a tank of at least 8^3, 1 <= surface with surface + "
                 "1.3 impactor radius below the lid, n >= 0, steps >= 1, positive radii\n");
    return 2;
  }
  const int max_threads = omp_get_max_threads();
  if (cfg.threads.empty()) {
    cfg.threads.push_back(1);
    if (max_threads > 1) cfg.threads.push_back(max_threads);
  }
  std::printf("particles_bench: up to %d OpenMP threads; load average before: %s\n", max_threads,
              load_average().c_str());
  try {
    for (int t : cfg.threads) run(cfg, t);
  } catch (const Error &e) {
    std::fprintf(stderr, "particles_bench: %s\n", e.what());
    return 1;
  }
  std::printf("load average after: %s\n", load_average().c_str());
  return 0;
}
