/* -*- c++ -*- ----------------------------------------------------------
   LBFS: fix lb/freesurface, internal header shared by its source files (not a style header):
   the lbm_core objects behind the fix (Impl) and the indices of its outputs.
     fix_lb_freesurface.cpp           keywords, units, init, outputs, extract
     fix_lb_freesurface_lattice.cpp   the lattice on LAMMPS's processor grid, setup printout
     fix_lb_freesurface_coupling.cpp  the coupled step (gather bodies, fluid steps, scatter
                                      forces)
     fix_lb_freesurface_atoms.cpp     the per-atom state that travels with the atoms
     fix_lb_freesurface_restart.cpp   restart files
------------------------------------------------------------------------- */

#ifndef LBFS_FIX_LB_FREESURFACE_IMPL_H
#define LBFS_FIX_LB_FREESURFACE_IMPL_H

#include "fix_lb_freesurface.h"

#include "lbm_core/fluid.h"
#include "lbm_core/free_surface_stepper.h"
#include "lbm_core/particles_direct_forcing.h"
#include "lbm_core/particles_moving_spheres.h"

#include "lmptype.h"

#include <memory>
#include <vector>

namespace LAMMPS_NS {
namespace lbfs_fix {

constexpr int kFacePeriodic = 0, kFaceNoSlip = 1, kFaceFreeSlip = 2;
const char *const kFaceNames[6] = {"xlo", "xhi", "ylo", "yhi", "zlo", "zhi"};
const char *const kFaceTypeNames[3] = {"periodic", "noslip", "freeslip"};

// Output vector indices (0-based here, 1-based in the docs).
constexpr int kOutBodyForce = 0;  // 3
constexpr int kOutBodyTorque = 3; // 3
constexpr int kOutWallForce = 6;  // 18: face-major, xlo xhi ylo yhi zlo zhi, then x y z
constexpr int kOutMass = 24;
constexpr int kOutInterface = 25;
constexpr int kOutMaxSpeed = 26;
constexpr int kOutBodySpeed = 27;
constexpr int kOutOutside = 28;
constexpr int kOutBuoyancy = 29; // 3: sum over coupled_group grains
constexpr int kOutInterior = 32; // 3: sum over coupled_group grains
constexpr int kImmersed = 8;     // per-atom values of lbfs::SphereImmersion
// Per-atom array: force (3), torque (3), then the grains' stresslet xx yy zz xy xz yz (6).
constexpr int kCols = 12;

} // namespace lbfs_fix

struct FixLBFSFreeSurface::Impl {
  lbfs::DomainSpec domain;
  lbfs::FluidParams params;
  std::unique_ptr<lbfs::Fluid> fluid;
  std::unique_ptr<lbfs::FreeSurfaceStepper> stepper;
  std::unique_ptr<lbfs::MovingSpheres> impactor;   // bounceback_group
  std::unique_ptr<lbfs::DirectForcing> suspension; // coupled_group
  // Bounce-back bodies: all of them on every rank, sorted by tag (index = identity).
  std::vector<tagint> bb_tags;
  std::vector<lbfs::SphereState> bb_states;
  std::vector<lbfs::SphereResponse> bb_response; // implicit Ladd term (lattice units)
  // Direct forcing: one copy per tag among this rank's owned + ghost atoms, and its atom index.
  std::vector<lbfs::SphereState> df_states;
  std::vector<int> df_index;
  // What the LB steps of one MD step sum for scatter_forces() (lattice units).
  struct StepSums {
    std::vector<double> bb_load, df_load, df_inner, df_immersed; // 6, 6, 6, kImmersed per body
    std::vector<double> df_stress;                               // 6 per grain copy
    std::vector<unsigned char> outside;                          // per grain copy
    double wall[18] = {0};
    double umax = 0.0;
  } sums;
};

} // namespace LAMMPS_NS

#endif
