// lbm_core benchmark: STREAM triad bandwidth, then MLUPS of
//  (a) a periodic liquid box (LiquidStepper), (b) a closed tank with a sloshing free surface
//  (FreeSurfaceStepper); prints MLUPS / (bandwidth / 304 B), the fraction of the memory bound.
// Usage: lbm_bench [--n 128] [--steps 40] [--tank 128x64x64] [--tank-steps 40] [--precision double|float]
// (float: the bound is bandwidth / 152 B.)

#include "bench_common.h"

#include "lbm_core/free_surface_stepper.h"
#include "lbm_core/liquid_stepper.h"

#include <omp.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

using namespace lbfs;
using lbfs_bench::Clock;

namespace {

using lbfs_bench::seconds_since;
using lbfs_bench::stream_triad_gbs;

DomainSpec make_box(Int3 size, FaceType f)
{
  DomainSpec d;
  d.size = size;
  d.faces = {f, f, f, f, f, f};
  return d;
}

double cpu_seconds()
{
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

struct Rate {
  double wall = 0.0;    // MLUPS by wall clock
  double cpu = 0.0;     // MLUPS per CPU-second of this process / threads (shows contention)
};

// LiquidStepper::advance runs pairs of steps in place where it can (the periodic box);
// the free-surface stepper has step() only.
inline void run(LiquidStepper &st, int steps) { st.advance(steps); }
inline void run(FreeSurfaceStepper &st, int steps)
{
  for (int s = 0; s < steps; ++s) st.step();
}

template <class Stepper> Rate mlups(Stepper &st, int steps, long long cells, int threads)
{
  run(st, 4);    // warm-up: page faults, caches
  const auto t0 = Clock::now();
  const double c0 = cpu_seconds();
  run(st, steps);
  const double wall = seconds_since(t0), cpu = cpu_seconds() - c0;
  const double work = static_cast<double>(cells) * steps / 1e6;
  return {work / wall, work / (cpu / threads)};
}

std::string load_average()
{
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

}    // namespace

int main(int argc, char **argv)
{
  int n = 128, steps = 40, tank_steps = 40;
  Int3 tank{128, 64, 64};
  PdfPrecision precision = PdfPrecision::kDouble;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    auto next = [&]() { return lbfs_bench::option_value(k, argc, argv); };
    if (a == "--n")
      n = std::stoi(next());
    else if (a == "--steps")
      steps = std::stoi(next());
    else if (a == "--tank-steps")
      tank_steps = std::stoi(next());
    else if (a == "--precision") {
      const std::string v = next();
      if (v != "double" && v != "float") {
        std::fprintf(stderr, "--precision wants double or float\n");
        return 2;
      }
      precision = v == "float" ? PdfPrecision::kFloat : PdfPrecision::kDouble;
    } else if (a == "--tank") {
      const std::string v = next();
      if (std::sscanf(v.c_str(), "%dx%dx%d", &tank.x, &tank.y, &tank.z) != 3) {
        std::fprintf(stderr, "--tank wants NXxNYxNZ\n");
        return 2;
      }
    } else {
      std::fprintf(stderr, "usage: lbm_bench [--n N] [--steps S] [--tank NXxNYxNZ] [--tank-steps S] "
                           "[--precision double|float]\n");
      return 2;
    }
  }
  if (n < 8 || steps < 1 || tank_steps < 1 || tank.x < 8 || tank.y < 8 || tank.z < 8) {
    std::fprintf(stderr, "lbm_bench: need --n >= 8, a tank of at least 8^3, steps >= 1\n");
    return 2;
  }
  const int max_threads = omp_get_max_threads();
  std::printf("lbm_bench: up to %d OpenMP threads; load average before: %s\n", max_threads,
              load_average().c_str());
  try {
    for (int threads = 1; threads <= max_threads; threads = threads == max_threads ? threads + 1 : std::min(2 * threads, max_threads)) {
      omp_set_num_threads(threads);
      const double bw = stream_triad_gbs(std::size_t(1) << 26);    // 3 x 512 MiB
      const bool fl = precision == PdfPrecision::kFloat;
      const double bytes = fl ? 152.0 : 304.0;    // 19 values read and written per update
      const double bound = bw * 1e9 / bytes / 1e6;
      std::printf("[%d thread%s] STREAM triad %.2f GB/s -> D3Q19 %s bound %.1f MLUPS (%.0f B/update)\n",
                  threads, threads > 1 ? "s" : "", bw, fl ? "float" : "double", bound, bytes);
      FluidParams p;
      p.tau = 0.6;
      p.precision = precision;
      {
        auto fluid = Fluid::make_local(make_box({n, n, n}, FaceType::kPeriodic), p);
        fluid->initialize([](Int3 c) {
          CellInit ci;
          ci.u = {0.01 * std::sin(0.05 * c.z), 0.0, 0.0};
          return ci;
        });
        LiquidStepper st(*fluid);
        const Rate r = mlups(st, steps, Int3{n, n, n}.volume(), threads);
        std::printf("  (a) periodic %d^3 liquid box, TRT (LiquidStepper::advance, in-place pairs: %s): %.1f MLUPS = "
                    "%.1f %% of the bound (%.1f MLUPS per CPU-second per thread)\n",
                    n, pair_step_applies(fluid->blocks()[0]) ? "yes" : "no", r.wall, 100.0 * r.wall / bound, r.cpu);
      }
      {
        p.gravity = {0.0, 0.0, -1e-4};
        auto fluid = Fluid::make_local(make_box(tank, FaceType::kNoSlip), p);
        fluid->initialize([&](Int3 c) {
          CellInit ci;
          ci.type = c.z < tank.z / 2 + 0.2 * (c.x - tank.x / 2) ? kLiquid : kGas;
          return ci;
        });
        FreeSurfaceStepper st(*fluid);
        const Rate r = mlups(st, tank_steps, tank.volume(), threads);
        std::printf("  (b) closed tank %dx%dx%d, sloshing free surface: %.1f MLUPS (all cells) = %.1f %% "
                    "of the bound (%.1f per CPU-s per thread); %lld interface cells, mass drift %.1e\n",
                    tank.x, tank.y, tank.z, r.wall, 100.0 * r.wall / bound, r.cpu, st.stats().n_interface,
                    std::abs(st.stats().mass / st.initial_mass() - 1.0));
      }
    }
  } catch (const Error &e) {
    std::fprintf(stderr, "lbm_bench: %s\n", e.what());
    return 1;
  }
  std::printf("load average after: %s\n", load_average().c_str());
  return 0;
}
