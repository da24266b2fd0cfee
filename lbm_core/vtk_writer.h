#pragma once
// VTK ImageData output of the fluid: one .vti per block (binary, appended raw) with cell data
// fill, density, gauge pressure (rho - rho_gas)/3, velocity and cell type; with more than one
// block in the run, a .pvti that stitches them (written by rank 0).

#include "fluid.h"

#include <string>
#include <vector>

namespace lbfs {

// Units of the written file. Default: lattice units, cell (i,j,k) centred at (i,j,k). A caller
// with physical units (the LAMMPS fix) gives the corner of cell (0,0,0), the spacing, and the
// factors that turn lattice density, velocity and gauge pressure into its units, so the file
// opens in ParaView on top of the particles.
struct VtkUnits {
  double origin[3] = {-0.5, -0.5, -0.5};
  double spacing = 1.0;
  double density = 1.0, velocity = 1.0, pressure = 1.0;
};

// Writes <basename>_b<k>.vti for every block k of this process (k: global block number) and,
// if the run has several blocks, <basename>.pvti. Returns the files written by this process.
// Throws lbfs::Error if a file cannot be written.
std::vector<std::string> write_vti(Fluid &fluid, const std::string &basename, const VtkUnits &units = {});

}    // namespace lbfs
