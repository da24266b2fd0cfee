#pragma once
// One LAMMPS instance through the library API with the LBFS plugin loaded (LBFS_PLUGIN_PATH),
// for the LAMMPS-driven GoogleTests.
#include "plugin_command.h"

#include "lammps.h"
#include "library.h"

#include <cmath>
#include <string>
#include <vector>

namespace lbfs_test {

struct Instance {
  void *handle;
  Instance()
  {
    const char *args[] = {"lbfs_test", "-log", "none", "-screen", "none", "-nocite"};
    handle = lammps_open_no_mpi(6, const_cast<char **>(args), nullptr);
    lbfs::install_plugin_command(static_cast<LAMMPS_NS::LAMMPS *>(handle));
    cmd("plugin load " LBFS_PLUGIN_PATH);
  }
  ~Instance() { lammps_close(handle); }
  Instance(const Instance &) = delete;
  Instance &operator=(const Instance &) = delete;
  void cmd(const std::string &c) { lammps_command(handle, c.c_str()); }
  void cmds(const std::vector<std::string> &cs)
  {
    for (const auto &c : cs) cmd(c);
  }
  // Element i (1-based) of fix ID's global vector.
  double fixv(const char *id, int i)
  {
    void *p = lammps_extract_fix(handle, id, 0, 1, i - 1, 0);
    const double v = p ? *static_cast<double *>(p) : NAN;
    lammps_free(p);
    return v;
  }
  // Per-atom vector of atom index i (0-based), component k.
  double atom3(const char *name, int i, int k)
  {
    auto **a = static_cast<double **>(lammps_extract_atom(handle, name));
    return a ? a[i][k] : NAN;
  }
};

} // namespace lbfs_test
