// Loading the LBFS plugin into a LAMMPS instance through the library API, registering its
// styles and using one, as an embedding application (or lmp_lbfs) does.
#include "plugin_command.h"

#include "lammps.h"
#include "library.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace {

// The styles the project ships; a style added to plugin/ must be added here too.
const std::vector<std::pair<std::string, std::string>> shipped_styles = {
    {"command", "lbfs/info"},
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
  EXPECT_NE(text.find("LBFS styles:\n  command lbfs/info"), std::string::npos) << text;
}
