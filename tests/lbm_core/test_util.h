#pragma once
// Helpers shared by the lbm_core tests.

#include "lbm_core/fluid.h"

#include <cmath>

namespace lbfs::test {

inline DomainSpec box(int nx, int ny, int nz, FaceType x, FaceType y, FaceType z)
{
  DomainSpec d;
  d.size = {nx, ny, nz};
  d.faces = {x, x, y, y, z, z};
  return d;
}

}    // namespace lbfs::test
