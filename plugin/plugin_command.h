/* LBFS - lattice Boltzmann free surface plugin for LAMMPS. GPL-2.0-or-later. */
// The `plugin` command of lmp_lbfs: the PLUGIN package's syntax (`plugin load <file>`,
// `plugin list`) for a LAMMPS library built without that package (Debian's). Unlike the
// stock command, a file that cannot be loaded is a hard error naming it and the loader's
// message, and a plugin compiled for another LAMMPS version is refused.
#pragma once

#include "command.h"

namespace LAMMPS_NS {

class LBFSPluginCommand : public Command {
 public:
  LBFSPluginCommand(class LAMMPS *lmp) : Command(lmp) {}
  void command(int narg, char **arg) override;

 private:
  void load(const char *file);
  void list();
};

}    // namespace LAMMPS_NS

namespace lbfs {
// Adds the `plugin` command to an instance (lmp_lbfs does this before reading its input).
void install_plugin_command(LAMMPS_NS::LAMMPS *lmp);
}    // namespace lbfs
