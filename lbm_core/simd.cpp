#include "simd.h"

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace lbfs::simd {

namespace {

#if defined(LBFS_SIMD_MULTI)
// The best level this CPU and its operating system support (libgcc's __builtin_cpu_supports
// also checks that the OS saves the AVX / AVX-512 registers).
Level cpu_level()
{
  __builtin_cpu_init();
  if (__builtin_cpu_supports("x86-64-v4")) return kAvx512;
  if (__builtin_cpu_supports("x86-64-v3")) return kAvx2;
  return kBase;
}
#endif

Level highest_available()
{
#if defined(LBFS_SIMD_MULTI)
  return cpu_level();
#else
  return static_cast<Level>(LBFS_SIMD_LEVEL);
#endif
}

// LBFS_SIMD caps the level (to test or compare the narrower paths on a wider CPU).
Level initial_level()
{
  Level l = highest_available();
  const char *env = std::getenv("LBFS_SIMD");
  if (!env || !*env) return l;
  for (int k = 0; k < kLevels; ++k)
    if (std::strcmp(env, name(static_cast<Level>(k))) == 0) {
#if defined(LBFS_SIMD_MULTI)
      if (k < l) l = static_cast<Level>(k);
#else
      if (k != l)
        std::fprintf(stderr, "LBFS: LBFS_SIMD=%s ignored: this is a native build (%s only)\n", env,
                     name(l));
#endif
      return l;
    }
  std::fprintf(stderr, "LBFS: LBFS_SIMD=%s ignored (not base, avx2 or avx512); using %s\n", env,
               name(l));
  return l;
}

std::atomic<int> &current()
{
  static std::atomic<int> level{initial_level()};
  return level;
}

}    // namespace

const char *name(Level l)
{
  switch (l) {
    case kAvx512: return "avx512";
    case kAvx2: return "avx2";
    default: return "base";
  }
}

Level level() { return static_cast<Level>(current().load(std::memory_order_relaxed)); }

bool available(Level l)
{
#if defined(LBFS_SIMD_MULTI)
  return l >= kBase && l <= cpu_level();
#else
  return l == LBFS_SIMD_LEVEL;
#endif
}

bool set_level(Level l)
{
  if (!available(l)) return false;
  current().store(l, std::memory_order_relaxed);
  return true;
}

}    // namespace lbfs::simd
