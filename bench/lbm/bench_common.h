#pragma once
// Shared by the lbm_core benchmarks: wall-clock timing and the STREAM-triad bandwidth that
// MLUPS are compared with (bound = bandwidth / 304 B per D3Q19 update).

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace lbfs_bench {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point t0)
{
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// STREAM triad a = b + s c over arrays far larger than the caches; best of 10 repeats.
// Counts 24 B per element (STREAM's convention: no write-allocate traffic).
inline double stream_triad_gbs(std::size_t n)
{
  std::vector<double> a(n), b(n), c(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    a[i] = 0.0;
    b[i] = 1.0;
    c[i] = 2.0;
  }
  double best = 1e30;
  for (int r = 0; r < 10; ++r) {
    const auto t0 = Clock::now();
    double *pa = a.data();
    const double *pb = b.data(), *pc = c.data();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) pa[i] = pb[i] + 3.0 * pc[i];
    best = std::min(best, seconds_since(t0));
  }
  if (a[n / 2] != 7.0) std::printf("stream check failed\n");
  return 24.0 * static_cast<double>(n) / best / 1e9;
}

// the value of command-line option argv[k] (k moves on to it); exits 2 naming the option
// when it is missing
inline std::string option_value(int &k, int argc, char **argv)
{
  if (k + 1 >= argc) {
    std::fprintf(stderr, "missing value after %s\n", argv[k]);
    std::exit(2);
  }
  return std::string(argv[++k]);
}

}  // namespace lbfs_bench
