/* LBFS - lattice Boltzmann free surface plugin for LAMMPS. GPL-2.0-or-later. */
#ifdef COMMAND_CLASS
// clang-format off
CommandStyle(lbfs/info,LBFSInfo);
// clang-format on
#else

#ifndef LBFS_INFO_H
#define LBFS_INFO_H

#include "command.h"

namespace LAMMPS_NS {

// `lbfs/info`: prints the LBFS version, the LAMMPS it was built for and every LBFS style.
class LBFSInfo : public Command {
 public:
  LBFSInfo(class LAMMPS *lmp) : Command(lmp) {}
  void command(int, char **) override;
};

}    // namespace LAMMPS_NS

#endif
#endif
