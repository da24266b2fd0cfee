// LBFS: pair interactions of a dense frictional suspension, as pure functions.
//
// No LAMMPS here. The pair style `granular/suspension` and the fix `wall/suspension` convert
// LAMMPS arrays to these small value types, call `evaluate_pair` / `evaluate_wall` and scatter
// the result. Every formula is written out in docs/pair_granular_suspension.md; the check values
// are in tests/pair/test_suspension_kernels.cpp.
//
// Conventions (sphere 1 = LAMMPS atom i, sphere 2 = atom j):
//   d = x1 - x2, r = |d|, n = d / r points from 2 to 1, gap h = r - a1 - a2, overlap = -h;
//   u = v1 - v2; normal velocity v_n = u . n (< 0 when approaching);
//   f1 is the force on sphere 1, the force on sphere 2 is -f1; t1, t2 are the torques.
// For a wall, sphere 2 is a plane at rest and n is the plane's normal pointing into the box.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

// The per-pair functions are forced inline into the pair style's loop: called out of line,
// the 160-byte PairOutput is zeroed and returned through memory on every pair (perf showed
// that and the store-to-load stalls of its partial copies as a third of the pair time).
#if defined(__GNUC__)
#define LBFS_SUSP_INLINE inline __attribute__((always_inline))
#else
#define LBFS_SUSP_INLINE inline
#endif

namespace lbfs::suspension {

constexpr double kPi = 3.14159265358979323846;

struct Vec3 {
  double x = 0.0, y = 0.0, z = 0.0;
};
inline Vec3 operator+(const Vec3 &a, const Vec3 &b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3 operator-(const Vec3 &a, const Vec3 &b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3 operator-(const Vec3 &a) { return {-a.x, -a.y, -a.z}; }
inline Vec3 operator*(double s, const Vec3 &a) { return {s * a.x, s * a.y, s * a.z}; }
inline double dot(const Vec3 &a, const Vec3 &b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 cross(const Vec3 &a, const Vec3 &b)
{
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double norm(const Vec3 &a) { return std::sqrt(dot(a, a)); }
// part of a normal to the unit vector n
inline Vec3 tangential_part(const Vec3 &a, const Vec3 &n) { return a - dot(a, n) * n; }

// ------------------------------------------------------------------------------------------
// Sub-model registration table: one row per choice of each slot. The pair style and the wall
// fix parse keywords against it (`slot name coeff...`), so the table is the single list of
// what exists, how many coefficients each takes, how much history it keeps and whether it
// acts beyond contact (which decides the neighbour request).
// ------------------------------------------------------------------------------------------
enum class Slot { Normal, Damping, Tangential, Rolling, Lubrication, Repulsion };

struct SubModelInfo {
  Slot slot;
  const char *keyword;    // slot keyword in pair_coeff
  const char *name;       // model name ("" = the model takes its coefficients directly)
  int ncoeff;             // numeric coefficients after the name
  int history;            // doubles of per-contact history
  bool beyond_contact;    // acts at positive gaps
  const char *coeffs;     // names of the coefficients, for error messages and docs
};

inline constexpr SubModelInfo kSubModels[] = {
    {Slot::Normal, "normal", "hooke", 1, 0, false, "k_n"},
    {Slot::Normal, "normal", "hertz", 1, 0, false, "k_n"},
    {Slot::Damping, "damping", "none", 0, 0, false, ""},
    {Slot::Damping, "damping", "gamma", 1, 0, false, "gamma_n"},
    {Slot::Damping, "damping", "restitution", 1, 0, false, "e"},
    {Slot::Tangential, "tangential", "none", 0, 0, false, ""},
    {Slot::Tangential, "tangential", "linear_history", 3, 3, false, "k_t gamma_t mu"},
    {Slot::Rolling, "rolling", "none", 0, 0, false, ""},
    {Slot::Rolling, "rolling", "sds", 3, 3, false, "k_r gamma_r mu_r"},
    {Slot::Lubrication, "lubrication", "none", 0, 0, false, ""},
    {Slot::Lubrication, "lubrication", "jeffrey_onishi", 4, 0, true,
     "delta cut_n cut_t cut_r"},
    {Slot::Repulsion, "repulsion", "none", 0, 0, false, ""},
    {Slot::Repulsion, "repulsion", "screened", 3, 0, true, "F_R lambda cut"},
};

// index into kSubModels, or -1
inline int find_submodel(const char *keyword, const char *name)
{
  int i = 0;
  for (const auto &m : kSubModels) {
    if (std::strcmp(m.keyword, keyword) == 0 && std::strcmp(m.name, name) == 0) return i;
    ++i;
  }
  return -1;
}

// ------------------------------------------------------------------------------------------
// Normal contact: linear spring-dashpot (hooke) or Hertz, both with a linear dashpot.
//   hooke: F_n = k_n delta - gamma v_n
//   hertz: F_n = sqrt(a_eff delta) (k_n delta - gamma v_n),  a_eff = a1 a2 / (a1 + a2)
// gamma is either given ("gamma", force per velocity, one value for every pair as the authors
// use) or derived from a restitution coefficient e and the pair's effective mass (hooke only):
//   gamma = 2 sqrt(m_eff k_n) zeta,  zeta = -ln e / sqrt(pi^2 + ln^2 e),
// for which a binary collision ends (overlap back to zero) with v_out = e v_in exactly.
// ------------------------------------------------------------------------------------------
enum class NormalModel { Hooke, Hertz };
enum class DampingModel { None, Gamma, Restitution };

struct NormalParams {
  NormalModel model = NormalModel::Hooke;
  double kn = 0.0;
  DampingModel damping = DampingModel::None;
  double damp = 0.0;    // gamma_n (Gamma) or e (Restitution)
};

inline double restitution_damping_ratio(double e)
{
  if (e >= 1.0) return 0.0;
  if (e <= 0.0) return 1.0;
  const double le = std::log(e);
  return -le / std::sqrt(kPi * kPi + le * le);
}

inline double normal_damping_coefficient(const NormalParams &p, double meff)
{
  switch (p.damping) {
    case DampingModel::None:
      return 0.0;
    case DampingModel::Gamma:
      return p.damp;
    case DampingModel::Restitution:
      return 2.0 * std::sqrt(meff * p.kn) * restitution_damping_ratio(p.damp);
  }
  return 0.0;
}

struct NormalResult {
  double fn = 0.0;         // along n on sphere 1 (positive = repulsive), dashpot included
  double energy = 0.0;     // elastic energy stored in the spring
};

// overlap > 0 in contact; vn = u . n; a_eff = a1 a2/(a1 + a2) (a for a wall)
inline NormalResult normal_force(const NormalParams &p, double overlap, double vn, double a_eff,
                                 double meff)
{
  NormalResult out;
  if (overlap <= 0.0) return out;
  const double gamma = normal_damping_coefficient(p, meff);
  if (p.model == NormalModel::Hooke) {
    out.fn = p.kn * overlap - gamma * vn;
    out.energy = 0.5 * p.kn * overlap * overlap;
  } else {
    const double s = std::sqrt(a_eff * overlap);
    out.fn = s * (p.kn * overlap - gamma * vn);
    out.energy = 0.4 * p.kn * s * overlap * overlap;
  }
  return out;
}

// ------------------------------------------------------------------------------------------
// Tangential: linear spring with history xi (elastic displacement), optional dashpot, Coulomb
// cap |F_t| <= mu |F_n| (F_n the normal contact force, dashpot included). Each updating step:
// xi is projected onto the current tangent plane, then xi += v_t dt. On sliding the spring is
// rescaled so that it alone (with the dashpot) gives the capped force: xi = -(F_t + g v_t)/k_t.
// ------------------------------------------------------------------------------------------
struct TangentialParams {
  bool enabled = false;
  double kt = 0.0, gammat = 0.0, mu = 0.0;
};

struct TangentialResult {
  Vec3 force;            // on sphere 1
  bool sliding = false;
};

LBFS_SUSP_INLINE TangentialResult tangential_force(const TangentialParams &p, double *xi, const Vec3 &n,
                                         const Vec3 &vt, double fn_abs, double dt, bool update)
{
  TangentialResult out;
  if (!p.enabled) return out;
  double none[3] = {0.0, 0.0, 0.0};    // no history given: a fresh contact
  if (!xi) {
    xi = none;
    update = false;
  }
  Vec3 s{xi[0], xi[1], xi[2]};
  if (update) s = tangential_part(s, n) + dt * vt;
  Vec3 f = -(p.kt * s) - p.gammat * vt;
  const double fcap = p.mu * fn_abs;
  const double fmag = norm(f);
  if (fmag > fcap) {
    out.sliding = true;
    f = (fmag > 0.0) ? (fcap / fmag) * f : Vec3{};
    if (p.kt > 0.0) s = (-1.0 / p.kt) * (f + p.gammat * vt);
  }
  if (update) {
    xi[0] = s.x;
    xi[1] = s.y;
    xi[2] = s.z;
  }
  out.force = f;
  return out;
}

// ------------------------------------------------------------------------------------------
// Rolling resistance ("sds": spring-dashpot-slider on the rolling displacement), optional.
//   v_r = a_eff (w1 - w2) x n,  F_r = -k_r xi_r - g_r v_r capped at mu_r |F_n|,
//   torque t1 = a_eff n x F_r, t2 = -t1 (no net force).
// ------------------------------------------------------------------------------------------
struct RollingParams {
  bool enabled = false;
  double kr = 0.0, gammar = 0.0, mur = 0.0;
};

LBFS_SUSP_INLINE Vec3 rolling_torque(const RollingParams &p, double *xi, const Vec3 &n, const Vec3 &w1,
                           const Vec3 &w2, double a_eff, double fn_abs, double dt, bool update)
{
  if (!p.enabled) return {};
  TangentialParams tp;
  tp.enabled = true;
  tp.kt = p.kr;
  tp.gammat = p.gammar;
  tp.mu = p.mur;
  const Vec3 vr = a_eff * cross(w1 - w2, n);
  const TangentialResult r = tangential_force(tp, xi, n, vr, fn_abs, dt, update);
  return a_eff * cross(n, r.force);
}

// ------------------------------------------------------------------------------------------
// Lubrication: leading Jeffrey-Onishi terms for unequal spheres (beta = a2/a1,
// abar = (a1 + a2)/2, alpha = pi mu_f abar, B4 = (1 + beta)^4):
//   X_A   = 6 alpha 4 beta^2/B4 * S_N,           S_N = abar/h~ - abar/h_c  (subtracted)
//                                                S_N = abar/h~             (full, h < cut_n)
//   Y_A   = 6 alpha 8 beta (2 + beta + 2 beta^2)/(15 B4) * L_T
//   Y_B1  = 4 alpha abar (-4 beta (4 + beta))/(5 B4) * L_T
//   Y_B2  = 4 alpha abar 4 beta (4 beta^2 + beta)/(5 B4) * L_T
//   Y_C11 = 8 alpha abar^2 16 beta/(5 B4) * L_R,  Y_C12 = Y_C21 = ... 4 beta^2/(5 B4) * L_R,
//   Y_C22 = 8 alpha abar^2 16 beta^3/(5 B4) * L_R
// with L_m = ln(h_c/h~) (subtracted, h_c = max(h, cut_m)) or ln(abar/h~) (full, h < cut_m).
// Regularised gap h~ = max(h, delta) ("max", the authors') or max(h, 0) + delta ("shift",
// LF_DEM's xi -> xi + delta). In contact the terms stay on, saturated (contact on), or vanish
// (contact off). Every resistance is multiplied by `prefactor`.
//   F1 = -X_A (u.n) n - Y_A u_perp - Y_B1 (w1 x n) + Y_B2 (w2 x n),  F2 = -F1
//   T1 =  Y_B1 (u x n) - Y_C11 w1_perp - Y_C12 w2_perp
//   T2 = -Y_B2 (u x n) - Y_C21 w1_perp - Y_C22 w2_perp
// Sphere-plane (plane at rest): alpha = pi mu_f a, X_A = 6 alpha S_N (abar -> a),
//   Y_A = 6 alpha (8/15) L_T, Y_B1 = 4 alpha a (-1/5) L_T, Y_C11 = 8 alpha a^2 (2/5) L_R.
// ------------------------------------------------------------------------------------------
enum class LubForm { Subtracted, Full };
enum class LubRegularisation { Max, Shift };

struct LubricationParams {
  bool enabled = false;
  double delta = 1e-3;
  double cut_n = 0.67, cut_t = 0.5, cut_r = 0.43;
  LubForm form = LubForm::Subtracted;
  LubRegularisation reg = LubRegularisation::Max;
  bool in_contact = true;
  double prefactor = 1.0;
  double reach() const { return enabled ? std::max(cut_n, std::max(cut_t, cut_r)) : 0.0; }
};

struct LubricationResistances {
  double XA = 0.0, YA = 0.0, YB1 = 0.0, YB2 = 0.0;
  double YC11 = 0.0, YC12 = 0.0, YC21 = 0.0, YC22 = 0.0;
};

// the three gap functions S_N, L_T, L_R for length scale `ell` (abar or a)
struct LubricationGapTerms {
  double sn = 0.0, lt = 0.0, lr = 0.0;
};

// Per-model constants of the gap functions, derived once (pair init, fix init) so that the
// per-pair work is one reciprocal and one logarithm: in the subtracted form, for h < cut_m one
// has h_c = cut_m (or h_c = h~ = no contribution), so L_m = max(ln cut_m - ln h~, 0) with ln h~
// shared by the shear and rotation modes, and S_N = ell max(1/h~ - 1/cut_n, 0); both vanish
// exactly from the cutoff on, so no branch on the cutoffs is needed. The full form uses one
// ln(ell/h~) for both modes.
struct LubricationConstants {
  bool enabled = false, full = false, shift = false, in_contact = true;
  double delta = 1e-3, cut_n = 0.0, cut_t = 0.0, cut_r = 0.0;
  double inv_cut_n = 0.0, ln_cut_t = 0.0, ln_cut_r = 0.0;
  double alpha0 = 0.0;    // pi mu_f prefactor (alpha = alpha0 * abar, or alpha0 * a for a wall)
  double prefactor = 1.0;    // lubrication/prefactor (already in alpha0; for diagnostics)
  double reach = 0.0;
};

inline LubricationConstants lubrication_constants(const LubricationParams &p, double mu_f)
{
  LubricationConstants c;
  c.enabled = p.enabled;
  c.full = (p.form == LubForm::Full);
  c.shift = (p.reg == LubRegularisation::Shift);
  c.in_contact = p.in_contact;
  c.delta = p.delta;
  c.cut_n = p.cut_n;
  c.cut_t = p.cut_t;
  c.cut_r = p.cut_r;
  c.inv_cut_n = 1.0 / p.cut_n;
  c.ln_cut_t = std::log(p.cut_t);
  c.ln_cut_r = std::log(p.cut_r);
  c.alpha0 = kPi * mu_f * p.prefactor;
  c.prefactor = p.prefactor;
  c.reach = p.reach();
  return c;
}

// the libm functions: the scalar path, and the tests' reference for the vectorised block
struct StdMath {
  static double log(double x) { return std::log(x); }
  static double exp(double x) { return std::exp(x); }
};

// lubrication_gap_terms without branches, the logarithm from Math. GCC 12 does not vectorise
// a select on a loop-invariant bool, so the form and the regularisation are template
// parameters, and "off" is a lane-wise comparison h <= off_below (+inf: lubrication disabled,
// 0: lubrication/contact off, -inf: on everywhere).
template <class Math, bool FULL, bool SHIFT>
LBFS_SUSP_INLINE LubricationGapTerms lubrication_gap_terms_select(const LubricationConstants &c,
                                                                  double off_below, double ell,
                                                                  double h)
{
  const double ht = SHIFT ? std::max(h, 0.0) + c.delta : std::max(h, c.delta);
  const double inv_ht = 1.0 / ht;
  LubricationGapTerms g;
  if (!FULL) {
    const double l = Math::log(ht);
    g.sn = ell * std::max(inv_ht - c.inv_cut_n, 0.0);
    g.lt = std::max(c.ln_cut_t - l, 0.0);
    g.lr = std::max(c.ln_cut_r - l, 0.0);
  } else {
    const double l = Math::log(ell * inv_ht);
    g.sn = (h < c.cut_n) ? ell * inv_ht : 0.0;
    g.lt = (h < c.cut_t) ? l : 0.0;
    g.lr = (h < c.cut_r) ? l : 0.0;
  }
  const bool off = h <= off_below;
  g.sn = off ? 0.0 : g.sn;
  g.lt = off ? 0.0 : g.lt;
  g.lr = off ? 0.0 : g.lr;
  return g;
}

// the one implementation of S_N, L_T, L_R (see above): the branch-free form above with libm's
// logarithm, so the scalar path and the vectorised block compute the same operations
LBFS_SUSP_INLINE LubricationGapTerms lubrication_gap_terms(const LubricationConstants &c, double ell,
                                                           double h)
{
  if (!c.enabled) return LubricationGapTerms{};
  if (h <= 0.0 && !c.in_contact) return LubricationGapTerms{};
  constexpr double on = -std::numeric_limits<double>::infinity();    // "off" never holds
  if (c.full)
    return c.shift ? lubrication_gap_terms_select<StdMath, true, true>(c, on, ell, h)
                   : lubrication_gap_terms_select<StdMath, true, false>(c, on, ell, h);
  return c.shift ? lubrication_gap_terms_select<StdMath, false, true>(c, on, ell, h)
                 : lubrication_gap_terms_select<StdMath, false, false>(c, on, ell, h);
}

inline LubricationGapTerms lubrication_gap_terms(const LubricationParams &p, double ell, double h)
{
  return lubrication_gap_terms(lubrication_constants(p, 1.0), ell, h);
}

// The radius-dependent factors of the resistances (everything but the gap functions), for
// spheres a1, a2. With s = a1 + a2 every beta/B4 factor is a polynomial over s^4:
//   4 beta^2/B4 = 4 a1^2 a2^2/s^4,  beta (2 + beta + 2 beta^2)/B4 = a1 a2 (2a1^2 + a1a2 + 2a2^2)/s^4,
//   beta (4 + beta)/B4 = a1^2 a2 (4a1 + a2)/s^4,  beta (4 beta^2 + beta)/B4 = a1 a2^2 (a1 + 4a2)/s^4,
//   beta/B4 = a1^3 a2/s^4,  beta^2/B4 = a1^2 a2^2/s^4,  beta^3/B4 = a1 a2^3/s^4.
// X_A = xa S_N, Y_A = ya L_T, Y_B1 = yb1 L_T, Y_B2 = yb2 L_T, Y_C11 = yc11 L_R, ...
// Also abar and a_eff, which the contact needs. A pure function of (constants, a1, a2): the
// pair style caches it per type pair and recomputes it when the radii differ.
struct PairGeometry {
  double a1 = -1.0, a2 = -1.0;    // the radii it was computed for
  double abar = 0.0, aeff = 0.0;
  double xa = 0.0, ya = 0.0, yb1 = 0.0, yb2 = 0.0, yc11 = 0.0, yc12 = 0.0, yc22 = 0.0;
};

LBFS_SUSP_INLINE PairGeometry pair_geometry(const LubricationConstants &c, double a1, double a2)
{
  PairGeometry g;
  g.a1 = a1;
  g.a2 = a2;
  const double s = a1 + a2;
  g.abar = 0.5 * s;
  g.aeff = a1 * a2 / s;
  const double s2 = s * s;
  const double q = 1.0 / (s2 * s2);
  // the numeric factors folded and common products shared: in the vectorised block kernel
  // the multiplier ports are the bottleneck (36 multiplications here instead of ~55, and no
  // division by 15 or 5; the factors change by round-off only)
  const double base = c.alpha0 * g.abar * q;    // alpha/s^4
  const double b2 = base * g.abar;               // alpha abar/s^4
  const double a11 = a1 * a1, a22 = a2 * a2, a12 = a1 * a2;
  const double p22 = a12 * a12;    // a1^2 a2^2
  g.xa = (6.0 * 4.0) * base * p22;
  g.ya = (6.0 * 8.0 / 15.0) * base * a12 * (2.0 * (a11 + a22) + a12);
  g.yb1 = (-4.0 * 4.0 / 5.0) * b2 * a11 * a2 * (4.0 * a1 + a2);
  g.yb2 = (4.0 * 4.0 / 5.0) * b2 * a1 * a22 * (a1 + 4.0 * a2);
  const double cr = (8.0 / 5.0) * b2 * g.abar;    // 8 alpha abar^2/(5 s^4)
  g.yc11 = 16.0 * cr * a11 * a12;
  g.yc12 = 4.0 * cr * p22;
  g.yc22 = 16.0 * cr * a12 * a22;
  return g;
}

// sphere a against a plane (alpha = pi mu_f a p)
inline PairGeometry wall_geometry(const LubricationConstants &c, double a)
{
  PairGeometry g;
  g.a1 = a;
  g.a2 = 0.0;
  g.abar = a;
  g.aeff = a;
  const double alpha = c.alpha0 * a;
  g.xa = 6.0 * alpha;
  g.ya = 6.0 * alpha * (8.0 / 15.0);
  g.yb1 = 4.0 * alpha * a * (-1.0 / 5.0);
  g.yc11 = 8.0 * alpha * a * a * (2.0 / 5.0);
  return g;
}

LBFS_SUSP_INLINE LubricationResistances lubrication_resistances(const PairGeometry &geo,
                                                      const LubricationGapTerms &g)
{
  LubricationResistances r;
  r.XA = geo.xa * g.sn;
  r.YA = geo.ya * g.lt;
  r.YB1 = geo.yb1 * g.lt;
  r.YB2 = geo.yb2 * g.lt;
  r.YC11 = geo.yc11 * g.lr;
  r.YC12 = r.YC21 = geo.yc12 * g.lr;
  r.YC22 = geo.yc22 * g.lr;
  return r;
}

inline LubricationResistances lubrication_resistances(const LubricationParams &p, double mu_f,
                                                      double a1, double a2, double h)
{
  const LubricationConstants c = lubrication_constants(p, mu_f);
  const PairGeometry geo = pair_geometry(c, a1, a2);
  return lubrication_resistances(geo, lubrication_gap_terms(c, geo.abar, h));
}

inline LubricationResistances lubrication_resistances_wall(const LubricationParams &p,
                                                           double mu_f, double a, double h)
{
  const LubricationConstants c = lubrication_constants(p, mu_f);
  const PairGeometry geo = wall_geometry(c, a);
  return lubrication_resistances(geo, lubrication_gap_terms(c, a, h));
}

struct PairForces {
  Vec3 f1, t1, t2;
};

// u = v1 - v2, n from 2 to 1. For a wall pass w2 = 0 and resistances from the _wall variant.
LBFS_SUSP_INLINE PairForces lubrication_forces(const LubricationResistances &r, const Vec3 &n,
                                     const Vec3 &u, const Vec3 &w1, const Vec3 &w2)
{
  PairForces out;
  const Vec3 w1perp = tangential_part(w1, n);
  const Vec3 w2perp = tangential_part(w2, n);
  const Vec3 uxn = cross(u, n);
  // -X_A (u.n) n - Y_A u_perp - (Y_B1 w1 - Y_B2 w2) x n, with u_perp = u - (u.n) n expanded
  // and one cross product (fewer multiplications for the block kernel; round-off only)
  const double un = dot(u, n);
  out.f1 = ((r.YA - r.XA) * un) * n - r.YA * u - cross(r.YB1 * w1 - r.YB2 * w2, n);
  out.t1 = r.YB1 * uxn - r.YC11 * w1perp - r.YC12 * w2perp;
  out.t2 = -(r.YB2 * uxn) - r.YC21 * w1perp - r.YC22 * w2perp;
  return out;
}

// ------------------------------------------------------------------------------------------
// Screened (double-layer) repulsion along n: F_R exp(-h/lambda) for 0 < h < cut, F_R in
// contact. Its potential F_R lambda exp(-h/lambda) (h > 0), F_R (lambda - h) (h <= 0).
// ------------------------------------------------------------------------------------------
struct RepulsionParams {
  bool enabled = false;
  double fr = 0.0, lambda = 1.0, cut = 0.0;
  double reach() const { return enabled ? cut : 0.0; }
};

inline double repulsion_force(const RepulsionParams &p, double h)
{
  if (!p.enabled || h >= p.cut) return 0.0;
  return (h <= 0.0) ? p.fr : p.fr * std::exp(-h / p.lambda);
}

inline double repulsion_energy(const RepulsionParams &p, double h)
{
  if (!p.enabled || h >= p.cut) return 0.0;
  return (h <= 0.0) ? p.fr * (p.lambda - h) : p.fr * p.lambda * std::exp(-h / p.lambda);
}

// ------------------------------------------------------------------------------------------
// The whole model for one type pair, and the one place where the order of evaluation is
// written: repulsion, lubrication, then (in contact) normal, tangential, rolling.
// ------------------------------------------------------------------------------------------
struct PairModel {
  NormalParams normal;
  TangentialParams tangential;
  RollingParams rolling;
  LubricationParams lubrication;
  RepulsionParams repulsion;

  // how far beyond contact (gap) any sub-model acts
  double reach() const { return std::max(lubrication.reach(), repulsion.reach()); }
  bool beyond_contact() const { return reach() > 0.0; }
  // history layout: [0..2] tangential spring, [3..5] rolling spring (only with rolling)
  static constexpr int kHistory = 6;
  int history_size() const { return rolling.enabled ? 6 : 3; }
};

struct PairInput {
  double a1 = 0.0, a2 = 0.0;
  Vec3 d;            // x1 - x2
  Vec3 v1, v2, w1, w2;
  double meff = 0.0;    // m1 m2/(m1 + m2); m1 for a wall
};

struct PairOutput {
  Vec3 f1, t1, t2;
  double gap = 0.0;
  bool touching = false;
  double fn_contact = 0.0;    // normal contact force (dashpot included), along n
  Vec3 ft;                    // tangential contact force on 1
  double f_repulsion = 0.0;   // along n
  Vec3 f_lubrication;         // on 1
  double energy = 0.0;        // elastic normal + repulsion (conservative parts)
};

// zero the history of an open contact: 3 doubles (tangential), 3 more when rolling is on
inline void reset_history(const PairModel &m, double *history)
{
  if (!history) return;
  const int nh = m.rolling.enabled ? 6 : 3;
  for (int k = 0; k < nh; ++k) history[k] = 0.0;
}

// ------------------------------------------------------------------------------------------
// Everything of a PairModel that does not depend on the radii, derived once per type pair
// (pair init_one, fix init) together with the viscosity: the lubrication constants above, the
// restitution damping ratio (one log and sqrt per type pair instead of per contact), the reach.
// evaluate_pair/evaluate_wall below take these; the PairModel overloads build them per call.
// ------------------------------------------------------------------------------------------
struct PairConstants {
  NormalParams normal;
  double zeta = 0.0;           // damping ratio of DampingModel::Restitution
  TangentialParams tangential;
  RollingParams rolling;
  LubricationConstants lubrication;
  RepulsionParams repulsion;
  double inv_lambda = 0.0;     // 1/lambda of the repulsion
  double reach = 0.0;          // PairModel::reach()
  int nhist = 3;               // doubles of history this model uses (reset_history)
};

inline PairConstants pair_constants(const PairModel &m, double mu_f)
{
  PairConstants c;
  c.normal = m.normal;
  if (m.normal.damping == DampingModel::Restitution)
    c.zeta = restitution_damping_ratio(m.normal.damp);
  c.tangential = m.tangential;
  c.rolling = m.rolling;
  c.lubrication = lubrication_constants(m.lubrication, mu_f);
  c.repulsion = m.repulsion;
  c.inv_lambda = 1.0 / m.repulsion.lambda;
  c.reach = m.reach();
  c.nhist = m.rolling.enabled ? 6 : 3;
  return c;
}

// the damping coefficient of one contact (normal_damping_coefficient with zeta precomputed)
LBFS_SUSP_INLINE double contact_damping(const PairConstants &c, double meff)
{
  switch (c.normal.damping) {
    case DampingModel::None:
      return 0.0;
    case DampingModel::Gamma:
      return c.normal.damp;
    case DampingModel::Restitution:
      return 2.0 * std::sqrt(meff * c.normal.kn) * c.zeta;
  }
  return 0.0;
}

LBFS_SUSP_INLINE void reset_history(const PairConstants &c, double *history)
{
  if (!history) return;
  // unrolled by hand: a loop over the run-time length becomes a memset call per pair
  history[0] = history[1] = history[2] = 0.0;
  if (c.nhist == 6) history[3] = history[4] = history[5] = 0.0;
}

// repulsion force along n and its potential
LBFS_SUSP_INLINE double repulsion_force_energy(const RepulsionParams &p, double inv_lambda, double h,
                                              double &energy)
{
  if (!p.enabled || h >= p.cut) return 0.0;
  if (h <= 0.0) {
    energy += p.fr * (p.lambda - h);
    return p.fr;
  }
  const double f = p.fr * std::exp(-h * inv_lambda);
  energy += f * p.lambda;    // F_R lambda exp(-h/lambda) without a second exp
  return f;
}

// The contact part (h < 0) shared by pairs and walls: normal, tangential, rolling. u is the
// relative velocity, vt that of the contact points, a1/a2 the lever arms (a2 = 0 for a wall).
LBFS_SUSP_INLINE void contact_forces(const PairConstants &c, PairOutput &out, double overlap,
                           const Vec3 &n, const Vec3 &u, const Vec3 &vt, const Vec3 &w1,
                           const Vec3 &w2, double a1, double a2, double a_eff, double meff,
                           double *history, double dt, bool update)
{
  out.touching = true;
  const double vn = dot(u, n);
  const double gamma = contact_damping(c, meff);
  double fn, energy;
  if (c.normal.model == NormalModel::Hooke) {
    fn = c.normal.kn * overlap - gamma * vn;
    energy = 0.5 * c.normal.kn * overlap * overlap;
  } else {
    const double s = std::sqrt(a_eff * overlap);
    fn = s * (c.normal.kn * overlap - gamma * vn);
    energy = 0.4 * c.normal.kn * s * overlap * overlap;
  }
  out.fn_contact = fn;
  out.energy += energy;
  out.f1 = out.f1 + fn * n;
  const double fn_abs = std::fabs(fn);

  const TangentialResult tr = tangential_force(c.tangential, history, n, vt, fn_abs, dt, update);
  out.ft = tr.force;
  out.f1 = out.f1 + tr.force;
  const Vec3 ftxn = cross(tr.force, n);
  out.t1 = out.t1 + a1 * ftxn;
  out.t2 = out.t2 + a2 * ftxn;

  if (c.rolling.enabled) {
    const Vec3 tr1 = rolling_torque(c.rolling, history ? history + 3 : nullptr, n, w1, w2, a_eff,
                                    fn_abs, dt, update);
    out.t1 = out.t1 + tr1;
    out.t2 = out.t2 - tr1;
  }
}

// history: 3 doubles, or PairModel::kHistory = 6 when rolling is on; evaluate_pair zeroes it
// when it finds no contact. history may be null when tangential and rolling are off.
// geo = pair_geometry(c.lubrication, in.a1, in.a2) (or a cached copy of it).
LBFS_SUSP_INLINE PairOutput evaluate_pair(const PairConstants &c, const PairGeometry &geo,
                                const PairInput &in, double *history, double dt, bool update)
{
  PairOutput out;
  const double r = norm(in.d);
  const Vec3 n = (1.0 / r) * in.d;
  const double h = r - in.a1 - in.a2;
  out.gap = h;
  const Vec3 u = in.v1 - in.v2;

  if (c.repulsion.enabled) {
    out.f_repulsion = repulsion_force_energy(c.repulsion, c.inv_lambda, h, out.energy);
    out.f1 = out.f_repulsion * n;
  }
  if (c.lubrication.enabled) {
    const LubricationResistances res =
        lubrication_resistances(geo, lubrication_gap_terms(c.lubrication, geo.abar, h));
    const PairForces lf = lubrication_forces(res, n, u, in.w1, in.w2);
    out.f_lubrication = lf.f1;
    out.f1 = out.f1 + lf.f1;
    out.t1 = lf.t1;
    out.t2 = lf.t2;
  }
  if (h >= 0.0) {
    reset_history(c, history);
    return out;
  }
  // relative velocity of the contact points (contact point of 1 at -a1 n, of 2 at +a2 n)
  const Vec3 vt = tangential_part(u, n) - cross(in.a1 * in.w1 + in.a2 * in.w2, n);
  contact_forces(c, out, -h, n, u, vt, in.w1, in.w2, in.a1, in.a2, geo.aeff, in.meff, history,
                 dt, update);
  return out;
}

inline PairOutput evaluate_pair(const PairModel &m, const PairInput &in, double mu_f,
                                double *history, double dt, bool update)
{
  const PairConstants c = pair_constants(m, mu_f);
  return evaluate_pair(c, pair_geometry(c.lubrication, in.a1, in.a2), in, history, dt, update);
}

// Sphere against a plane at rest. n = unit normal of the plane pointing towards the sphere,
// h = distance of the centre from the plane minus a. in.a2, in.v2, in.w2 are ignored.
// geo = wall_geometry(c.lubrication, in.a1).
LBFS_SUSP_INLINE PairOutput evaluate_wall(const PairConstants &c, const PairGeometry &geo,
                                const PairInput &in, const Vec3 &n, double h, double *history,
                                double dt, bool update)
{
  PairOutput out;
  out.gap = h;
  const Vec3 u = in.v1;
  const Vec3 zero{};
  if (c.repulsion.enabled) {
    out.f_repulsion = repulsion_force_energy(c.repulsion, c.inv_lambda, h, out.energy);
    out.f1 = out.f_repulsion * n;
  }
  if (c.lubrication.enabled) {
    const LubricationResistances res =
        lubrication_resistances(geo, lubrication_gap_terms(c.lubrication, in.a1, h));
    const PairForces lf = lubrication_forces(res, n, u, in.w1, zero);
    out.f_lubrication = lf.f1;
    out.f1 = out.f1 + lf.f1;
    out.t1 = lf.t1;
  }
  if (h >= 0.0) {
    reset_history(c, history);
    return out;
  }
  const Vec3 vt = tangential_part(u, n) - cross(in.a1 * in.w1, n);
  contact_forces(c, out, -h, n, u, vt, in.w1, zero, in.a1, 0.0, in.a1, in.meff, history, dt,
                 update);
  out.t2 = Vec3{};
  return out;
}

inline PairOutput evaluate_wall(const PairModel &m, const PairInput &in, const Vec3 &n, double h,
                                double mu_f, double *history, double dt, bool update)
{
  const PairConstants c = pair_constants(m, mu_f);
  return evaluate_wall(c, wall_geometry(c.lubrication, in.a1), in, n, h, history, dt, update);
}

// ------------------------------------------------------------------------------------------
// The blocked path of the pair style: its data (AtomArrays, PairBlock) here, the vector kernel
// (evaluate_block, compiled once per SIMD level) in suspension_block.h; complete_block_pair adds
// the contact part of a touching pair exactly as evaluate_pair does.
// ------------------------------------------------------------------------------------------

// The per-atom arrays a block reads, flat (LAMMPS's x[0], v[0], omega[0], radius).
struct AtomArrays {
  const double *x = nullptr, *v = nullptr, *omega = nullptr, *radius = nullptr;
};

// Pairs of one block: the two atoms of each pair (inputs, filled by the caller) and, per pair,
// the gap h, the beyond-contact force f on atom i and the torques t1, t2 (repulsion +
// lubrication: what evaluate_pair has before the contact part) and the repulsion energy
// (outputs, structure of arrays). The caller stores the atoms and d = x_i - x_j of each pair
// (five stores); the kernel stages the velocities and spins itself (stage_block_inputs).
struct PairBlock {
  static constexpr int kSize = 64;
  alignas(64) int i[kSize], j[kSize];
  // d = x_i - x_j (input): the caller has it from its distance check, and three stores
  // there are cheaper than six gathers of x here
  alignas(64) double dx[kSize], dy[kSize], dz[kSize];
  // u = v_i - v_j, omega_i, omega_j: filled by stage_block_inputs at the start of
  // evaluate_block, so that its vector loop reads them contiguously
  alignas(64) double ux[kSize], uy[kSize], uz[kSize];
  alignas(64) double w1x[kSize], w1y[kSize], w1z[kSize], w2x[kSize], w2y[kSize], w2z[kSize];
  alignas(64) double h[kSize];
  alignas(64) double fx[kSize], fy[kSize], fz[kSize];
  alignas(64) double t1x[kSize], t1y[kSize], t1z[kSize], t2x[kSize], t2y[kSize], t2z[kSize];
  alignas(64) double energy[kSize];
};

// the inputs of pair (i, j) as evaluate_pair sees them (PairInput without meff)
struct BlockPairInput {
  Vec3 d, u, w1, w2;
  double a1, a2;
};
LBFS_SUSP_INLINE BlockPairInput block_pair_input(const AtomArrays &at, const PairBlock &b,
                                                 int p)
{
  BlockPairInput in;
  in.d = {b.dx[p], b.dy[p], b.dz[p]};
  in.u = {b.ux[p], b.uy[p], b.uz[p]};
  in.w1 = {b.w1x[p], b.w1y[p], b.w1z[p]};
  in.w2 = {b.w2x[p], b.w2y[p], b.w2z[p]};
  in.a1 = at.radius[b.i[p]];
  in.a2 = at.radius[b.j[p]];
  return in;
}

// Pair p of an evaluated block, completed as evaluate_pair completes it: the history reset
// when open, the contact part (normal, tangential, rolling) when touching. c = the pair's own
// constants (the contact part may differ between type pairs of one block); meff as in
// PairInput (only the restitution dashpot reads it).
LBFS_SUSP_INLINE PairOutput complete_block_pair(const PairConstants &c, const AtomArrays &at,
                                                const PairBlock &b, int p, double meff,
                                                double *history, double dt, bool update)
{
  PairOutput out;
  out.f1 = {b.fx[p], b.fy[p], b.fz[p]};
  out.t1 = {b.t1x[p], b.t1y[p], b.t1z[p]};
  out.t2 = {b.t2x[p], b.t2y[p], b.t2z[p]};
  out.energy = b.energy[p];
  const double h = b.h[p];
  out.gap = h;
  if (h >= 0.0) {
    reset_history(c, history);
    return out;
  }
  // n as the kernel computed it (same operations, so the same bits)
  const BlockPairInput in = block_pair_input(at, b, p);
  const Vec3 n = (1.0 / norm(in.d)) * in.d;
  const Vec3 vt = tangential_part(in.u, n) - cross(in.a1 * in.w1 + in.a2 * in.w2, n);
  const double aeff = in.a1 * in.a2 / (in.a1 + in.a2);    // as pair_geometry computes it
  contact_forces(c, out, -h, n, in.u, vt, in.w1, in.w2, in.a1, in.a2, aeff, meff, history, dt,
                 update);
  return out;
}

// Do two type pairs share what evaluate_block reads? (Then their pairs may share a block.)
inline bool same_block_constants(const PairConstants &a, const PairConstants &b)
{
  const LubricationConstants &x = a.lubrication, &y = b.lubrication;
  return x.enabled == y.enabled && x.full == y.full && x.shift == y.shift &&
      x.in_contact == y.in_contact && x.delta == y.delta && x.cut_n == y.cut_n &&
      x.cut_t == y.cut_t && x.cut_r == y.cut_r && x.inv_cut_n == y.inv_cut_n &&
      x.ln_cut_t == y.ln_cut_t && x.ln_cut_r == y.ln_cut_r && x.alpha0 == y.alpha0 &&
      a.repulsion.enabled == b.repulsion.enabled && a.repulsion.fr == b.repulsion.fr &&
      a.repulsion.lambda == b.repulsion.lambda && a.repulsion.cut == b.repulsion.cut &&
      a.inv_lambda == b.inv_lambda;
}

// ------------------------------------------------------------------------------------------
// Explicit-integration stability of one pair (docs/pair_granular_suspension.md, "Stability").
// LAMMPS's velocity Verlet evaluates the forces with the half-step velocities, so a linear
// spring k and dashpot c on the reduced mass m_eff advance the relative motion by the matrix
// [[1, 1], [-K, 1 - C - K]] per step (K = k dt^2/m_eff, C = c dt/m_eff), which is stable
// (Jury) iff C < 2 and K + 2C < 4, i.e. iff S = K/4 + C/2 < 1. Two worst states are taken:
//   in contact: k = contact normal stiffness, c = contact dashpot + lubrication squeeze
//               (saturated at h~ = delta; only with lubrication/contact on);
//   just outside contact (0 < h -> 0): k = repulsion stiffness F_R/lambda, c = the saturated
//               squeeze resistance X_A(h~ = delta).
// Hertz is linearised at an overlap of 10 % of a_eff. The tangential spring acts on the
// reduced mass of sliding with rotation, (2/7) m_eff for solid spheres.
// ------------------------------------------------------------------------------------------
struct StabilityNumbers {
  double c_lub = 0.0;          // X_A(delta) dt / m_eff (saturated squeeze)
  double c_contact = 0.0;      // gamma dt / m_eff (contact dashpot)
  double w_contact = 0.0;      // omega dt of the normal contact spring
  double w_tangential = 0.0;   // omega dt of the tangential spring
  double w_repulsion = 0.0;    // omega dt of the repulsion at contact, sqrt(F_R/lambda/m_eff) dt
  double s = 0.0;              // max(K/4 + C/2) over the two states: < 1 stable (isolated pair)
};

// saturated squeeze resistance X_A at h~ = delta (both regularisations reach it at h = 0)
inline double saturated_squeeze(const LubricationConstants &c, const PairGeometry &geo)
{
  if (!c.enabled) return 0.0;
  LubricationConstants cc = c;
  cc.in_contact = true;
  return geo.xa * lubrication_gap_terms(cc, geo.abar, 0.0).sn;
}

// geo = pair_geometry(c.lubrication, a1, a2) (or wall_geometry(c.lubrication, a));
// meff = m1 m2/(m1 + m2) (m1 for a wall)
inline StabilityNumbers stability_numbers(const PairConstants &c, const PairGeometry &geo,
                                          double meff, double dt)
{
  StabilityNumbers out;
  if (!(meff > 0.0) || !(dt > 0.0)) return out;
  out.c_lub = saturated_squeeze(c.lubrication, geo) * dt / meff;
  double kc = c.normal.kn, gc = contact_damping(c, meff);
  if (c.normal.model == NormalModel::Hertz) {
    const double s = std::sqrt(geo.aeff * 0.1 * geo.aeff);
    kc = 1.5 * c.normal.kn * s;
    gc *= s;
  }
  out.c_contact = gc * dt / meff;
  out.w_contact = std::sqrt(kc / meff) * dt;
  if (c.tangential.enabled) out.w_tangential = std::sqrt(3.5 * c.tangential.kt / meff) * dt;
  if (c.repulsion.enabled && c.repulsion.lambda > 0.0)
    out.w_repulsion = std::sqrt(c.repulsion.fr / c.repulsion.lambda / meff) * dt;
  const double lub_in_contact = c.lubrication.in_contact ? out.c_lub : 0.0;
  const double s_contact = 0.25 * out.w_contact * out.w_contact +
      0.5 * (out.c_contact + lub_in_contact);
  const double s_tangential = 0.25 * out.w_tangential * out.w_tangential;
  const double s_near = 0.25 * out.w_repulsion * out.w_repulsion + 0.5 * out.c_lub;
  out.s = std::max(std::max(s_contact, s_tangential), s_near);
  return out;
}

}    // namespace lbfs::suspension
