/* LBFS - lattice Boltzmann free surface plugin for LAMMPS. GPL-2.0-or-later. */
#include "lbfs_registry.h"

#include "force.h"
#include "input.h"
#include "lammps.h"
#include "modify.h"

namespace lbfs {

using namespace LAMMPS_NS;

bool register_plugin_style(const lammpsplugin_t *p, LAMMPS *lmp)
{
  const std::string kind = p->style;
  if (kind == "pair") {
    (*lmp->force->pair_map)[p->name] = (Force::PairCreator) p->creator.v1;
  } else if (kind == "fix") {
    (*lmp->modify->fix_map)[p->name] = (Modify::FixCreator) p->creator.v2;
  } else if (kind == "compute") {
    (*lmp->modify->compute_map)[p->name] = (Modify::ComputeCreator) p->creator.v2;
  } else if (kind == "command") {
    (*lmp->input->command_map)[p->name] = (Input::CommandCreator) p->creator.v1;
  } else {
    return false;
  }
  return true;
}

}  // namespace lbfs
