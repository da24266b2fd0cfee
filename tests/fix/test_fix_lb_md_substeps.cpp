// fix lb/freesurface: the hydrodynamic load of a bounce-back body as LAMMPS sees it between and
// over LB steps (docs/fix_lb_freesurface.md, "The force between LB steps"). At one lattice step
// dt_LB the fluid is the same whatever the MD step, so a body on a prescribed path gives one
// sequence of LB-step loads L_j (md_substeps 1, substeps 1), and the others follow from it:
// md_substeps n holds the mean of the last two, (L_j + L_(j-1))/2, on all n MD steps of the
// interval; substeps n gives the mean of the MD step's n LB steps. Also: the half not yet
// given travels in the restart record.
#include "lammps_instance.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace {

using lbfs_test::Instance;

// 20 x 20 x 22 cells (dx 0.2), periodic x/y, walls in z, liquid 12.5 cells deep; dt_LB = 1e-3.
// tau 0.52: the lattice's period-2 ringing after voxel events is barely damped (as in the main
// job at substeps 8, tau 0.509).
void tank(Instance &lmp, double dt, const std::string &steps)
{
  lmp.cmds({"units lj", "atom_style sphere", "atom_modify map array", "boundary p p f",
            "region box block 0 4 0 4 0 4.4", "create_box 1 box",
            "timestep " + std::to_string(dt)});
  // Radius 0.8 (4 cells), bottom 0.1 above the surface, on a prescribed path down at 2
  // (lattice 0.01 per LB step) through the surface; off the lattice's symmetry planes, so that
  // no two nodes tie for the last place of the constant-volume voxelisation (a tie is decided
  // by the last bit of the position, which differs with the MD step). Density 1e4: the
  // implicit Ladd term then moves the wall by h F/(M + h K) ~ 1e-9 lattice, and the loads of
  // substeps 1 (implicit) and n > 1 (explicit) differ by ~3e-6 of the load (measured: 1e4 vs
  // 1e8).
  lmp.cmds({"create_atoms 1 single 2.1137 2.0531 3.4", "set atom 1 diameter 1.6 density 1e4",
            "group imp id 1", "fix mv imp move linear 0 0 -2"});
  lmp.cmd("fix lb all lb/freesurface dx 0.2 tau 0.52 density 1.0 gravity 0 0 -20 "
          "fill_height 2.5 bounceback_group imp " +
          steps);
}

// rms of the step-to-step change of x
double rms_change(const std::vector<double> &x)
{
  double s = 0.0;
  for (std::size_t j = 1; j < x.size(); ++j) s += (x[j] - x[j - 1]) * (x[j] - x[j - 1]);
  return std::sqrt(s / static_cast<double>(x.size() - 1));
}

} // namespace

TEST(FixLBMdSubsteps, HeldForceIsTheMeanOfTwoLbSteps)
{
  const int nlb = 240; // LB steps: the body crosses the surface (2.4 cells)
  std::vector<double> L;
  {
    Instance lmp;
    tank(lmp, 1e-3, "");
    lmp.cmd("run 0");
    for (int j = 0; j < nlb; ++j) {
      lmp.cmd("run 1 pre no post no");
      L.push_back(lmp.fixv("lb", 3));
    }
  }
  double scale = 0.0;
  for (double v : L) scale = std::max(scale, std::fabs(v));
  const double ring1 = rms_change(L);
  std::printf("[ md_substeps ] LB-step load: max |Fz| %.4f, rms step change %.4f\n", scale, ring1);
  ASSERT_GT(scale, 0.0);
  // The case rings: the step-to-step change is a sizeable part of the load (else the test
  // below could not tell a mean from a hold).
  EXPECT_GT(ring1, 0.05 * scale);

  for (int n : {2, 4}) {
    // md_substeps n at dt = dt_LB / n: the LB step j runs at MD step n j (its body position
    // that of step j at dt_LB) and A_j acts on it and the n - 1 MD steps after it, in the
    // output and on the atom; the impulse given is that of the fluid less the pending half.
    Instance lmp;
    tank(lmp, 1e-3 / n, "md_substeps " + std::to_string(n));
    lmp.cmd("run 0");
    std::vector<double> A;
    auto mean2 = [&L](int j) { return j < 0 ? 0.0 : 0.5 * (L[j] + (j > 0 ? L[j - 1] : 0.0)); };
    double worst = 0.0, worst_atom = 0.0, given = 0.0, taken = 0.0;
    for (int j = 0; j < nlb; ++j) {
      for (int k = 0; k < n; ++k) { // MD steps n j + 1 .. n (j + 1): the last one is LB step j
        lmp.cmd("run 1 pre no post no");
        const double a = k < n - 1 ? mean2(j - 1) : mean2(j);
        worst_atom = std::max(worst_atom, std::fabs(lmp.atom3("f", 0, 2) - a));
      }
      A.push_back(lmp.fixv("lb", 3));
      worst = std::max(worst, std::fabs(A.back() - mean2(j)));
      given += A.back();
      taken += L[j];
    }
    const double pending = 0.5 * L.back();
    const double ring = rms_change(A);
    std::printf("[ md_substeps %d ] max |A_j - (L_j + L_j-1)/2| %.2e (output), %.2e (atom); "
                "impulse given - (fluid - pending) %.2e; rms step change %.4f (%.3f of md 1)\n",
                n, worst, worst_atom, given - (taken - pending), ring, ring / ring1);
    // Same fluid, same path: equal to round-off (positions x0 + v t differ in the last bit).
    EXPECT_LT(worst, 1e-9 * scale);
    EXPECT_LT(worst_atom, 1e-9 * scale);
    EXPECT_LT(std::fabs(given - (taken - pending)), 1e-9 * scale * nlb);
    // The two-step mean halves the step change of a period-2 signal exactly and leaves the
    // smooth part: below half of the held single steps' here.
    EXPECT_LT(ring, 0.5 * ring1);
  }

  for (int n : {2, 4}) {
    // substeps n at dt = n dt_LB: the mean of the MD step's n LB steps (explicit Ladd term:
    // ~3e-6 of the load, above; tolerance 1e-5 of it).
    Instance lmp;
    tank(lmp, 1e-3 * n, "substeps " + std::to_string(n));
    lmp.cmd("run 0");
    double worst = 0.0;
    for (int k = 0; k < nlb / n; ++k) {
      lmp.cmd("run 1 pre no post no");
      double mean = 0.0;
      for (int j = n * k; j < n * (k + 1); ++j) mean += L[j] / n;
      worst = std::max(worst, std::fabs(lmp.fixv("lb", 3) - mean));
    }
    std::printf("[ substeps %d ] max |F - mean of its LB steps| %.2e\n", n, worst);
    EXPECT_LT(worst, 1e-5 * scale);
  }
}

// A restart between two LB steps under md_substeps 3 continues bitwise as the uninterrupted
// run: the held force (per atom) and the pending half (the fix's record, version 5) travel.
// The same record with its pending half zeroed must differ: the half matters.
TEST(FixLBMdSubsteps, RestartCarriesThePendingHalf)
{
  const std::vector<std::string> bodies = {
      "create_atoms 1 single 2.1 2.05 2.6", "set atom 1 diameter 1.6 density 3.0",
      "group imp id 1", "velocity imp set 0 0 -2"};
  const std::vector<std::string> motion = {"fix g imp gravity 20 vector 0 0 -1",
                                           "fix nve imp nve/sphere"};
  const std::string fix = "fix lb all lb/freesurface dx 0.2 tau 0.52 density 1.0 gravity 0 0 "
                          "-20 fill_height 2.5 bounceback_group imp md_substeps 3";
  auto state = [](Instance &lmp) {
    std::vector<double> s;
    for (const char *q : {"x", "v", "f"})
      for (int k = 0; k < 3; ++k) s.push_back(lmp.atom3(q, 0, k));
    for (int i = 1; i <= 29; ++i) s.push_back(lmp.fixv("lb", i));
    return s;
  };
  auto set_up = [&](Instance &lmp) {
    lmp.cmds({"units lj", "atom_style sphere", "atom_modify map array", "boundary p p f",
              "region box block 0 4 0 4 0 4.4", "create_box 1 box", "timestep 3.333333333333e-4"});
    lmp.cmds(bodies);
    lmp.cmds(motion);
    lmp.cmd(fix);
  };
  std::vector<double> ref;
  {
    Instance a;
    set_up(a);
    a.cmd("run 301");
    ref = state(a);
  }
  {
    Instance b;
    set_up(b);
    b.cmd("run 151"); // the last LB step at MD step 150: mid-interval
    b.cmd("write_restart mds_half.restart");
  }
  // The pending half in the record: after the header, the name, B and the held load, then
  // B again and 6 B doubles.
  std::string bytes;
  {
    std::ifstream in("mds_half.restart", std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const double magic = 20211205.0;
  const std::size_t at = bytes.find(std::string(reinterpret_cast<const char *>(&magic), 8));
  ASSERT_NE(at, std::string::npos);
  double hdr[10], nheld = 0.0, npend = 0.0;
  std::memcpy(hdr, bytes.data() + at, sizeof hdr);
  EXPECT_EQ(hdr[1], 5.0);
  std::size_t tail = at + static_cast<std::size_t>(hdr[9]) * 8 + 4096;
  std::memcpy(&nheld, bytes.data() + tail, 8);
  tail += 8 * (1 + 6 * static_cast<std::size_t>(nheld));
  std::memcpy(&npend, bytes.data() + tail, 8);
  ASSERT_EQ(npend, 1.0);
  double pend_z = 0.0;
  std::memcpy(&pend_z, bytes.data() + tail + 8 * 3, 8);
  EXPECT_NE(pend_z, 0.0);
  std::string zeroed = bytes;
  std::memset(&zeroed[tail + 8], 0, 6 * 8);
  {
    std::ofstream out("mds_zeroed.restart", std::ios::binary);
    out << zeroed;
  }
  // The side file is named inside the record: the zeroed copy reads the same lattice.
  double diff[2] = {0.0, 0.0};
  for (int c = 0; c < 2; ++c) {
    Instance r;
    r.cmd(std::string("read_restart ") + (c == 0 ? "mds_half.restart" : "mds_zeroed.restart"));
    r.cmds(motion);
    r.cmd(fix);
    r.cmd("run 150");
    const std::vector<double> s = state(r);
    for (std::size_t k = 0; k < s.size(); ++k) diff[c] = std::max(diff[c], std::fabs(s[k] - ref[k]));
  }
  std::printf("[ md_substeps restart ] pending Fz %.6e (lattice); max |diff| vs uninterrupted: "
              "%.3e with it, %.3e with it zeroed\n",
              pend_z, diff[0], diff[1]);
  EXPECT_EQ(diff[0], 0.0);
  EXPECT_GT(diff[1], 0.0);
  std::remove("mds_zeroed.restart");
}
