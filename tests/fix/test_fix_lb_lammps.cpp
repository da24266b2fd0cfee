// fix lb/freesurface driven through LAMMPS's library API: hydrostatic wall force, mass
// conservation, Archimedes on a fixed impactor piercing the surface, the added-mass start of a
// released dense sphere, continuation across runs and through write_restart/read_restart,
// and the viscosity/density the pair style reads through Fix::extract().
#include "lammps_instance.h"
#include "plugin_command.h"

#include "fix.h"
#include "lammps.h"
#include "library.h"
#include "modify.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace {

using lbfs_test::Instance;

// The fluid state of a restart file: the header of the fix's record (from the lb/freesurface
// magic number; header[9] is its length), then the cells of the lattice side file the record
// names (after its 64-byte header). Empty if either is missing.
std::vector<double> fluid_record(const std::string &path)
{
  auto slurp = [](const std::string &p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  const std::string bytes = slurp(path);
  const double magic = 20211205.0;
  std::string key(reinterpret_cast<const char *>(&magic), sizeof(double));
  const std::size_t at = bytes.find(key);
  if (at == std::string::npos) return {};
  double hdr[10];
  std::memcpy(hdr, bytes.data() + at, sizeof hdr);
  const std::size_t nh = static_cast<std::size_t>(hdr[9]);
  const std::size_t ncell = static_cast<std::size_t>(hdr[2] * hdr[3] * hdr[4] * hdr[5]);
  const std::string side = slurp(bytes.c_str() + at + nh * sizeof(double)); // NUL-terminated
  const std::size_t kSideHeader = 64;
  if (side.size() != kSideHeader + ncell * sizeof(double)) return {};
  // Version 4 and 5: after the 4096 name bytes, B and the held bounce-back load (6 B doubles;
  // version 5's pending md_substeps half after it is tested in test_fix_lb_md_substeps.cpp).
  const std::size_t tail = at + nh * sizeof(double) + 4096;
  double nb = 0.0;
  if (hdr[1] >= 4.0 && bytes.size() >= tail + sizeof nb)
    std::memcpy(&nb, bytes.data() + tail, sizeof nb);
  const std::size_t nheld = 1 + 6 * static_cast<std::size_t>(nb);
  if (bytes.size() < tail + nheld * sizeof(double)) return {};
  std::vector<double> out(nh + ncell + nheld);
  std::memcpy(out.data(), bytes.data() + at, nh * sizeof(double));
  std::memcpy(out.data() + nh, side.data() + kSideHeader, ncell * sizeof(double));
  std::memcpy(out.data() + nh + ncell, bytes.data() + tail, nheld * sizeof(double));
  return out;
}

// 20 x 20 x 22 cells (dx 0.2), periodic x/y, walls in z, liquid 12.5 cells deep, g_lat 1e-4.
const std::vector<std::string> tank = {
    "units lj",
    "atom_style sphere",
    "atom_modify map array",
    "boundary p p f",
    "region box block 0 4 0 4 0 4.4",
    "create_box 1 box",
    "timestep 1e-3",
};
const char *fluid_fix =
    "fix lb all lb/freesurface dx 0.2 tau 0.8 density 1.0 gravity 0 0 -20 fill_height 2.5";

} // namespace

TEST(FixLBFreeSurface, HydrostaticBottomWallForceAndMass)
{
  Instance lmp;
  lmp.cmds(tank);
  lmp.cmd(std::string(fluid_fix) + " vtk 300 hydro");
  lmp.cmd("fix av all ave/time 1 200 600 f_lb[21] f_lb[24]");
  lmp.cmd("thermo_style custom step f_lb[25]");
  lmp.cmd("run 0");
  const double m0 = lmp.fixv("lb", 25);
  lmp.cmd("run 600");
  // Gauge force on the bottom wall (-z face, z component) = -rho g H A.
  const double expected = -1.0 * 20.0 * 2.5 * 16.0;
  const double fz = lmp.fixv("av", 1);
  std::printf("[ hydrostatic ] bottom Fz %.6f expected %.6f (%.4f %%), top %.3e\n", fz, expected,
              100.0 * (fz / expected - 1.0), lmp.fixv("av", 2));
  EXPECT_NEAR(fz / expected, 1.0, 2e-3);
  EXPECT_NEAR(lmp.fixv("av", 2), 0.0, 1e-9);
  const double m1 = lmp.fixv("lb", 25);
  std::printf("[ hydrostatic ] mass %.15g -> %.15g (rel %.2e), max lattice speed %.3e\n", m0, m1,
              std::fabs(m1 - m0) / m0, lmp.fixv("lb", 27));
  EXPECT_LT(std::fabs(m1 - m0) / m0, 1e-12);
  EXPECT_EQ(lmp.fixv("lb", 26), 400.0); // one interface layer of 20 x 20 cells
  for (const char *name : {"hydro_0_b0.vti", "hydro_300_b0.vti", "hydro_600_b0.vti"}) {
    std::ifstream vti(name);
    std::string head;
    std::getline(vti, head);
    EXPECT_NE(head.find("<?xml"), std::string::npos) << name;
  }
}

TEST(FixLBFreeSurface, MassConservedWhileSloshing)
{
  Instance lmp;
  lmp.cmds(tank);
  // Tilted gravity: the surface sets in motion and cells convert.
  lmp.cmd("fix lb all lb/freesurface dx 0.2 tau 0.8 density 1.0 gravity 8 0 -20 "
          "fill_height 2.5 walls x periodic");
  lmp.cmd("run 0");
  const double m0 = lmp.fixv("lb", 25);
  lmp.cmd("run 600");
  const double m1 = lmp.fixv("lb", 25);
  std::printf("[ sloshing ] mass %.15g -> %.15g (rel %.2e), max lattice speed %.3e\n", m0, m1,
              std::fabs(m1 - m0) / m0, lmp.fixv("lb", 27));
  EXPECT_GT(lmp.fixv("lb", 27), 1e-4);
  EXPECT_LT(std::fabs(m1 - m0) / m0, 1e-12);
}

TEST(FixLBFreeSurface, ArchimedesOnFixedImpactorPiercingSurface)
{
  Instance lmp;
  lmp.cmds(tank);
  // Sphere radius 1 (5 cells), centre 0.2 (1 cell) above the surface at z = 2.5.
  lmp.cmds({"create_atoms 1 single 2.15 2.12 2.7", "set atom 1 diameter 2.0 density 4.0",
            "group imp id 1"});
  lmp.cmd(std::string(fluid_fix) + " bounceback_group imp");
  lmp.cmd("fix hold imp setforce 0 0 0");
  lmp.cmd("fix av all ave/time 1 200 600 f_lb[3] f_lb[21]");
  lmp.cmd("run 0");
  const double m0 = lmp.fixv("lb", 25);
  lmp.cmd("run 600");
  const double R = 1.0, h = R - 0.2;
  const double expected = 1.0 * 20.0 * M_PI * h * h * (3 * R - h) / 3.0;
  const double fz = lmp.fixv("av", 1);
  const double m1 = lmp.fixv("lb", 25);
  std::printf("[ Archimedes ] Fz %.6f expected %.6f (%.2f %%), mass rel drift %.2e\n", fz, expected,
              100.0 * (fz / expected - 1.0), std::fabs(m1 - m0) / m0);
  EXPECT_NEAR(fz / expected, 1.0, 0.03);
  EXPECT_LT(std::fabs(m1 - m0) / m0, 1e-12);
  // The per-atom array holds the same force as the global output.
  lmp.cmd("variable fz equal f_lb[3]");
}

// The start from rest is a load that steps up within one LB step (the liquid's pressure on the
// body at step 1), which bounceback_release T lags by ~T steps: the added-mass physics of the
// coupling is asserted without the filter (T = 1); T = 5 is measured and printed (13.8 % on
// alpha when measured: the fit over 160 steps sees the lag of the first ~5).
static double added_mass_alpha(const char *release)
{
  Instance lmp;
  lmp.cmds({"units lj", "atom_style sphere", "atom_modify map array", "boundary p p f",
            "region box block 0 4 0 4 0 6", "create_box 1 box", "timestep 1e-3",
            "create_atoms 1 single 2.1 2.05 3.0", "set atom 1 diameter 2.0 density 4.0",
            "group imp id 1"});
  lmp.cmd("fix lb all lb/freesurface dx 0.2 tau 0.8 density 1.0 gravity 0 0 -20 "
          "fill_height 5.6 bounceback_group imp bounceback_release " +
          std::string(release));
  lmp.cmd("fix g imp gravity 20 vector 0 0 -1");
  lmp.cmd("fix nve imp nve/sphere");
  lmp.cmd("run 0");
  // v(t) = alpha t + beta t^1.5 (added mass + Basset history) fitted by least squares.
  std::vector<double> t, v;
  for (int k = 0; k < 8; ++k) {
    lmp.cmd("run 20 pre no post no");
    auto **vel = static_cast<double **>(lammps_extract_atom(lmp.handle, "v"));
    t.push_back(20e-3 * (k + 1));
    v.push_back(vel[0][2]);
  }
  double a11 = 0, a12 = 0, a22 = 0, b1 = 0, b2 = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double p = t[i], q = std::pow(t[i], 1.5);
    a11 += p * p;
    a12 += p * q;
    a22 += q * q;
    b1 += p * v[i];
    b2 += q * v[i];
  }
  std::printf("[ added mass, bounceback_release %s ] v(end) %.4f\n", release, v.back());
  return (b1 * a22 - b2 * a12) / (a11 * a22 - a12 * a12);
}

TEST(FixLBFreeSurface, AddedMassStartOfDenseSphere)
{
  const double alpha = added_mass_alpha("1"), alpha5 = added_mass_alpha("5");
  const double expected = -20.0 * (4.0 - 1.0) / (4.0 + 0.5);
  std::printf("[ added mass ] alpha %.4f (T = 5: %.4f, %.2f %%) expected %.4f (%.2f %%)\n", alpha,
              alpha5, 100.0 * (alpha5 / expected - 1.0), expected,
              100.0 * (alpha / expected - 1.0));
  EXPECT_NEAR(alpha / expected, 1.0, 0.08);
}

// A run of 200 steps against 60 + 40 steps, write_restart, and 100 in a fresh instance: the
// restart carries everything (precision double: bitwise; float: see below).
void restart_matches_uninterrupted(const std::string &precision)
{
  // Files of their own: ctest runs the double and the float case side by side in this folder.
  auto file = [&](const char *what) { return std::string(what) + "_" + precision + ".restart"; };
  const std::vector<std::string> setup = {
      "create_atoms 1 single 2.1 2.05 2.6", "set atom 1 diameter 1.6 density 3.0", "group imp id 1",
      "fix g imp gravity 20 vector 0 0 -1", "fix nve imp nve/sphere"};
  // bounceback_release 5: the held load must travel in the record (compared below with it).
  const std::string fix =
      std::string(fluid_fix) + " gravity 3 0 -20 bounceback_group imp bounceback_release 5 precision " + precision;
  std::vector<double> out_a, out_b, out_half;
  {
    Instance a; // uninterrupted: run 200
    a.cmds(tank);
    a.cmds(setup);
    a.cmd(fix);
    a.cmd("run 200");
    a.cmd("write_restart " + file("ref"));
    for (int i = 1; i <= 29; ++i) out_a.push_back(a.fixv("lb", i));
  }
  {
    Instance b; // run 60 + run 40, write_restart, then a fresh instance runs the last 100
    b.cmds(tank);
    b.cmds(setup);
    b.cmd(fix);
    b.cmd("run 60");
    b.cmd("run 40");
    b.cmd("write_restart " + file("half"));
    for (int i = 1; i <= 29; ++i) out_half.push_back(b.fixv("lb", i));
  }
  {
    Instance c;
    c.cmd("read_restart " + file("half"));
    c.cmd(fix);
    c.cmd("fix g imp gravity 20 vector 0 0 -1");
    c.cmd("fix nve imp nve/sphere");
    c.cmd("run 0 post no");
    for (int i = 1; i <= 29; ++i) EXPECT_EQ(c.fixv("lb", i), out_half[i - 1]) << "output " << i;
    c.cmd("run 100");
    c.cmd("write_restart " + file("cont"));
    for (int i = 1; i <= 29; ++i) out_b.push_back(c.fixv("lb", i));
  }
  const std::vector<double> ra = fluid_record(file("ref")), rb = fluid_record(file("cont"));
  ASSERT_FALSE(ra.empty());
  ASSERT_EQ(ra.size(), rb.size());
  double dmax = 0.0;
  for (std::size_t k = 0; k < ra.size(); ++k) dmax = std::max(dmax, std::fabs(ra[k] - rb[k]));
  double omax = 0.0;
  for (int i = 0; i < 29; ++i) omax = std::max(omax, std::fabs(out_a[i] - out_b[i]));
  const double held_z = ra[ra.size() - 4]; // the body's held force, z
  std::printf("[ restart ] fluid record %zu values, max |diff| %.3e; outputs max |diff| %.3e; "
              "impactor Fz %.6f, held Fz %.6e (lattice)\n",
              ra.size(), dmax, omax, out_a[2], held_z);
  EXPECT_EQ(ra[ra.size() - 7], 1.0); // one body
  EXPECT_NE(held_z, 0.0);
  if (precision == "double") {
    EXPECT_EQ(dmax, 0.0);
    EXPECT_EQ(omax, 0.0);
  } else {
    // The record holds w_i + s_i in double and reading takes float((w_i + s_i) - w_i): exact
    // (Sterbenz) but for the rounding of w_i + s_i, 2^-58, which moves a departure below
    // 2^-34 ~ 6e-11 by up to one float ulp. 1e-12 of the record's values and outputs (~1)
    // is far above what such a slip leaves after 100 steps and far below any real difference.
    EXPECT_LT(dmax, 1e-12);
    EXPECT_LT(omax, 1e-12 * std::fabs(out_a[2]));
  }
  EXPECT_NE(out_a[2], 0.0);
}

TEST(FixLBFreeSurface, ContinuationAndRestartMatchUninterruptedRun) { restart_matches_uninterrupted("double"); }

TEST(FixLBFreeSurface, FloatPdfsRestartMatchesUninterruptedRun) { restart_matches_uninterrupted("float"); }

TEST(FixLBFreeSurface, ExtractViscosityAndDensity)
{
  Instance lmp;
  lmp.cmds(tank);
  lmp.cmd("fix lb all lb/freesurface dx 0.2 nu 1.0 density 2.5 fill_height 2.5");
  auto *lmpp = static_cast<LAMMPS_NS::LAMMPS *>(lmp.handle);
  LAMMPS_NS::Fix *f = lmpp->modify->fix[lmpp->modify->find_fix("lb")];
  int dim = -1;
  auto *mu = static_cast<double *>(f->extract("viscosity", dim));
  ASSERT_NE(mu, nullptr);
  EXPECT_EQ(dim, 0);
  EXPECT_DOUBLE_EQ(*mu, 2.5); // dynamic viscosity rho_f nu
  auto *rho = static_cast<double *>(f->extract("density", dim));
  ASSERT_NE(rho, nullptr);
  EXPECT_DOUBLE_EQ(*rho, 2.5);
  EXPECT_EQ(f->extract("nonsense", dim), nullptr);
}

TEST(FixLBFreeSurface, ImpactorCrossingSurfaceConservesMassAndFillsPerAtomArray)
{
  Instance lmp;
  lmp.cmds(tank);
  // Radius 0.8 (4 cells), bottom 0.1 above the surface, moving down at 2 (lattice 0.01).
  lmp.cmds({"create_atoms 1 single 2.1 2.05 3.4", "set atom 1 diameter 1.6 density 3.0",
            "group imp id 1", "velocity imp set 0 0 -2", "fix g imp gravity 20 vector 0 0 -1",
            "fix nve imp nve/sphere"});
  lmp.cmd(std::string(fluid_fix) + " bounceback_group imp");
  lmp.cmd("run 0");
  const double m0 = lmp.fixv("lb", 25);
  double worst = 0.0;
  for (int k = 0; k < 8; ++k) {
    lmp.cmd("run 50 pre no post no");
    worst = std::max(worst, std::fabs(lmp.fixv("lb", 25) - m0) / m0);
  }
  auto *lmpp = static_cast<LAMMPS_NS::LAMMPS *>(lmp.handle);
  LAMMPS_NS::Fix *f = lmpp->modify->fix[lmpp->modify->find_fix("lb")];
  double **pa = f->array_atom;
  auto **x = static_cast<double **>(lammps_extract_atom(lmp.handle, "x"));
  const double zb = x[0][2] - 0.8;
  std::printf("[ impactor through surface ] bottom of sphere at %.3f (surface 2.5), mass max rel "
              "drift %.2e, Fz global %.6f per-atom %.6f\n",
              zb, worst, lmp.fixv("lb", 3), pa[0][2]);
  EXPECT_LT(zb, 2.0); // it went through the surface
  EXPECT_LT(worst, 1e-12);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(pa[0][k], lmp.fixv("lb", 1 + k));
    EXPECT_EQ(pa[0][3 + k], lmp.fixv("lb", 4 + k));
  }
  EXPECT_GT(lmp.fixv("lb", 3), 0.0); // buoyancy and drag push up
}

TEST(FixLBFreeSurface, FloatPdfsFollowDoubleThroughTheSurface)
{
  // An impactor like that of ImpactorCrossingSurfaceConservesMassAndFillsPerAtomArray with
  // precision float against double: bounce-back, covering and uncovering, conversions and the
  // surface, all on float departures f_i - w_i. Off the lattice's mirror planes on purpose: at
  // (2.1, 2.05) mirror cells tie exactly in the constant-volume voxelisation, and a shift of
  // 1e-10 in x (in double alone) changes Fz by 5 % within 30 steps; float's rounding is such a
  // shift.
  auto run = [](const char *prec, double out[4]) {
    Instance lmp;
    lmp.cmds(tank);
    lmp.cmds({"create_atoms 1 single 2.137 2.071 3.4", "set atom 1 diameter 1.6 density 3.0",
              "group imp id 1", "velocity imp set 0 0 -2", "fix g imp gravity 20 vector 0 0 -1",
              "fix nve imp nve/sphere"});
    lmp.cmd(std::string(fluid_fix) + " bounceback_group imp precision " + prec);
    lmp.cmd("run 0");
    const double m0 = lmp.fixv("lb", 25);
    double worst = 0.0;
    for (int k = 0; k < 8; ++k) {
      lmp.cmd("run 50 pre no post no");
      worst = std::max(worst, std::fabs(lmp.fixv("lb", 25) - m0) / m0);
    }
    auto **x = static_cast<double **>(lammps_extract_atom(lmp.handle, "x"));
    auto **v = static_cast<double **>(lammps_extract_atom(lmp.handle, "v"));
    out[0] = x[0][2];
    out[1] = v[0][2];
    out[2] = lmp.fixv("lb", 3);
    out[3] = worst;
  };
  double d[4], f[4];
  run("double", d);
  run("float", f);
  std::printf("[ float vs double ] z %.10f / %.10f, vz %.10f / %.10f, Fz %.10f / %.10f, mass drift %.2e / %.2e\n",
              d[0], f[0], d[1], f[1], d[2], f[2], d[3], f[3]);
  EXPECT_LT(d[0], 2.7);    // the body crossed the surface (bottom 0.8 below its centre)
  // A float holds a departure of <~ 1e-2 to 2^-25 ~ 3e-10; the body's load sums ~300 link
  // momenta: a few 1e-9 of it per step (measured after 400 steps: 6e-9 relative, path 1e-10).
  // 1e-6 relative on the load and velocity, 1e-7 on the path, leave a margin of 100.
  EXPECT_NEAR(f[0], d[0], 1e-7);
  EXPECT_NEAR(f[1], d[1], 1e-6 * std::fabs(d[1]));
  EXPECT_NEAR(f[2], d[2], 1e-6 * std::fabs(d[2]));
  // Worst case of the rest population's rounding (lbm_core FloatPdfs.SloshingConservesMass):
  // steps x 2^-25 x 1e-2 relative, 400 steps.
  EXPECT_LT(f[3], 400 * 0x1p-25 * 1e-2);
}

TEST(FixLBFreeSurface, SubstepsEqualSmallerTimeStep)
{
  // dt = 2e-3 with 2 LB substeps is the same lattice as dt = 1e-3 with 1: fields bitwise equal.
  const std::string fix =
      "fix lb all lb/freesurface dx 0.2 nu 4.0 density 1.0 gravity 5 0 -20 fill_height 2.5";
  {
    Instance a;
    a.cmds(tank);
    a.cmd(fix);
    a.cmd("run 200");
    a.cmd("write_restart sub1.restart");
  }
  {
    Instance b;
    b.cmds(tank);
    b.cmd("timestep 2e-3");
    b.cmd(fix + " substeps 2");
    b.cmd("run 100");
    b.cmd("write_restart sub2.restart");
  }
  const std::vector<double> ra = fluid_record("sub1.restart"), rb = fluid_record("sub2.restart");
  ASSERT_FALSE(ra.empty());
  ASSERT_EQ(ra.size(), rb.size());
  double dmax = 0.0;
  for (std::size_t k = static_cast<std::size_t>(ra[9]); k < ra.size(); ++k)
    dmax = std::max(dmax, std::fabs(ra[k] - rb[k]));
  std::printf(
      "[ substeps ] 200 x dt vs 100 x (2 dt, 2 substeps): max |diff| %.3e, LB steps %g %g\n", dmax,
      ra[7], rb[7]);
  EXPECT_EQ(dmax, 0.0);
  EXPECT_EQ(ra[7], rb[7]);
}

TEST(FixLBFreeSurface, DirectForcedSphereSettlesAtHasimotoVelocity)
{
  // Suspended (direct-forced) sphere a = 3 cells in a periodic cube L = 15 cells (L/a = 5),
  // pushed by F = 40; the liquid outside it gets the opposite force, a uniform body force
  // F / (L^3 - V) on every node (the fix takes the interior nodes' share out of the sphere's
  // force), so the total momentum stays zero. Stokes drag with the Hasimoto factor,
  // F = 6 pi mu a_h U_rel K(L/a_h), with the hydrodynamic radius a_h = 2.529 cells of the
  // surface drag calibrated once for direct forcing at tau = 1.2
  // (ParticlesDrag.DirectForcedSphereHasimoto); U_rel = U_p (1 - V/L^3 + m_p / (rho_f L^3)),
  // the superficial velocity of the outside liquid relative to the sphere from zero momentum
  // of sphere + outside liquid (the slaved interior fluid is not the sphere's).
  Instance lmp;
  lmp.cmds({"units lj", "atom_style sphere", "atom_modify map array", "boundary p p p",
            "region box block 0 3 0 3 0 3", "create_box 1 box", "timestep 1e-3",
            "create_atoms 1 single 1.54 1.48 1.53", "set atom 1 diameter 1.2 density 2.0",
            "group p id 1"});
  const double vol = 4.0 / 3.0 * M_PI * 0.6 * 0.6 * 0.6;
  lmp.cmd("fix lb all lb/freesurface dx 0.2 tau 1.2 density 1.0 gravity 0 0 " +
          std::to_string(40.0 / (27.0 - vol)) + " coupled_group p");
  lmp.cmds({"fix push p addforce 0 0 -40", "fix nve p nve/sphere", "variable vz equal vz[1]",
            "fix av all ave/time 1 2000 3000 v_vz f_lb[3]", "run 3000"});
  const double up = -lmp.fixv("av", 1);
  const double mu = (1.2 - 0.5) / 3.0 * 0.04 / 1e-3, ah = 2.529 * 0.2, l = 3.0;
  const double c = 4.0 * M_PI / 3.0 * std::pow(ah / l, 3);
  const double k = 1.0 / (1.0 - 1.7601 * std::cbrt(c) + c - 1.5593 * c * c +
                          3.9799 * std::pow(c, 8.0 / 3.0) - 3.0734 * std::pow(c, 10.0 / 3.0));
  const double mp = 2.0 * 4.0 / 3.0 * M_PI * 0.6 * 0.6 * 0.6;
  const double expected = 40.0 / (6.0 * M_PI * mu * ah * k) / (1.0 - vol / 27.0 + mp / 27.0);
  std::printf("[ settling ] U_p %.6f expected %.6f (%.2f %%), Re %.3f\n", up, expected,
              100.0 * (up / expected - 1.0), up * 1.2 / mu);
  EXPECT_NEAR(up / expected, 1.0, 0.05);
}

// Dam break: a liquid column from a region collapses (BGK, no-slip walls).
static double dam_break(const std::string &walls, double *n0, double *n1, double *umax, double *m0)
{
  Instance lmp;
  lmp.cmds({"units lj", "atom_style sphere", "boundary f p f", "region box block 0 4 0 0.8 0 3",
            "create_box 1 box", "timestep 1e-3", "region column block 0 1 INF INF 0 2"});
  lmp.cmd("fix lb all lb/freesurface dx 0.2 nu 2.0 density 1.0 gravity 0 0 -20 region column "
          "collision bgk " +
          walls);
  lmp.cmd("run 0");
  *m0 = lmp.fixv("lb", 25);
  *n0 = lmp.fixv("lb", 26);
  lmp.cmd("run 400");
  *n1 = lmp.fixv("lb", 26);
  *umax = lmp.fixv("lb", 27);
  const double m1 = lmp.fixv("lb", 25);
  std::printf("[ dam break %s ] mass %.12g -> %.12g (rel %.2e), interface cells %g -> %g, "
              "max speed %.4f\n",
              walls.c_str(), *m0, m1, std::fabs(m1 - *m0) / *m0, *n0, *n1, *umax);
  return std::fabs(m1 - *m0) / *m0;
}

TEST(FixLBFreeSurface, RegionColumnCollapsesConservingMass)
{
  double n0, n1, umax, m0;
  const double drift = dam_break("walls x noslip", &n0, &n1, &umax, &m0);
  // The column (5 x 4 x 10 cells) starts at the atmosphere density 1: mass 200 dx^3.
  EXPECT_NEAR(m0, 200 * 0.008, 1e-12);
  EXPECT_LT(drift, 1e-12);
  EXPECT_GT(umax, 1e-3); // it moves
}

// Free-slip walls touching the free surface must exchange mass along their mirrored links
// (before the lbm_core fix this drifted +0.8 % over 400 steps with free-slip side walls).
TEST(FixLBFreeSurface, FreeSlipWallsConserveMassWithFreeSurface)
{
  double n0, n1, umax, m0;
  EXPECT_LT(dam_break("walls x freeslip zlo freeslip", &n0, &n1, &umax, &m0), 1e-12);
}

TEST(FixLBFreeSurface, SubstepsWithImpactorTrackSmallerTimeStep)
{
  // An impactor entering the liquid: dt = 2e-3 with 2 substeps (the body moves v dt_LB per LB
  // step) against dt = 1e-3 with 1 substep; the lattice is the same, only the MD step differs.
  double z[2], vz[2], mass[2][2];
  for (int run = 0; run < 2; ++run) {
    Instance lmp;
    lmp.cmds(tank);
    lmp.cmd(run == 0 ? "timestep 1e-3" : "timestep 2e-3");
    lmp.cmds({"create_atoms 1 single 2.1 2.05 3.4", "set atom 1 diameter 1.6 density 3.0",
              "group imp id 1", "velocity imp set 0 0 -2", "fix g imp gravity 20 vector 0 0 -1",
              "fix nve imp nve/sphere"});
    lmp.cmd(std::string(fluid_fix) + " bounceback_group imp substeps " + (run == 0 ? "1" : "2"));
    lmp.cmd("run 0");
    mass[run][0] = lmp.fixv("lb", 25);
    lmp.cmd(run == 0 ? "run 400" : "run 200");
    mass[run][1] = lmp.fixv("lb", 25);
    auto **x = static_cast<double **>(lammps_extract_atom(lmp.handle, "x"));
    auto **v = static_cast<double **>(lammps_extract_atom(lmp.handle, "v"));
    z[run] = x[0][2];
    vz[run] = v[0][2];
  }
  std::printf("[ substeps + impactor ] z %.6f vs %.6f, vz %.6f vs %.6f, mass drift %.2e %.2e\n",
              z[0], z[1], vz[0], vz[1], std::fabs(mass[0][1] / mass[0][0] - 1),
              std::fabs(mass[1][1] / mass[1][0] - 1));
  EXPECT_NEAR(z[1], z[0], 2e-3);
  EXPECT_NEAR(vz[1] / vz[0], 1.0, 1e-2);
  EXPECT_LT(std::fabs(mass[1][1] / mass[1][0] - 1), 1e-12);
}

// The fix's VTK files are in LAMMPS units on the box (ParaView overlays them on the dumps):
// Origin = boxlo, Spacing = dx, and the gauge pressure of the resting tank is rho_f g (H - z)
// at the cell centres (1 %, the hydrostatic profile of the test above is exact to 0.2 %).
TEST(FixLBFreeSurface, VtkOutputInLammpsUnits)
{
  Instance lmp;
  lmp.cmds(tank);
  lmp.cmd(std::string(fluid_fix) + " vtk 400 units_vtk");
  lmp.cmd("run 400");
  std::ifstream in("units_vtk_400_b0.vti", std::ios::binary);
  ASSERT_TRUE(in.good());
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(bytes.find("Origin=\"0 0 0\" Spacing=\"0.20000000000000001 0.20000000000000001 "
                       "0.20000000000000001\""),
            std::string::npos);
  // Appended arrays in order fill, density, pressure, each after its UInt64 byte count.
  const std::size_t n = 20 * 20 * 22;
  std::size_t at = bytes.find("<AppendedData encoding=\"raw\">");
  ASSERT_NE(at, std::string::npos);
  at = bytes.find('_', at) + 1;
  at += 2 * (8 + 8 * n) + 8; // skip fill and density, then the pressure count
  double worst = 0.0;
  for (int k = 0; k < 10; ++k) { // liquid cells well below the surface, column (3, 4)
    double p;
    std::memcpy(&p, bytes.data() + at + 8 * (3 + 20 * (4 + 20 * k)), 8);
    const double expected = 1.0 * 20.0 * (2.5 - (0.2 * k + 0.1));
    worst = std::max(worst, std::fabs(p / expected - 1.0));
  }
  std::printf("[ vtk units ] worst relative pressure error %.2e\n", worst);
  EXPECT_LT(worst, 0.01);
  for (const char *f : {"units_vtk_0_b0.vti", "units_vtk_400_b0.vti"}) std::remove(f);
}
