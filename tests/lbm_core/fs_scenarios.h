#pragma once
// Free-surface set-ups shared by the default and the long tests.

#include "lbm_core/free_surface_stepper.h"
#include "test_util.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

namespace lbfs::test {

// Martin & Moyce (1952), a = 2.25 in: (T, Z) with T = t sqrt(2g/a), Z = front / a (fluid.md).
inline double martin_moyce_z(double t)
{
  static const double tt[] = {0.832, 1.219, 1.997, 2.547, 3.345, 4.034, 4.418, 5.091};
  static const double zz[] = {1.217, 1.474, 2.292, 2.995, 4.134, 4.944, 5.881, 6.980};
  for (int k = 0; k < 7; ++k)
    if (t <= tt[k + 1]) return zz[k] + (zz[k + 1] - zz[k]) * (t - tt[k]) / (tt[k + 1] - tt[k]);
  return zz[7];
}

struct DamBreakResult {
  std::vector<double> t, z;    // dimensionless time and front position
  double mass_drift = 0.0;     // max |M - M0| / M0
  int steps = 0;
};

// Quasi-2D dam break: column a wide, 2a high, against the -x wall of a tank 6a long.
// Lattice: g chosen so that sqrt(2 g a) = vscale (front speed ~ 1.4 vscale).
inline DamBreakResult dam_break(int a, double tau, double vscale, double t_end, Int3 parts = {1, 1, 1},
                                PdfPrecision precision = PdfPrecision::kDouble)
{
  FluidParams p;
  p.tau = tau;
  p.precision = precision;
  const double g = vscale * vscale / (2.0 * a);
  p.gravity = {0.0, 0.0, -g};
  const int nx = 6 * a, nz = 2 * a + a / 2;
  auto fluid = Fluid::make_local(box(nx, 1, nz, FaceType::kNoSlip, FaceType::kPeriodic, FaceType::kNoSlip), p, parts);
  fluid->initialize([&](Int3 c) {
    CellInit ci;
    ci.type = (c.x < a && c.z < 2 * a) ? kLiquid : kGas;
    ci.rho = 1.0 + 3.0 * g * (2 * a - c.z - 0.5);
    return ci;
  });
  FreeSurfaceStepper st(*fluid);
  DamBreakResult r;
  const double m0 = st.initial_mass();
  const double tscale = std::sqrt(2.0 * g / a);
  const int steps = static_cast<int>(t_end / tscale);
  r.steps = steps;
  for (int s = 1; s <= steps; ++s) {
    st.step();
    r.mass_drift = std::max(r.mass_drift, std::abs(st.stats().mass - m0) / m0);
    if (s % 10) continue;
    // Front on the bottom row: the liquid is contiguous from the wall (at x = -1/2), so the
    // front distance is the summed fill of the row.
    double front = 0.0;
    for (int x = 0; x < nx; ++x) front += std::clamp(fluid->sample({x, 0, 0}).fill, 0.0, 1.0);
    r.t.push_back(s * tscale);
    r.z.push_back(front / a);
  }
  return r;
}

}    // namespace lbfs::test
