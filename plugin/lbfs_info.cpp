/* LBFS - lattice Boltzmann free surface plugin for LAMMPS. GPL-2.0-or-later. */
#include "lbfs_info.h"

#include "lbfs_plugin.h"

#include "lbm_core/simd.h"

#include "error.h"
#include "utils.h"
#include "version.h"

#include <string>

using namespace LAMMPS_NS;

void LBFSInfo::command(int narg, char **)
{
  if (narg != 0) error->all(FLERR, "Illegal lbfs/info command: it takes no arguments");
  std::string out = "LBFS " LBFS_VERSION_STRING " (built for LAMMPS " LAMMPS_VERSION
                    ", " LAMMPS_UPDATE ")\nLBFS styles:\n";
  for (const auto &p : lbfs::plugin_styles(nullptr))
    out += std::string("  ") + p.style + " " + p.name + "\n";
  // the vector kernels in use (README "Building by hand"; LBFS_SIMD lowers the level)
  out += std::string("LBFS SIMD kernels: ") + lbfs::simd::name(lbfs::simd::level()) + "\n";
  utils::logmesg(lmp, out);
}
