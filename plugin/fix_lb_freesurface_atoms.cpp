/* ----------------------------------------------------------------------
   LBFS: fix lb/freesurface, the per-atom state that travels with the atoms: hydrodynamic force
   and torque, the grains' previous velocities, the immersion sums of the reverse
   communication; exchange, restart, forward and reverse communication, memory.
------------------------------------------------------------------------- */

#include "fix_lb_freesurface.h"
#include "fix_lb_freesurface_impl.h"

#include "lbfs_mpi_check.h"

#include "lbm_core/fluid.h"
#include "lbm_core/free_surface_stepper.h"
#include "lbm_core/halo_exchange_mpi.h"
#include "lbm_core/particles_direct_forcing.h"
#include "lbm_core/particles_moving_spheres.h"
#include "lbm_core/vtk_writer.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "memory.h"
#include "modify.h"
#include "region.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <unordered_map>

using namespace LAMMPS_NS;
using namespace FixConst;
using namespace LAMMPS_NS::lbfs_fix;

/* ----------------------------------------------------------------------
   per-atom hydrodynamic force and torque: stored with the atoms (exchange, restart) so that
   a continued run applies the last step's forces in its first half-kick
------------------------------------------------------------------------- */

void FixLBFSFreeSurface::grow_arrays(int nmax)
{
  memory->grow(hforce_, nmax, kCols, "lb/freesurface:hforce");
  memory->grow(vprev_, nmax, 6, "lb/freesurface:vprev");
  memory->grow(immersed_, nmax, kImmersed, "lb/freesurface:immersed");
  for (int i = nmax_; i < nmax; ++i) {
    for (int k = 0; k < kCols; ++k) hforce_[i][k] = 0.0;
    for (int k = 0; k < 6; ++k) vprev_[i][k] = 0.0;
  }
  nmax_ = nmax;
  array_atom = hforce_;
}

void FixLBFSFreeSurface::copy_arrays(int i, int j, int /*delflag*/)
{
  for (int k = 0; k < kCols; ++k) hforce_[j][k] = hforce_[i][k];
  for (int k = 0; k < 6; ++k) vprev_[j][k] = vprev_[i][k];
}

int FixLBFSFreeSurface::pack_exchange(int i, double *buf)
{
  for (int k = 0; k < kCols; ++k) buf[k] = hforce_[i][k];
  for (int k = 0; k < 6; ++k) buf[kCols + k] = vprev_[i][k];
  return kCols + 6;
}

int FixLBFSFreeSurface::unpack_exchange(int nlocal, double *buf)
{
  for (int k = 0; k < kCols; ++k) hforce_[nlocal][k] = buf[k];
  for (int k = 0; k < 6; ++k) vprev_[nlocal][k] = buf[kCols + k];
  return kCols + 6;
}

int FixLBFSFreeSurface::pack_restart(int i, double *buf)
{
  buf[0] = 13; // LAMMPS convention: first value = count including itself
  for (int k = 0; k < 6; ++k) buf[1 + k] = hforce_[i][k];
  for (int k = 0; k < 6; ++k) buf[7 + k] = vprev_[i][k];
  return 13;
}

void FixLBFSFreeSurface::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int i = 0; i < nth; ++i) m += static_cast<int>(extra[nlocal][m]);
  const int count = static_cast<int>(extra[nlocal][m++]);
  for (int k = 0; k < 6; ++k) hforce_[nlocal][k] = extra[nlocal][m++];
  // Older files (7 values) hold no previous velocities: setup() takes the current ones.
  if (count >= 13) {
    for (int k = 0; k < 6; ++k) vprev_[nlocal][k] = extra[nlocal][m++];
    vprev_valid_ = true;
  }
}

int FixLBFSFreeSurface::size_restart(int /*nlocal*/)
{
  return 13;
}

int FixLBFSFreeSurface::maxsize_restart()
{
  return 13;
}

// Forward: the previous velocities of the ghosts' owners (a ghost copy may hold the nodes).
int FixLBFSFreeSurface::pack_forward_comm(int n, int *list, double *buf, int /*pbc_flag*/,
                                          int * /*pbc*/)
{
  int m = 0;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 6; ++k) buf[m++] = vprev_[list[i]][k];
  return m;
}

void FixLBFSFreeSurface::unpack_forward_comm(int n, int first, double *buf)
{
  int m = 0;
  for (int i = first; i < first + n; ++i)
    for (int k = 0; k < 6; ++k) vprev_[i][k] = buf[m++];
}

int FixLBFSFreeSurface::pack_reverse_comm(int n, int first, double *buf)
{
  int m = 0;
  for (int i = first; i < first + n; ++i) {
    for (int k = 0; k < kCols; ++k) buf[m++] = hforce_[i][k];
    for (int k = kCols; k < reverse_width_; ++k) buf[m++] = immersed_[i][k - kCols];
  }
  return m;
}

void FixLBFSFreeSurface::unpack_reverse_comm(int n, int *list, double *buf)
{
  int m = 0;
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < kCols; ++k) hforce_[list[i]][k] += buf[m++];
    for (int k = kCols; k < reverse_width_; ++k) immersed_[list[i]][k - kCols] += buf[m++];
  }
}

double FixLBFSFreeSurface::memory_usage()
{
  double bytes = (kCols + 6.0 + kImmersed) * sizeof(double) * nmax_;
  if (impl_ && impl_->fluid)
    for (const lbfs::Block &b : impl_->fluid->blocks())
      bytes += static_cast<double>(b.bytes());
  return bytes;
}
