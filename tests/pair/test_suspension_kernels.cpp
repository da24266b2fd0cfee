// Analytic tests of plugin/suspension_kernels.h and the block kernel (no LAMMPS).
// Expectations: the check values of shared/reference/suspension-model.md (their closed forms
// to 1e-12 relative, the printed decimals to half a unit of their last digit, which is below
// 1e-6 relative for all but the shear values), conservation laws and the analytic linear
// spring-dashpot collision.
#include "suspension_block_simd.h"
#include "suspension_kernels.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

using namespace lbfs::suspension;

namespace {

constexpr double kPiL = kPi;

LubricationParams authors_lubrication(LubForm form)
{
  LubricationParams p;
  p.enabled = true;
  p.delta = 1e-3;
  p.cut_n = 0.67;
  p.cut_t = 0.5;
  p.cut_r = 0.43;
  p.form = form;
  return p;
}

// relative closeness helper
::testing::AssertionResult near_rel(double got, double want, double rel)
{
  if (std::fabs(got - want) <= rel * std::fabs(want)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "got " << got << " want " << want << " rel err " << std::fabs(got - want) / std::fabs(want)
         << " > " << rel;
}

// the authors' contact constants: k_n = 4000, k_t = 0.2 k_n, gamma = sqrt(mbar k_n) with mbar
// the mass of a particle of the mean radius 1.1 (rho = 1), mu = 1
PairModel authors_contact()
{
  PairModel m;
  m.normal.model = NormalModel::Hooke;
  m.normal.kn = 4000.0;
  m.normal.damping = DampingModel::Gamma;
  const double mbar = 4.0 / 3.0 * kPiL * 1.1 * 1.1 * 1.1;
  m.normal.damp = std::sqrt(mbar * 4000.0);
  m.tangential.enabled = true;
  m.tangential.kt = 800.0;
  m.tangential.gammat = 0.0;
  m.tangential.mu = 1.0;
  return m;
}

}    // namespace

// ---------------------------------------------------------------- lubrication scalars

TEST(SuspensionLubrication, SqueezeEqualSpheres)
{
  const auto sub = lubrication_resistances(authors_lubrication(LubForm::Subtracted), 1.0, 1, 1, 0.01);
  const auto full = lubrication_resistances(authors_lubrication(LubForm::Full), 1.0, 1, 1, 0.01);
  EXPECT_TRUE(near_rel(full.XA, 1.5 * kPiL / 0.01, 1e-12));
  EXPECT_TRUE(near_rel(sub.XA, 1.5 * kPiL * (100.0 - 1.0 / 0.67), 1e-12));
  EXPECT_NEAR(full.XA, 471.2389, 0.5e-4);
  EXPECT_NEAR(sub.XA, 464.2055, 0.5e-4);
}

TEST(SuspensionLubrication, SqueezeUnequalSpheres)
{
  const auto sub = lubrication_resistances(authors_lubrication(LubForm::Subtracted), 1.0, 1, 1.2, 0.01);
  const auto full = lubrication_resistances(authors_lubrication(LubForm::Full), 1.0, 1, 1.2, 0.01);
  // equivalent form 6 pi mu a1 2 beta^2/(1+beta)^3 (1/xi - 1/xi_c), xi = h/abar
  const double beta = 1.2, abar = 1.1;
  const double pre = 6.0 * kPiL * 2.0 * beta * beta / std::pow(1.0 + beta, 3);
  EXPECT_TRUE(near_rel(full.XA, pre * abar / 0.01, 1e-12));
  EXPECT_TRUE(near_rel(sub.XA, pre * (abar / 0.01 - abar / 0.67), 1e-12));
  EXPECT_NEAR(full.XA, 560.8132, 0.5e-4);
  EXPECT_NEAR(sub.XA, 552.4429, 0.5e-4);
}

TEST(SuspensionLubrication, ShearEqualSpheres)
{
  const auto sub = lubrication_resistances(authors_lubrication(LubForm::Subtracted), 1.0, 1, 1, 0.01);
  const auto full = lubrication_resistances(authors_lubrication(LubForm::Full), 1.0, 1, 1, 0.01);
  EXPECT_TRUE(near_rel(full.YA, kPiL * std::log(100.0), 1e-12));
  EXPECT_TRUE(near_rel(sub.YA, kPiL * std::log(50.0), 1e-12));
  EXPECT_NEAR(full.YA, 14.4676, 0.5e-4);
  EXPECT_NEAR(sub.YA, 12.2900, 0.5e-4);
}

TEST(SuspensionLubrication, SphereWallSqueeze)
{
  const auto sub = lubrication_resistances_wall(authors_lubrication(LubForm::Subtracted), 1.0, 1, 0.01);
  const auto full = lubrication_resistances_wall(authors_lubrication(LubForm::Full), 1.0, 1, 0.01);
  EXPECT_TRUE(near_rel(full.XA, 6.0 * kPiL / 0.01, 1e-12));
  EXPECT_NEAR(full.XA, 1884.96, 0.5e-2);
  EXPECT_NEAR(sub.XA, 1856.822, 0.5e-3);
}

TEST(SuspensionLubrication, SphereWallIsLargeSphereLimit)
{
  // a plane is the limit a2 -> infinity of the sphere-sphere resistances
  const auto p = authors_lubrication(LubForm::Subtracted);
  const auto w = lubrication_resistances_wall(p, 1.0, 1.0, 0.02);
  const auto s = lubrication_resistances(p, 1.0, 1.0, 1e7, 0.02);
  // the sphere-sphere form with abar ~ a2/2 puts abar into the cutoff subtraction of X_A only
  // through abar/h~ - abar/h_c, identical in ratio; the limits agree to O(1/beta)
  EXPECT_TRUE(near_rel(s.XA, w.XA, 1e-6));
  EXPECT_TRUE(near_rel(s.YA, w.YA, 1e-6));
  EXPECT_TRUE(near_rel(s.YB1, w.YB1, 1e-6));
  EXPECT_TRUE(near_rel(s.YC11, w.YC11, 1e-6));
}

TEST(SuspensionLubrication, SubtractedFormVanishesContinuouslyAtCutoffs)
{
  const auto p = authors_lubrication(LubForm::Subtracted);
  auto at = [&](double h) { return lubrication_resistances(p, 1.0, 1.0, 1.2, h); };
  EXPECT_EQ(at(0.67).XA, 0.0);
  EXPECT_EQ(at(0.5).YA, 0.0);
  EXPECT_EQ(at(0.43).YC11, 0.0);
  EXPECT_GT(at(0.669).XA, 0.0);
  EXPECT_LT(at(0.669).XA, 1e-2 * at(0.3).XA);
  EXPECT_EQ(at(0.7).XA + at(0.7).YA + at(0.7).YC22, 0.0);
  // saturated at delta in contact (authors): same value for every h <= delta
  EXPECT_DOUBLE_EQ(at(-0.05).XA, at(1e-3).XA);
  auto off = p;
  off.in_contact = false;
  EXPECT_EQ(lubrication_resistances(off, 1.0, 1.0, 1.2, -0.05).XA, 0.0);
}

TEST(SuspensionLubrication, FullFormHardCutoffAndShift)
{
  auto p = authors_lubrication(LubForm::Full);
  p.cut_n = p.cut_t = p.cut_r = 0.5;
  p.reg = LubRegularisation::Shift;
  const auto r = lubrication_resistances(p, 1.0, 1.0, 1.0, 0.01);
  EXPECT_TRUE(near_rel(r.XA, 1.5 * kPiL / 0.011, 1e-12));    // xi -> xi + delta
  EXPECT_EQ(lubrication_resistances(p, 1.0, 1.0, 1.0, 0.5).XA, 0.0);
  EXPECT_GT(lubrication_resistances(p, 1.0, 1.0, 1.0, 0.499).XA, 1.5 * kPiL / 0.6);
}

TEST(SuspensionLubrication, PrefactorScalesEverything)
{
  auto p = authors_lubrication(LubForm::Subtracted);
  const auto a = lubrication_resistances(p, 1.0, 1.0, 1.2, 0.05);
  p.prefactor = 1e-3;
  const auto b = lubrication_resistances(p, 2.0, 1.0, 1.2, 0.05);    // and linear in mu_f
  EXPECT_TRUE(near_rel(b.XA, 2e-3 * a.XA, 1e-12));
  EXPECT_TRUE(near_rel(b.YB2, 2e-3 * a.YB2, 1e-12));
  EXPECT_TRUE(near_rel(b.YC22, 2e-3 * a.YC22, 1e-12));
}

// ---------------------------------------------------------------- lubrication vectors

namespace {
PairOutput vector_case(double a2)
{
  PairModel m;
  m.lubrication = authors_lubrication(LubForm::Subtracted);
  PairInput in;
  in.a1 = 1.0;
  in.a2 = a2;
  in.d = {1.0 + a2 + 0.01, 0.0, 0.0};    // sphere 2 at (-(a1 + a2 + 0.01), 0, 0)
  in.v1 = {1.0, 1.0, 0.0};
  in.w1 = {0.0, 0.0, -1.0};
  in.meff = 1.0;
  double hist[PairModel::kHistory] = {};
  return evaluate_pair(m, in, 1.0, hist, 1e-3, true);
}
}    // namespace

TEST(SuspensionLubrication, VectorCaseEqualSpheres)
{
  const PairOutput o = vector_case(1.0);
  EXPECT_NEAR(o.f1.x, -464.2055, 0.5e-4);
  EXPECT_NEAR(o.f1.y, -24.5800, 0.5e-4);
  EXPECT_EQ(o.f1.z, 0.0);
  EXPECT_NEAR(o.t1.z, 31.1958, 0.5e-4);
  EXPECT_NEAR(o.t2.z, 17.0164, 0.5e-4);
  EXPECT_EQ(o.t1.x, 0.0);
  EXPECT_EQ(o.t1.y, 0.0);
  // closed forms: F1y = -2 pi ln 50; T1z = pi ln 50 + (8 pi/5) ln 43; T2z = pi ln 50 + (2pi/5) ln 43
  EXPECT_TRUE(near_rel(o.f1.y, -2.0 * kPiL * std::log(50.0), 1e-12));
  EXPECT_TRUE(near_rel(o.t1.z, kPiL * std::log(50.0) + 1.6 * kPiL * std::log(43.0), 1e-12));
  EXPECT_TRUE(near_rel(o.t2.z, kPiL * std::log(50.0) + 0.4 * kPiL * std::log(43.0), 1e-12));
}

TEST(SuspensionLubrication, VectorCaseUnequalSpheres)
{
  const PairOutput o = vector_case(1.2);
  EXPECT_NEAR(o.f1.x, -552.4429, 0.5e-4);
  EXPECT_NEAR(o.f1.y, -26.1497, 0.5e-4);
  EXPECT_NEAR(o.t1.z, 33.3005, 0.5e-4);
  EXPECT_NEAR(o.t2.z, 23.1536, 0.5e-4);
}

TEST(SuspensionLubrication, SeparatingPairIsAttracted)
{
  PairModel m;
  m.lubrication = authors_lubrication(LubForm::Subtracted);
  PairInput in;
  in.a1 = 1.0;
  in.a2 = 1.2;
  in.d = {0.0, 0.0, 2.25};
  in.v1 = {0.0, 0.0, 0.3};    // moving away from sphere 2
  const PairOutput o = evaluate_pair(m, in, 1.0, nullptr, 1e-3, false);
  EXPECT_LT(o.f1.z, 0.0);
  in.v1 = {0.0, 0.0, -0.3};
  EXPECT_GT(evaluate_pair(m, in, 1.0, nullptr, 1e-3, false).f1.z, 0.0);
}

// ---------------------------------------------------------------- contact

TEST(SuspensionContact, AuthorsNormalForce)
{
  const PairModel m = authors_contact();
  const double mbar = 4.0 / 3.0 * kPiL * std::pow(1.1, 3);
  const NormalResult r = normal_force(m.normal, 0.01, -0.1, 0.5, 1.0);
  EXPECT_TRUE(near_rel(r.fn, 40.0 + 0.1 * std::sqrt(mbar * 4000.0), 1e-12));
  EXPECT_NEAR(r.fn, 54.934, 0.5e-3);
}

TEST(SuspensionContact, TangentialSticksBelowCap)
{
  const PairModel m = authors_contact();
  double xi[3] = {0.0, 0.02, 0.0};
  const Vec3 n{1.0, 0.0, 0.0};
  const TangentialResult t = tangential_force(m.tangential, xi, n, {}, 54.934, 1e-3, true);
  EXPECT_FALSE(t.sliding);
  EXPECT_NEAR(t.force.y, -16.0, 1e-12);
  EXPECT_NEAR(xi[1], 0.02, 1e-15);
}

TEST(SuspensionContact, TangentialCappedAndSpringRescaled)
{
  const PairModel m = authors_contact();
  const double fn = normal_force(m.normal, 0.01, -0.1, 0.5, 1.0).fn;
  double xi[3] = {0.0, 0.1, 0.0};
  const Vec3 n{1.0, 0.0, 0.0};
  const TangentialResult t = tangential_force(m.tangential, xi, n, {}, fn, 1e-3, true);
  EXPECT_TRUE(t.sliding);
  EXPECT_TRUE(near_rel(-t.force.y, fn, 1e-12));
  EXPECT_NEAR(-t.force.y, 54.934, 0.5e-3);
  EXPECT_TRUE(near_rel(xi[1], fn / 800.0, 1e-12));
  EXPECT_NEAR(xi[1], 0.06867, 0.5e-5);
}

TEST(SuspensionContact, CoulombSlidingThreshold)
{
  // spring loaded by steady sliding: |F_t| = k_t s until s = mu F_n / k_t, then constant
  TangentialParams p;
  p.enabled = true;
  p.kt = 800.0;
  p.mu = 0.5;
  const double fn = 100.0, dt = 1e-4, vt = 0.21;
  const double s_star = p.mu * fn / p.kt;    // 0.0625
  double xi[3] = {};
  const Vec3 n{0.0, 0.0, 1.0};
  int first_slide = -1;
  for (int step = 1; step <= 6000; ++step) {
    const TangentialResult t = tangential_force(p, xi, n, {vt, 0.0, 0.0}, fn, dt, true);
    const double s = step * vt * dt;
    if (s <= s_star * (1 - 1e-9)) {
      ASSERT_FALSE(t.sliding) << "step " << step;
      ASSERT_NEAR(t.force.x, -p.kt * s, 1e-9);
    } else if (s > s_star * (1 + 1e-9)) {
      if (first_slide < 0) first_slide = step;
      ASSERT_TRUE(t.sliding) << "step " << step;
      ASSERT_NEAR(t.force.x, -p.mu * fn, 1e-9);
      ASSERT_NEAR(xi[0], s_star, 1e-12);
    }
  }
  EXPECT_EQ(first_slide, static_cast<int>(std::floor(s_star / (vt * dt))) + 1);
}

TEST(SuspensionContact, SpringProjectedOntoNewTangentPlane)
{
  TangentialParams p;
  p.enabled = true;
  p.kt = 1.0;
  p.mu = 1e9;
  double xi[3] = {0.3, 0.4, 0.0};
  const Vec3 n{1.0, 0.0, 0.0};    // the contact normal turned onto x
  tangential_force(p, xi, n, {}, 1.0, 1e-3, true);
  EXPECT_EQ(xi[0], 0.0);
  EXPECT_DOUBLE_EQ(xi[1], 0.4);
}

TEST(SuspensionContact, HistoryResetWhenContactOpens)
{
  PairModel m = authors_contact();
  PairInput in;
  in.a1 = in.a2 = 1.0;
  in.d = {2.001, 0.0, 0.0};
  double hist[PairModel::kHistory] = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6};
  const PairOutput o = evaluate_pair(m, in, 1.0, hist, 1e-3, true);
  EXPECT_FALSE(o.touching);
  // without rolling only the tangential spring exists (3 doubles); the rest is not touched
  for (int k = 0; k < 3; ++k) EXPECT_EQ(hist[k], 0.0);
  EXPECT_EQ(hist[3], 0.4);
  m.rolling.enabled = true;
  m.rolling.kr = 1.0;
  evaluate_pair(m, in, 1.0, hist, 1e-3, true);
  for (double v : hist) EXPECT_EQ(v, 0.0);
}

TEST(SuspensionContact, HertzScalesWithSqrtOverlap)
{
  NormalParams p;
  p.model = NormalModel::Hertz;
  p.kn = 1000.0;
  const double f1 = normal_force(p, 0.01, 0.0, 0.5, 1.0).fn;
  const double f2 = normal_force(p, 0.04, 0.0, 0.5, 1.0).fn;
  EXPECT_TRUE(near_rel(f1, 1000.0 * std::sqrt(0.5 * 0.01) * 0.01, 1e-12));
  EXPECT_TRUE(near_rel(f2 / f1, 8.0, 1e-12));
}

TEST(SuspensionContact, RollingResistsRelativeRotation)
{
  PairModel m;
  m.normal.kn = 1000.0;
  m.rolling.enabled = true;
  m.rolling.kr = 100.0;
  m.rolling.mur = 0.1;
  PairInput in;
  in.a1 = in.a2 = 1.0;
  in.d = {1.99, 0.0, 0.0};
  in.w1 = {0.0, 0.0, 1.0};
  double hist[PairModel::kHistory] = {};
  PairOutput o;
  for (int s = 0; s < 10; ++s) o = evaluate_pair(m, in, 1.0, hist, 1e-3, true);
  EXPECT_LT(o.t1.z, 0.0);                      // opposes w1
  EXPECT_DOUBLE_EQ(o.t2.z, -o.t1.z);           // pure couple
  EXPECT_NEAR(o.t1.z, -0.5 * 100.0 * 0.5 * 10 * 1e-3, 1e-12);    // a_eff n x (-k_r a_eff w dt N)
  // capped at mu_r F_n a_eff
  for (int s = 0; s < 100000; ++s) o = evaluate_pair(m, in, 1.0, hist, 1e-3, true);
  EXPECT_NEAR(o.t1.z, -0.5 * 0.1 * 1000.0 * 0.01, 1e-9);
}

// ---------------------------------------------------------------- Newton's third law

TEST(SuspensionPair, NewtonThirdLawAllSubModels)
{
  PairModel m = authors_contact();
  m.tangential.gammat = 3.0;
  m.rolling.enabled = true;
  m.rolling.kr = 50.0;
  m.rolling.gammar = 1.0;
  m.rolling.mur = 0.2;
  m.lubrication = authors_lubrication(LubForm::Subtracted);
  m.repulsion.enabled = true;
  m.repulsion.fr = 1.0;
  m.repulsion.lambda = 1e-3;
  m.repulsion.cut = 0.02;
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    PairInput a;
    a.a1 = 1.0;
    a.a2 = 1.2;
    Vec3 dir{U(gen), U(gen), U(gen)};
    dir = (1.0 / norm(dir)) * dir;
    const double h = 0.05 * U(gen) + 0.02;    // both in contact and at positive gaps
    a.d = (a.a1 + a.a2 + h) * dir;
    a.v1 = {U(gen), U(gen), U(gen)};
    a.v2 = {U(gen), U(gen), U(gen)};
    a.w1 = {U(gen), U(gen), U(gen)};
    a.w2 = {U(gen), U(gen), U(gen)};
    a.meff = 2.0;
    PairInput b = a;    // the same pair seen from the other sphere
    std::swap(b.a1, b.a2);
    std::swap(b.v1, b.v2);
    std::swap(b.w1, b.w2);
    b.d = -a.d;
    double ha[PairModel::kHistory] = {}, hb[PairModel::kHistory] = {};
    for (int k = 0; k < 3; ++k) {
      ha[k] = 1e-3 * U(gen);
      hb[k] = -ha[k];    // LAMMPS stores the j-i history as minus the i-j one
    }
    const PairOutput oa = evaluate_pair(m, a, 1.0, ha, 1e-3, true);
    const PairOutput ob = evaluate_pair(m, b, 1.0, hb, 1e-3, true);
    const double scale = 1.0 + norm(oa.f1);
    ASSERT_NEAR(oa.f1.x, -ob.f1.x, 1e-12 * scale);
    ASSERT_NEAR(oa.f1.y, -ob.f1.y, 1e-12 * scale);
    ASSERT_NEAR(oa.f1.z, -ob.f1.z, 1e-12 * scale);
    ASSERT_NEAR(oa.t1.z, ob.t2.z, 1e-11 * scale);
    ASSERT_NEAR(oa.t2.x, ob.t1.x, 1e-11 * scale);
  }
}

// ---------------------------------------------------------------- collisions (1D, integrated)

namespace {
// head-on collision of two spheres along x, velocity Verlet; returns v_rel_out / v_rel_in and
// the largest relative excursion of (kinetic + potential) energy
struct Collision {
  double e = 0.0, energy_error = 0.0;
};

Collision collide(const PairModel &m, double a1, double a2, double m1, double m2, double v_in,
                  double dt)
{
  double x1 = 0.0, x2 = -(a1 + a2) - 0.05, v1 = 0.0, v2 = v_in;
  const double meff = m1 * m2 / (m1 + m2);
  auto force = [&](double &energy) {
    PairInput in;
    in.a1 = a1;
    in.a2 = a2;
    in.d = {x1 - x2, 0.0, 0.0};
    in.v1 = {v1, 0.0, 0.0};
    in.v2 = {v2, 0.0, 0.0};
    in.meff = meff;
    const PairOutput o = evaluate_pair(m, in, 0.0, nullptr, dt, false);
    energy = o.energy;
    return o.f1.x;
  };
  double u = 0.0;
  double f = force(u);
  const double e0 = 0.5 * m1 * v1 * v1 + 0.5 * m2 * v2 * v2 + u;
  double maxerr = 0.0;
  bool touched = false;
  for (int step = 0; step < 10000000; ++step) {
    v1 += 0.5 * dt * f / m1;
    v2 -= 0.5 * dt * f / m2;
    x1 += dt * v1;
    x2 += dt * v2;
    f = force(u);    // velocity-dependent dashpot uses the half-step velocity
    v1 += 0.5 * dt * f / m1;
    v2 -= 0.5 * dt * f / m2;
    const double e = 0.5 * m1 * v1 * v1 + 0.5 * m2 * v2 * v2 + u;
    maxerr = std::max(maxerr, std::fabs(e - e0) / e0);
    const double gap = x1 - x2 - a1 - a2;
    if (gap < 0.0) touched = true;
    if (touched && gap > 0.05) break;
  }
  return {(v1 - v2) / v_in, maxerr};
}
}    // namespace

TEST(SuspensionCollision, EnergyConservedWithoutDamping)
{
  PairModel m;
  m.normal.kn = 4000.0;
  m.repulsion.enabled = true;
  m.repulsion.fr = 1.0;
  m.repulsion.lambda = 1e-2;
  m.repulsion.cut = 0.3;
  const Collision c = collide(m, 1.0, 1.2, 4.19, 7.24, 0.5, 2e-5);
  EXPECT_LT(c.energy_error, 1e-6);
  EXPECT_NEAR(c.e, 1.0, 1e-5);    // elastic: the relative velocity is reversed
  m.normal.model = NormalModel::Hertz;
  m.normal.kn = 1e5;
  const Collision h = collide(m, 1.0, 1.2, 4.19, 7.24, 0.5, 2e-5);
  EXPECT_LT(h.energy_error, 1e-6);
  EXPECT_NEAR(h.e, 1.0, 1e-5);
}

TEST(SuspensionCollision, RestitutionOfDryLinearSpringDashpot)
{
  // analytic: e = exp(-pi zeta / sqrt(1 - zeta^2)), zeta = gamma / (2 sqrt(k m_eff)),
  // independent of the impact speed
  PairModel m;
  m.normal.kn = 4000.0;
  m.normal.damping = DampingModel::Gamma;
  m.normal.damp = 30.0;
  const double m1 = 4.19, m2 = 7.24, meff = m1 * m2 / (m1 + m2);
  const double zeta = 30.0 / (2.0 * std::sqrt(4000.0 * meff));
  const double e_analytic = std::exp(-kPiL * zeta / std::sqrt(1.0 - zeta * zeta));
  for (double v : {0.05, 0.5}) {
    const Collision c = collide(m, 1.0, 1.2, m1, m2, v, 2e-6);
    EXPECT_NEAR(c.e, e_analytic, 1e-4) << "v_in " << v;
  }
  // the restitution form gives back the requested e for any pair mass
  m.normal.damping = DampingModel::Restitution;
  m.normal.damp = 0.3;
  EXPECT_NEAR(collide(m, 1.0, 1.2, m1, m2, 0.5, 2e-6).e, 0.3, 1e-4);
  EXPECT_NEAR(collide(m, 1.0, 1.0, m1, m1, 0.5, 2e-6).e, 0.3, 1e-4);
}

TEST(SuspensionRegistry, TableIsConsistent)
{
  EXPECT_GE(find_submodel("normal", "hooke"), 0);
  EXPECT_GE(find_submodel("lubrication", "jeffrey_onishi"), 0);
  EXPECT_EQ(find_submodel("normal", "jkr"), -1);
  for (const auto &s : kSubModels) {
    EXPECT_LE(s.history, PairModel::kHistory - 3);
    EXPECT_EQ(s.beyond_contact,
              s.slot == Slot::Lubrication || s.slot == Slot::Repulsion ? std::strcmp(s.name, "none") != 0
                                                                      : false);
  }
  PairModel m;
  EXPECT_FALSE(m.beyond_contact());
  m.lubrication.enabled = true;
  EXPECT_DOUBLE_EQ(m.reach(), 0.67);
}

// ---------------------------------------------------------------- the optimised kernel
// The pair style evaluates the model through per-type-pair constants (pair_constants: ln of
// the cutoffs, 1/cut_n, the damping ratio) and cached radius factors (pair_geometry, with the
// beta/B4 factors as polynomials over (a1 + a2)^4), with one logarithm shared by the shear and
// rotation modes. `original` below is the straightforward transcription the style used before
// (each mode's log(h_c/h~), beta = a2/a1 and B4 divided out per pair, the damping ratio per
// contact); both must agree to round-off over random pairs in every sub-model combination.
namespace original {

LubricationGapTerms gap_terms(const LubricationParams &p, double ell, double h)
{
  LubricationGapTerms g;
  if (!p.enabled) return g;
  if (h <= 0.0 && !p.in_contact) return g;
  const double ht = (p.reg == LubRegularisation::Max) ? std::max(h, p.delta)
                                                      : std::max(h, 0.0) + p.delta;
  if (p.form == LubForm::Subtracted) {
    if (h < p.cut_n) g.sn = ell / ht - ell / std::max(ht, p.cut_n);
    if (h < p.cut_t) g.lt = std::log(std::max(ht, p.cut_t) / ht);
    if (h < p.cut_r) g.lr = std::log(std::max(ht, p.cut_r) / ht);
  } else {
    if (h < p.cut_n) g.sn = ell / ht;
    if (h < p.cut_t) g.lt = std::log(ell / ht);
    if (h < p.cut_r) g.lr = std::log(ell / ht);
  }
  return g;
}

LubricationResistances resistances(const LubricationParams &p, double mu_f, double a1,
                                   double a2, double h)
{
  LubricationResistances r;
  const double abar = 0.5 * (a1 + a2);
  const LubricationGapTerms g = gap_terms(p, abar, h);
  if (g.sn == 0.0 && g.lt == 0.0 && g.lr == 0.0) return r;
  const double beta = a2 / a1;
  const double b1 = 1.0 + beta;
  const double b4 = b1 * b1 * b1 * b1;
  const double alpha = kPiL * mu_f * abar * p.prefactor;
  r.XA = 6.0 * alpha * 4.0 * beta * beta / b4 * g.sn;
  r.YA = 6.0 * alpha * 8.0 * beta * (2.0 + beta + 2.0 * beta * beta) / (15.0 * b4) * g.lt;
  r.YB1 = 4.0 * alpha * abar * (-4.0 * beta * (4.0 + beta)) / (5.0 * b4) * g.lt;
  r.YB2 = 4.0 * alpha * abar * 4.0 * beta * (4.0 * beta * beta + beta) / (5.0 * b4) * g.lt;
  const double c = 8.0 * alpha * abar * abar / (5.0 * b4) * g.lr;
  r.YC11 = c * 16.0 * beta;
  r.YC12 = r.YC21 = c * 4.0 * beta * beta;
  r.YC22 = c * 16.0 * beta * beta * beta;
  return r;
}

PairOutput evaluate_pair(const PairModel &m, const PairInput &in, double mu_f, double *history,
                         double dt, bool update)
{
  PairOutput out;
  const double r = norm(in.d);
  const Vec3 n = (1.0 / r) * in.d;
  const double h = r - in.a1 - in.a2;
  out.gap = h;
  const Vec3 u = in.v1 - in.v2;
  if (m.repulsion.enabled) {
    out.f_repulsion = repulsion_force(m.repulsion, h);
    out.energy += repulsion_energy(m.repulsion, h);
    out.f1 = out.f_repulsion * n;
  }
  if (m.lubrication.enabled) {
    const PairForces lf = lubrication_forces(resistances(m.lubrication, mu_f, in.a1, in.a2, h),
                                             n, u, in.w1, in.w2);
    out.f_lubrication = lf.f1;
    out.f1 = out.f1 + lf.f1;
    out.t1 = lf.t1;
    out.t2 = lf.t2;
  }
  if (h >= 0.0) {
    reset_history(m, history);
    return out;
  }
  out.touching = true;
  const double a_eff = in.a1 * in.a2 / (in.a1 + in.a2);
  const NormalResult nr = normal_force(m.normal, -h, dot(u, n), a_eff, in.meff);
  out.fn_contact = nr.fn;
  out.energy += nr.energy;
  out.f1 = out.f1 + nr.fn * n;
  const double fn_abs = std::fabs(nr.fn);
  const Vec3 vt = tangential_part(u, n) - cross(in.a1 * in.w1 + in.a2 * in.w2, n);
  const TangentialResult tr = tangential_force(m.tangential, history, n, vt, fn_abs, dt, update);
  out.ft = tr.force;
  out.f1 = out.f1 + tr.force;
  const Vec3 ftxn = cross(tr.force, n);
  out.t1 = out.t1 + in.a1 * ftxn;
  out.t2 = out.t2 + in.a2 * ftxn;
  if (m.rolling.enabled) {
    const Vec3 tr1 = rolling_torque(m.rolling, history + 3, n, in.w1, in.w2, a_eff, fn_abs, dt,
                                    update);
    out.t1 = out.t1 + tr1;
    out.t2 = out.t2 - tr1;
  }
  return out;
}

}    // namespace original

// The sub-model combination number `variant` (bits 0-5) of the kernel comparisons below:
// normal law, damping, tangential damping, rolling, lubrication form and regularisation; the
// callers choose the repulsion.
namespace {
PairModel model_variant(int variant)
{
    PairModel m = authors_contact();
    m.normal.model = (variant & 1) ? NormalModel::Hertz : NormalModel::Hooke;
    if (variant & 2) {
      m.normal.damping = DampingModel::Restitution;
      m.normal.damp = 0.3;
      m.normal.model = NormalModel::Hooke;
    }
    m.tangential.gammat = (variant & 4) ? 5.0 : 0.0;
    if (variant & 8) {
      m.rolling.enabled = true;
      m.rolling.kr = 100.0;
      m.rolling.gammar = 1.0;
      m.rolling.mur = 0.1;
    }
    m.lubrication = authors_lubrication((variant & 16) ? LubForm::Full : LubForm::Subtracted);
    m.lubrication.reg = (variant & 32) ? LubRegularisation::Shift : LubRegularisation::Max;
    m.lubrication.in_contact = (variant % 3) != 0;
    m.lubrication.prefactor = 0.37;
  return m;
}
}    // namespace

TEST(SuspensionKernel, OptimisedPathMatchesOriginalTranscription)
{
  std::mt19937_64 rng(20211029);
  std::uniform_real_distribution<double> uni(-1.0, 1.0), rad(1.0, 4.5), gap(-0.05, 0.9);
  auto rvec = [&](double s) { return Vec3{s * uni(rng), s * uni(rng), s * uni(rng)}; };
  int cases = 0, touching = 0, lubricated = 0;
  double worst = 0.0;
  for (int variant = 0; variant < 64; ++variant) {
    PairModel m = model_variant(variant);
    m.repulsion.enabled = (variant % 5) != 0;
    m.repulsion.fr = 1.0;
    m.repulsion.lambda = 1e-3;
    m.repulsion.cut = 0.02;
    const double mu_f = 1.7;
    const PairConstants c = pair_constants(m, mu_f);
    for (int k = 0; k < 200; ++k) {
      PairInput in;
      in.a1 = rad(rng);
      in.a2 = (k % 4 == 0) ? in.a1 : rad(rng);
      // gaps clustered at the interesting places: contact, delta, the cutoffs
      double h = gap(rng);
      if (k % 7 == 1) h = 1e-3 * (1.0 + 0.5 * uni(rng));
      if (k % 7 == 2) h = 0.5 + 1e-9 * uni(rng);
      if (k % 7 == 3) h = 0.43 * (1.0 + 1e-6 * uni(rng));
      if (k % 7 == 4) h = 0.67 * (1.0 + 1e-6 * uni(rng));
      if (k % 7 >= 5) h = -0.01 * (1.0 + uni(rng)) - 1e-12;
      const Vec3 dir = rvec(1.0);
      in.d = (( in.a1 + in.a2 + h) / norm(dir)) * dir;
      in.v1 = rvec(1.0);
      in.v2 = rvec(1.0);
      in.w1 = rvec(2.0);
      in.w2 = rvec(2.0);
      in.meff = 0.5 + 0.5 * (uni(rng) + 1.0);
      double h_new[PairModel::kHistory], h_old[PairModel::kHistory];
      for (int q = 0; q < PairModel::kHistory; ++q) h_new[q] = h_old[q] = 0.01 * uni(rng);
      const PairOutput a = evaluate_pair(c, pair_geometry(c.lubrication, in.a1, in.a2), in,
                                         h_new, 1e-3, true);
      const PairOutput b = original::evaluate_pair(m, in, mu_f, h_old, 1e-3, true);
      ++cases;
      touching += b.touching;
      lubricated += norm(b.f_lubrication) > 0.0;
      ASSERT_EQ(a.touching, b.touching);
      // round-off scale: the outputs, or (near cut_n, where S_N = ell/h~ - ell/cut_n is a
      // difference of nearly equal terms in either form) the size of one of those terms
      const PairGeometry geo = pair_geometry(c.lubrication, in.a1, in.a2);
      const double squeeze_term = geo.xa * geo.abar / std::max(h, 1e-3) * norm(in.v1 - in.v2);
      const double scale = std::max({norm(b.f1), norm(b.t1), norm(b.t2), squeeze_term, 1e-300});
      const double d = std::max({norm(a.f1 - b.f1), norm(a.t1 - b.t1), norm(a.t2 - b.t2)});
      worst = std::max(worst, d / scale);
      EXPECT_LE(d, 1e-12 * scale) << "variant " << variant << " case " << k << " h " << h;
      EXPECT_LE(std::fabs(a.energy - b.energy), 1e-12 * std::max(std::fabs(b.energy), 1e-300));
      EXPECT_LE(std::fabs(a.fn_contact - b.fn_contact), 1e-12 * std::max(std::fabs(b.fn_contact), 1e-300));
      for (int q = 0; q < PairModel::kHistory; ++q)
        EXPECT_LE(std::fabs(h_new[q] - h_old[q]), 1e-12 * (std::fabs(h_old[q]) + 1e-3)) << q;
    }
  }
  EXPECT_GT(touching, 3000);
  EXPECT_GT(lubricated, 5000);
  std::printf("optimised vs original kernel: %d pairs, worst relative difference %.3e\n", cases,
              worst);
}

// ------------------------------------------------------------------------------------------
// The blocked path of the pair style (evaluate_block over a PairBlock, then
// complete_block_pair per pair) against evaluate_pair, over random pairs in every sub-model
// combination that goes through it (models acting beyond contact; lubrication off with
// repulsion on included). With StdMath the block must give bitwise what evaluate_pair gives
// (same operations in the same order, whatever the lane); with VecMath only the logarithm
// and exponential differ (each within 1 ulp of the correctly rounded value, next test), so
// the forces agree to round-off: the same 1e-12 of the round-off scale as the test above.
// ------------------------------------------------------------------------------------------
namespace {

struct BlockCase {
  PairConstants c;
  PairInput in;
  double hist[PairModel::kHistory];
};

// The block kernel's copies that this CPU runs (lbm_core/simd.h), each tested.
std::vector<const BlockKernels *> kernel_levels()
{
  std::vector<const BlockKernels *> k;
  for (int l = 0; l < lbfs::simd::kLevels; ++l)
    if (const BlockKernels *t = block_kernels(static_cast<lbfs::simd::Level>(l))) {
      std::printf("block kernel level %s\n", lbfs::simd::name(static_cast<lbfs::simd::Level>(l)));
      k.push_back(t);
    }
  EXPECT_FALSE(k.empty());
  return k;
}

// bitwise: StdMath (kernel.evaluate_std) against evaluate_pair bit for bit; otherwise VecMath
// (kernel.evaluate) to 1e-12. *outputs (optional) receives every kernel output of every block.
double compare_block_with_pair(const BlockKernels &kernel, bool bitwise, int &npairs, int &ntouch,
                               int &nlub, std::vector<double> *outputs = nullptr)
{
  std::mt19937_64 rng(777123);
  std::uniform_real_distribution<double> uni(-1.0, 1.0), rad(1.0, 4.5), gap(-0.05, 0.9);
  auto rvec = [&](double s) { return Vec3{s * uni(rng), s * uni(rng), s * uni(rng)}; };
  double worst = 0.0;
  for (int variant = 0; variant < 128; ++variant) {
    PairModel m = model_variant(variant);
    m.lubrication.enabled = !(variant & 64);
    m.repulsion.enabled = (variant & 64) || (variant % 5) != 0;
    m.repulsion.fr = 1.0;
    m.repulsion.lambda = (variant % 7 == 0) ? 1e-5 : 1e-3;    // 1e-5: exp underflows
    m.repulsion.cut = 0.02;
    EXPECT_TRUE(m.beyond_contact()) << variant;
    const double mu_f = 1.7;
    const PairConstants c = pair_constants(m, mu_f);
    // blocks of every fill, so pairs land in every lane and in the scalar epilogue
    const int nblock = 1 + (variant * 13) % PairBlock::kSize;
    PairBlock b;
    std::vector<BlockCase> cases(nblock);
    // atoms 2p and 2p + 1 of flat per-atom arrays make pair p
    std::vector<double> x(6 * nblock), v(6 * nblock), w(6 * nblock), rads(2 * nblock);
    AtomArrays at;
    at.x = x.data();
    at.v = v.data();
    at.omega = w.data();
    at.radius = rads.data();
    for (int p = 0; p < nblock; ++p) {
      PairInput &in = cases[p].in;
      in.a1 = rad(rng);
      in.a2 = (p % 4 == 0) ? in.a1 : rad(rng);
      double h = gap(rng);
      if (p % 9 == 1) h = 1e-3 * (1.0 + 0.5 * uni(rng));
      if (p % 9 == 2) h = 0.5 + 1e-9 * uni(rng);
      if (p % 9 == 3) h = 0.43 * (1.0 + 1e-6 * uni(rng));
      if (p % 9 == 4) h = 0.67 * (1.0 + 1e-6 * uni(rng));
      if (p % 9 == 5) h = 0.02 * (0.5 + 0.5 * uni(rng));    // repulsion range
      if (p % 9 >= 7) h = -0.01 * (1.0 + uni(rng)) - 1e-12;
      const Vec3 dir = rvec(1.0);
      const Vec3 d = ((in.a1 + in.a2 + h) / norm(dir)) * dir;
      const Vec3 xi = rvec(10.0), xj = xi - d;
      const int i = 2 * p, j = 2 * p + 1;
      x[3 * i] = xi.x;
      x[3 * i + 1] = xi.y;
      x[3 * i + 2] = xi.z;
      x[3 * j] = xj.x;
      x[3 * j + 1] = xj.y;
      x[3 * j + 2] = xj.z;
      in.d = {x[3 * i] - x[3 * j], x[3 * i + 1] - x[3 * j + 1], x[3 * i + 2] - x[3 * j + 2]};
      in.v1 = rvec(1.0);
      in.v2 = rvec(1.0);
      in.w1 = rvec(2.0);
      in.w2 = rvec(2.0);
      auto put = [](std::vector<double> &arr, int k, const Vec3 &a) {
        arr[3 * k] = a.x;
        arr[3 * k + 1] = a.y;
        arr[3 * k + 2] = a.z;
      };
      put(v, i, in.v1);
      put(v, j, in.v2);
      put(w, i, in.w1);
      put(w, j, in.w2);
      rads[i] = in.a1;
      rads[j] = in.a2;
      in.meff = 0.5 + 0.5 * (uni(rng) + 1.0);
      for (double &q : cases[p].hist) q = 0.01 * uni(rng);
      b.i[p] = i;
      b.j[p] = j;
      b.dx[p] = in.d.x;
      b.dy[p] = in.d.y;
      b.dz[p] = in.d.z;
    }
    (bitwise ? kernel.evaluate_std : kernel.evaluate)(c, at, b, nblock);
    if (outputs)
      for (const double *a : {b.h, b.fx, b.fy, b.fz, b.t1x, b.t1y, b.t1z, b.t2x, b.t2y, b.t2z,
                              b.energy})
        outputs->insert(outputs->end(), a, a + nblock);
    for (int p = 0; p < nblock; ++p) {
      const PairInput &in = cases[p].in;
      double h_blk[PairModel::kHistory], h_ref[PairModel::kHistory];
      for (int q = 0; q < PairModel::kHistory; ++q) h_blk[q] = h_ref[q] = cases[p].hist[q];
      const PairOutput a = complete_block_pair(c, at, b, p, in.meff, h_blk, 1e-3, true);
      const PairOutput r = evaluate_pair(c, pair_geometry(c.lubrication, in.a1, in.a2), in,
                                         h_ref, 1e-3, true);
      ++npairs;
      ntouch += r.touching;
      nlub += norm(r.f_lubrication) > 0.0;
      EXPECT_EQ(a.touching, r.touching);
      if (bitwise) {
        // == (not memcmp): a disabled term may give -0 in one path and +0 in the other
        EXPECT_TRUE(a.f1.x == r.f1.x && a.f1.y == r.f1.y && a.f1.z == r.f1.z)
            << "variant " << variant << " pair " << p;
        EXPECT_TRUE(a.t1.x == r.t1.x && a.t1.y == r.t1.y && a.t1.z == r.t1.z) << variant;
        EXPECT_TRUE(a.t2.x == r.t2.x && a.t2.y == r.t2.y && a.t2.z == r.t2.z) << variant;
        EXPECT_EQ(a.energy, r.energy) << variant;
        EXPECT_EQ(a.fn_contact, r.fn_contact) << variant;
        for (int q = 0; q < PairModel::kHistory; ++q) EXPECT_EQ(h_blk[q], h_ref[q]) << q;
      } else {
        const PairGeometry geo = pair_geometry(c.lubrication, in.a1, in.a2);
        const double h = b.h[p];
        const double squeeze_term =
            geo.xa * geo.abar / std::max(h, 1e-3) * norm(in.v1 - in.v2);
        const double scale =
            std::max({norm(r.f1), norm(r.t1), norm(r.t2), squeeze_term, 1e-300});
        const double d = std::max({norm(a.f1 - r.f1), norm(a.t1 - r.t1), norm(a.t2 - r.t2)});
        worst = std::max(worst, d / scale);
        EXPECT_LE(d, 1e-12 * scale) << "variant " << variant << " pair " << p << " h " << h;
        EXPECT_LE(std::fabs(a.energy - r.energy), 1e-12 * std::max(std::fabs(r.energy), 1e-300));
        EXPECT_LE(std::fabs(a.fn_contact - r.fn_contact),
                  1e-12 * std::max(std::fabs(r.fn_contact), 1e-300));
        for (int q = 0; q < PairModel::kHistory; ++q)
          EXPECT_LE(std::fabs(h_blk[q] - h_ref[q]), 1e-12 * (std::fabs(h_ref[q]) + 1e-3)) << q;
      }
    }
  }
  return worst;
}

// distance in units in the last place between two finite doubles of the same sign
double ulps(double a, double b)
{
  if (a == b) return 0.0;
  std::int64_t ia, ib;
  std::memcpy(&ia, &a, 8);
  std::memcpy(&ib, &b, 8);
  return std::fabs(static_cast<double>(ia - ib));
}

}    // namespace

TEST(SuspensionBlock, StdMathBlockIsBitwiseEvaluatePair)
{
  for (const BlockKernels *k : kernel_levels()) {
    int n = 0, t = 0, l = 0;
    compare_block_with_pair(*k, true, n, t, l);
    EXPECT_GT(n, 3000);
    EXPECT_GT(t, 600);
    EXPECT_GT(l, 1500);
  }
}

TEST(SuspensionBlock, VectorisedBlockMatchesEvaluatePair)
{
  for (const BlockKernels *k : kernel_levels()) {
    int n = 0, t = 0, l = 0;
    const double worst = compare_block_with_pair(*k, false, n, t, l);
    std::printf("block (VecMath) vs evaluate_pair: %d pairs (%d touching, %d lubricated), worst "
                "relative difference %.3e\n",
                n, t, l, worst);
  }
}

TEST(SuspensionBlock, EverySimdLevelGivesTheSameBits)
{
  // the same arithmetic in every lane width (no FMA contraction, same VecMath), so every
  // level's kernel output equals the baseline copy's bit for bit (as bit patterns: -0 too)
  const std::vector<const BlockKernels *> levels = kernel_levels();
  std::vector<double> ref;
  int n = 0, t = 0, l = 0;
  compare_block_with_pair(*levels.front(), false, n, t, l, &ref);
  ASSERT_GT(ref.size(), 30000u);
  for (std::size_t q = 1; q < levels.size(); ++q) {
    std::vector<double> out;
    compare_block_with_pair(*levels[q], false, n, t, l, &out);
    ASSERT_EQ(out.size(), ref.size());
    EXPECT_EQ(std::memcmp(out.data(), ref.data(), ref.size() * sizeof(double)), 0) << q;
  }
}

TEST(SuspensionBlock, StagedInputsAreTheAtomsValues)
{
  // stage_block_inputs and stage_block_positions of every level (AVX-512: row loads and a
  // transpose per eight pairs, scalar tail) against the plain expressions, bitwise, for random atom pairs (repeated atoms, any order)
  // and every fill of a block; the last atom's row ends the arrays exactly
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> uni(-3.0, 3.0);
  const int natoms = 157;
  std::vector<double> v(3 * natoms), w(3 * natoms), rads(natoms, 1.0), x(3 * natoms);
  for (double &q : v) q = uni(rng);
  for (double &q : w) q = uni(rng);
  for (double &q : x) q = 10.0 * uni(rng);
  AtomArrays at;
  at.x = x.data();
  at.v = v.data();
  at.omega = w.data();
  at.radius = rads.data();
  std::uniform_int_distribution<int> pick(0, natoms - 1);
  PairBlock b;
  for (const BlockKernels *k : kernel_levels()) {
    for (int n = 1; n <= PairBlock::kSize; ++n) {
      for (int p = 0; p < n; ++p) {
        b.i[p] = (p % 5 == 0) ? natoms - 1 : pick(rng);
        b.j[p] = (p % 7 == 3) ? natoms - 1 : pick(rng);
      }
      k->stage_inputs(at, b, n);
      k->stage_positions(at, b, n);
      for (int p = 0; p < n; ++p) {
        const int i = b.i[p], j = b.j[p];
        ASSERT_TRUE(b.dx[p] == x[3 * i] - x[3 * j] && b.dy[p] == x[3 * i + 1] - x[3 * j + 1] &&
                    b.dz[p] == x[3 * i + 2] - x[3 * j + 2])
            << n << " " << p;
        ASSERT_TRUE(b.ux[p] == v[3 * i] - v[3 * j] && b.uy[p] == v[3 * i + 1] - v[3 * j + 1] &&
                    b.uz[p] == v[3 * i + 2] - v[3 * j + 2])
            << n << " " << p;
        ASSERT_TRUE(b.w1x[p] == w[3 * i] && b.w1y[p] == w[3 * i + 1] && b.w1z[p] == w[3 * i + 2])
            << n << " " << p;
        ASSERT_TRUE(b.w2x[p] == w[3 * j] && b.w2y[p] == w[3 * j + 1] && b.w2z[p] == w[3 * j + 2])
            << n << " " << p;
      }
    }
  }
}

TEST(SuspensionBlock, LogAndExpWithinOneUlpOfLibm)
{
  // log over the arguments the kernel sees: h~ in [delta, reach] (subtracted form) and
  // abar/h~ (full form), here 1e-8 .. 1e8 log-uniformly, plus the reduction boundaries;
  // exp over the repulsion's -h/lambda in [-746, 0] (0 below about -745.13, subnormal from -708)
  std::mt19937_64 rng(4242);
  std::uniform_real_distribution<double> ulog(std::log(1e-8), std::log(1e8)), uexp(-746.0, 0.0),
      usmall(-2.0, 0.0);
  double worst_log = 0.0, worst_exp = 0.0;
  auto check_log = [&](double x) {
    const double d = ulps(VecMath::log(x), std::log(x));
    worst_log = std::max(worst_log, d);
    EXPECT_LE(d, 1.0) << "log(" << x << ")";
  };
  auto check_exp = [&](double x) {
    const double d = ulps(VecMath::exp(x), std::exp(x));
    worst_exp = std::max(worst_exp, d);
    EXPECT_LE(d, 1.0) << "exp(" << x << ")";
  };
  for (int k = 0; k < 2000000; ++k) check_log(std::exp(ulog(rng)));
  for (double x : {1.0, 2.0, 0.5, 1e-3, 0.67, 0.5, 0.43, std::sqrt(2.0), std::sqrt(0.5),
                   std::nextafter(std::sqrt(2.0), 3.0), std::nextafter(std::sqrt(0.5), 0.0),
                   std::nextafter(1.0, 0.0), std::nextafter(1.0, 2.0), 1e-300, 1e300})
    check_log(x);
  for (int k = 0; k < 1000000; ++k) check_exp(uexp(rng));
  for (int k = 0; k < 1000000; ++k) check_exp(usmall(rng));
  for (double x : {0.0, -0.0, -1e-300, -1e-17, -0.34657359027997264, -0.34657359027997259,
                   -708.0, -708.4, -709.0, -745.0, -745.13, -745.2, -746.0, -800.0, -1e300})
    check_exp(x);
  EXPECT_EQ(VecMath::exp(-800.0), 0.0);
  std::printf("VecMath vs libm: log worst %.0f ulp, exp worst %.0f ulp\n", worst_log, worst_exp);
}
