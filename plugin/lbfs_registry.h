/* LBFS - lattice Boltzmann free surface plugin for LAMMPS. GPL-2.0-or-later. */
// Writing a plugin style description into a LAMMPS instance's style maps. Shared by the
// `plugin` command of lmp_lbfs and by the plugin's own lbfs_register_styles() (the route for
// Debian's /usr/bin/lmp, which has no PLUGIN package).
#pragma once

#include "lammpsplugin.h"

namespace LAMMPS_NS {
class LAMMPS;
}

namespace lbfs {

// Registers one style; returns false (and leaves LAMMPS unchanged) for an unknown style kind.
bool register_plugin_style(const lammpsplugin_t *plugin, LAMMPS_NS::LAMMPS *lmp);

}  // namespace lbfs
