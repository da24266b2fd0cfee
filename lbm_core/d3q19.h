#pragma once
// D3Q19 lattice constants. Directions come in opposite pairs (2k-1, 2k) so that the TRT
// collision and bounce-back can work pair-wise without a lookup table.

#include <array>

namespace lbfs {
namespace d3q19 {

constexpr int kQ = 19;
constexpr int kCx[kQ] = {0, 1, -1, 0, 0, 0, 0, 1, -1, 1, -1, 1, -1, 1, -1, 0, 0, 0, 0};
constexpr int kCy[kQ] = {0, 0, 0, 1, -1, 0, 0, 1, -1, -1, 1, 0, 0, 0, 0, 1, -1, 1, -1};
constexpr int kCz[kQ] = {0, 0, 0, 0, 0, 1, -1, 0, 0, 0, 0, 1, -1, -1, 1, 1, -1, -1, 1};
constexpr double kW[kQ] = {1.0 / 3,  1.0 / 18, 1.0 / 18, 1.0 / 18, 1.0 / 18, 1.0 / 18, 1.0 / 18,
                           1.0 / 36, 1.0 / 36, 1.0 / 36, 1.0 / 36, 1.0 / 36, 1.0 / 36, 1.0 / 36,
                           1.0 / 36, 1.0 / 36, 1.0 / 36, 1.0 / 36, 1.0 / 36};
constexpr int opposite(int i) { return i == 0 ? 0 : ((i & 1) ? i + 1 : i - 1); }

// Equilibrium, second order in u.
inline double feq(int i, double rho, double ux, double uy, double uz)
{
  const double cu = kCx[i] * ux + kCy[i] * uy + kCz[i] * uz;
  const double uu = ux * ux + uy * uy + uz * uz;
  return kW[i] * rho * (1.0 + 3.0 * cu + 4.5 * cu * cu - 1.5 * uu);
}

}    // namespace d3q19
}    // namespace lbfs
