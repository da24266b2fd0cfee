/* LBFS - lattice Boltzmann free surface plugin for LAMMPS. GPL-2.0-or-later. */
#pragma once

#include "lammpsplugin.h"

#include <vector>

namespace lbfs {

// Every style this plugin provides, as LAMMPS plugin descriptions (handle: the dlopen handle).
std::vector<lammpsplugin_t> plugin_styles(void *handle);

}  // namespace lbfs
