// Loading the LBFS plugin into a LAMMPS instance through the library API, registering its
// styles and using one, as an embedding application (or lmp_lbfs) does.
#include "plugin_command.h"

#include "lammps.h"
#include "library.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace {

// The styles the project ships; a style added to plugin/ must be added here too.
const std::vector<std::pair<std::string, std::string>> shipped_styles = {
    {"command", "lbfs/info"},
    {"pair", "granular/suspension"},
    {"fix", "wall/suspension"},
    {"fix", "lb/freesurface"},
};

std::string read_file(const std::string &path)
{
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Instance {
  void *handle;
  explicit Instance(const char *log)
  {
    const char *args[] = {"lbfs_test", "-log", log, "-screen", "none", "-nocite"};
    handle = lammps_open_no_mpi(6, const_cast<char **>(args), nullptr);
    lbfs::install_plugin_command(static_cast<LAMMPS_NS::LAMMPS *>(handle));
  }
  ~Instance() { lammps_close(handle); }
  void cmd(const std::string &c) { lammps_command(handle, c.c_str()); }
};

}    // namespace

TEST(PluginApi, LoadRegistersEveryShippedStyle)
{
  Instance lmp("none");
  for (const auto &s : shipped_styles)
    EXPECT_FALSE(lammps_has_style(lmp.handle, s.first.c_str(), s.second.c_str()))
        << s.first << " " << s.second << " exists before loading";
  lmp.cmd("plugin load " LBFS_PLUGIN_PATH);
  for (const auto &s : shipped_styles)
    EXPECT_TRUE(lammps_has_style(lmp.handle, s.first.c_str(), s.second.c_str()))
        << s.first << " " << s.second << " not registered";
}

TEST(PluginApi, LoadedCommandRunsAndListIsLogged)
{
  const std::string log = "plugin_api_test.log";
  {
    Instance lmp(log.c_str());
    lmp.cmd("plugin load " LBFS_PLUGIN_PATH);
    lmp.cmd("plugin list");
    lmp.cmd("lbfs/info");
  }
  const std::string text = read_file(log);
  EXPECT_NE(text.find("registered command style lbfs/info"), std::string::npos) << text;
  EXPECT_NE(text.find("command style lbfs/info from " LBFS_PLUGIN_PATH), std::string::npos)
      << text;
  // lbfs/info reports the LAMMPS it was built for: the host's version.
  EXPECT_NE(text.find("built for LAMMPS 29 Sep 2021"), std::string::npos) << text;
  const auto listing = text.find("LBFS styles:\n");
  ASSERT_NE(listing, std::string::npos) << text;
  for (const auto &s : shipped_styles)
    EXPECT_NE(text.find("  " + s.first + " " + s.second + "\n", listing), std::string::npos)
        << s.first << " " << s.second << " missing from lbfs/info";
}

// Using a loaded style end to end: the lubrication vector case of suspension-model.md (equal
// spheres, gap 0.01, v1 = (1,1,0), w1 = (0,0,-1), subtracted Jeffrey-Onishi form, mu_f = 1)
// must come out of LAMMPS's force array as F1 = (-464.2055, -24.5800, 0), T1 = (0,0,31.1958).
TEST(PluginApi, LoadedPairStyleGivesReferenceLubricationForce)
{
  Instance lmp("none");
  lmp.cmd("plugin load " LBFS_PLUGIN_PATH);
  for (const char *c :
       {"units lj", "atom_style sphere", "atom_modify map array", "boundary f f f",
        "region box block -6 6 -6 6 -6 6", "create_box 1 box",
        "create_atoms 1 single 0 0 0 units box", "create_atoms 1 single -2.01 0 0 units box",
        "set type 1 diameter 2.0 density 1.0", "comm_modify vel yes",
        "pair_style granular/suspension viscosity 1.0",
        "pair_coeff * * normal hooke 4000 damping gamma 0 tangential none "
        "lubrication jeffrey_onishi 1e-3 0.67 0.5 0.43 lubrication/form subtracted "
        "lubrication/prefactor 1 repulsion none",
        "velocity all set 0 0 0 units box", "set atom 1 vx 1 vy 1 vz 0",
        "set atom 1 omega 0 0 -1", "run 0 post no"})
    lmp.cmd(c);
  auto tag = static_cast<int *>(lammps_extract_atom(lmp.handle, "id"));
  const int nlocal = *static_cast<int *>(lammps_extract_global(lmp.handle, "nlocal"));
  int i = -1;
  for (int k = 0; k < nlocal; ++k)
    if (tag[k] == 1) i = k;
  ASSERT_GE(i, 0);
  auto f = static_cast<double **>(lammps_extract_atom(lmp.handle, "f"));
  auto t = static_cast<double **>(lammps_extract_atom(lmp.handle, "torque"));
  ASSERT_NE(f, nullptr);
  // Tolerance: the reference values are given to 4 decimals.
  EXPECT_NEAR(f[i][0], -464.2055, 1e-3);
  EXPECT_NEAR(f[i][1], -24.5800, 1e-3);
  EXPECT_NEAR(f[i][2], 0.0, 1e-9);
  EXPECT_NEAR(t[i][2], 31.1958, 1e-3);
}
