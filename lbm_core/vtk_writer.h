#pragma once
// VTK ImageData output of the fluid: one .vti per block (binary, appended raw) with cell data
// fill, density, gauge pressure (rho - rho_gas)/3, velocity and cell type; with more than one
// block in the run, a .pvti that stitches them (written by rank 0).

#include "fluid.h"

#include <string>
#include <vector>

namespace lbfs {

// Writes <basename>_b<k>.vti for every block k of this process (k: global block number) and,
// if the run has several blocks, <basename>.pvti. Cell (i,j,k) is centred at (i,j,k).
// Returns the files written by this process. Throws lbfs::Error if a file cannot be written.
std::vector<std::string> write_vti(Fluid &fluid, const std::string &basename);

}    // namespace lbfs
