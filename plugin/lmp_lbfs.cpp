/* LBFS - lattice Boltzmann free surface plugin for LAMMPS. GPL-2.0-or-later. */
// lmp_lbfs: the LAMMPS executable on Debian's liblammps.so, plus the `plugin` command that
// Debian's build lacks, so that input scripts starting with `plugin load <path>` run
// unchanged here and in a PLUGIN-enabled LAMMPS of the same version.

#include "plugin_command.h"

#include "input.h"
#include "lammps.h"

#include <mpi.h>

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  auto lmp = new LAMMPS_NS::LAMMPS(argc, argv, MPI_COMM_WORLD);
  lbfs::install_plugin_command(lmp);
  lmp->input->file();
  delete lmp;
  MPI_Barrier(MPI_COMM_WORLD);
  MPI_Finalize();
  return 0;
}
