/* ----------------------------------------------------------------------
   LBFS: fix lb/freesurface. The plumbing between LAMMPS and lbm_core:
   keywords and units, the lattice on LAMMPS's processor grid, the Verlet hooks, the global
   output vector, per-atom hydrodynamic forces, and the rank-count independent restart.
   The physics lives in lbm_core (docs/lbm_core.md); this file only converts and moves data.
------------------------------------------------------------------------- */

#include "fix_lb_freesurface.h"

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

namespace {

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

} // namespace

/* ----------------------------------------------------------------------
   every rank's values, concatenated in rank order, on every rank
------------------------------------------------------------------------- */

std::vector<double> FixLBFSFreeSurface::allgather_doubles(const std::vector<double> &mine,
                                                          MPI_Comm comm)
{
  int nprocs = 1;
  LBFS_MPI(MPI_Comm_size, comm, &nprocs);
  const int n = static_cast<int>(mine.size());
  std::vector<int> counts(nprocs), displs(nprocs);
  LBFS_MPI(MPI_Allgather, &n, 1, MPI_INT, counts.data(), 1, MPI_INT, comm);
  int total = 0;
  for (int p = 0; p < nprocs; ++p) {
    displs[p] = total;
    total += counts[p];
  }
  std::vector<double> all(total);
  LBFS_MPI(MPI_Allgatherv, mine.data(), n, MPI_DOUBLE, all.data(), counts.data(), displs.data(),
           MPI_DOUBLE, comm);
  return all;
}

/* ---------------------------------------------------------------------- */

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

/* ---------------------------------------------------------------------- */

FixLBFSFreeSurface::FixLBFSFreeSurface(LAMMPS *lmp, int narg, char **arg)
    : Fix(lmp, narg, arg), impl_(new Impl)
{
  if (domain->dimension != 3) error->all(FLERR, "Fix lb/freesurface requires a 3d simulation");
  // One lattice fills the box: a second fluid would double the coupling forces. (A fix that
  // replaces one with the same ID is not in the list: LAMMPS deleted it before this call.)
  for (int i = 0; i < modify->nfix; ++i)
    if (modify->fix[i] && strcmp(modify->fix[i]->style, style) == 0)
      error->all(FLERR,
                 "Fix lb/freesurface: fix {} is already a lb/freesurface fluid; only one fix "
                 "lb/freesurface may be defined (unfix {} first, or reuse its ID)",
                 modify->fix[i]->id, modify->fix[i]->id);
  if (domain->triclinic)
    error->all(FLERR, "Fix lb/freesurface requires an orthogonal (non-triclinic) box");

  for (int d = 0; d < 3; ++d)
    for (int side = 0; side < 2; ++side)
      face_type_[2 * d + side] = domain->periodicity[d] ? kFacePeriodic : kFaceNoSlip;

  auto need = [&](int iarg, int n, const char *kw, const char *what) {
    if (iarg + n >= narg)
      error->all(FLERR, "Illegal fix lb/freesurface command: {} needs {}", kw, what);
  };
  // Numbers are checked here so that the message names the keyword.
  auto number = [&](const char *kw, const char *s) {
    if (!utils::is_double(s))
      error->all(FLERR, "Illegal fix lb/freesurface command: {} expects a number, got '{}'", kw, s);
    return utils::numeric(FLERR, s, false, lmp);
  };
  auto integer = [&](const char *kw, const char *s) {
    if (!utils::is_integer(s))
      error->all(FLERR, "Illegal fix lb/freesurface command: {} expects an integer, got '{}'", kw,
                 s);
    return utils::inumeric(FLERR, s, false, lmp);
  };
  auto positive = [&](const char *kw, const char *s, const char *what) {
    const double v = number(kw, s);
    if (!(v > 0.0) || !std::isfinite(v))
      error->all(FLERR, "Illegal fix lb/freesurface command: {} must be {}, got {}", kw, what, s);
    return v;
  };

  int iarg = 3;
  while (iarg < narg) {
    const std::string kw = arg[iarg];
    if (kw == "dx") {
      need(iarg, 1, "dx", "a lattice spacing (length units, > 0)");
      dx_ = positive("dx", arg[iarg + 1], "a positive length");
      iarg += 2;
    } else if (kw == "nu") {
      need(iarg, 1, "nu", "a kinematic viscosity (length^2/time, > 0)");
      nu_ = positive("nu", arg[iarg + 1], "a positive kinematic viscosity (length^2/time)");
      nu_given_ = true;
      iarg += 2;
    } else if (kw == "tau") {
      need(iarg, 1, "tau", "a relaxation time (lattice units, > 0.5)");
      tau_in_ = number("tau", arg[iarg + 1]);
      if (!(tau_in_ > 0.5))
        error->all(FLERR, "Illegal fix lb/freesurface command: tau must be > 0.5, got {}",
                   arg[iarg + 1]);
      tau_given_ = true;
      iarg += 2;
    } else if (kw == "density") {
      need(iarg, 1, "density", "the fluid density (mass/length^3, > 0)");
      rho_f_ = positive("density", arg[iarg + 1], "a positive density (mass/length^3)");
      iarg += 2;
    } else if (kw == "atmosphere") {
      need(iarg, 1, "atmosphere", "the atmosphere density (lattice units, > 0)");
      rho_gas_ = positive("atmosphere", arg[iarg + 1], "a positive density in lattice units");
      iarg += 2;
    } else if (kw == "gravity") {
      need(iarg, 3, "gravity", "three components gx gy gz (length/time^2)");
      for (int d = 0; d < 3; ++d) {
        gravity_[d] = number("gravity", arg[iarg + 1 + d]);
        if (!std::isfinite(gravity_[d]))
          error->all(FLERR, "Illegal fix lb/freesurface command: gravity components must be "
                            "finite numbers");
      }
      iarg += 4;
    } else if (kw == "fill_height") {
      need(iarg, 1, "fill_height", "a z coordinate (length units) of the initial surface");
      fill_height_ = number("fill_height", arg[iarg + 1]);
      fill_mode_ = 1;
      iarg += 2;
    } else if (kw == "region") {
      need(iarg, 1, "region", "the ID of a region holding the initial liquid");
      region_id_ = arg[iarg + 1];
      if (domain->find_region(region_id_) < 0)
        error->all(FLERR, "Illegal fix lb/freesurface command: region {} does not exist",
                   region_id_);
      fill_mode_ = 2;
      iarg += 2;
    } else if (kw == "walls") {
      parse_walls(narg, arg, iarg);
    } else if (kw == "coupled_group" || kw == "bounceback_group") {
      need(iarg, 1, kw.c_str(), "a group ID (or none)");
      const std::string gname = arg[iarg + 1];
      int bit = 0;
      if (gname != "none") {
        const int igroup = group->find(gname);
        if (igroup < 0)
          error->all(FLERR, "Illegal fix lb/freesurface command: {} {} is not a group", kw, gname);
        bit = group->bitmask[igroup];
      }
      if (kw == "coupled_group") {
        coupled_group_ = gname == "none" ? "" : gname;
        coupled_bit_ = bit;
      } else {
        bb_group_ = gname == "none" ? "" : gname;
        bb_bit_ = bit;
      }
      iarg += 2;
    } else if (kw == "collision") {
      need(iarg, 1, "collision", "bgk or trt");
      const std::string m = arg[iarg + 1];
      if (m == "bgk")
        collision_ = 0;
      else if (m == "trt")
        collision_ = 1;
      else
        error->all(FLERR, "Illegal fix lb/freesurface command: collision {} (allowed: bgk, trt)",
                   m);
      iarg += 2;
    } else if (kw == "vtk") {
      need(iarg, 2, "vtk", "N (steps, >= 0) and a file prefix");
      vtk_every_ = integer("vtk", arg[iarg + 1]);
      if (vtk_every_ < 0)
        error->all(FLERR, "Illegal fix lb/freesurface command: vtk N must be >= 0, got {}",
                   arg[iarg + 1]);
      vtk_prefix_ = arg[iarg + 2];
      iarg += 3;
    } else if (kw == "substeps") {
      need(iarg, 1, "substeps", "the number of LB steps per MD step (integer >= 1)");
      substeps_ = integer("substeps", arg[iarg + 1]);
      if (substeps_ < 1)
        error->all(FLERR, "Illegal fix lb/freesurface command: substeps must be >= 1, got {}",
                   arg[iarg + 1]);
      iarg += 2;
    } else if (kw == "md_substeps") {
      need(iarg, 1, "md_substeps", "the number of MD steps per LB step (integer >= 1)");
      md_substeps_ = integer("md_substeps", arg[iarg + 1]);
      if (md_substeps_ < 1)
        error->all(FLERR, "Illegal fix lb/freesurface command: md_substeps must be >= 1, got {}",
                   arg[iarg + 1]);
      iarg += 2;
    } else if (kw == "convention") {
      need(iarg, 1, "convention", "physical or authors");
      const std::string c = arg[iarg + 1];
      if (c == "physical")
        physical_grains_ = true;
      else if (c == "authors")
        physical_grains_ = false;
      else
        error->all(FLERR,
                   "Illegal fix lb/freesurface command: convention {} (allowed: physical, "
                   "authors)",
                   c);
      iarg += 2;
    } else if (kw == "max_speed") {
      need(iarg, 1, "max_speed", "a lattice speed in (0, 0.25]");
      max_speed_ = number("max_speed", arg[iarg + 1]);
      if (!(max_speed_ > 0.0 && max_speed_ <= 0.25))
        error->all(FLERR,
                   "Illegal fix lb/freesurface command: max_speed must lie in "
                   "(0, 0.25], got {}",
                   arg[iarg + 1]);
      iarg += 2;
    } else {
      error->all(FLERR,
                 "Illegal fix lb/freesurface command: unknown keyword {} (allowed: dx nu tau "
                 "density atmosphere gravity fill_height region walls coupled_group "
                 "bounceback_group collision vtk substeps md_substeps convention max_speed)",
                 kw);
    }
  }

  if (dx_ <= 0.0) error->all(FLERR, "Illegal fix lb/freesurface command: dx is required");
  if (nu_given_ == tau_given_)
    error->all(FLERR, "Illegal fix lb/freesurface command: give exactly one of nu or tau");
  if (rho_f_ <= 0.0) error->all(FLERR, "Illegal fix lb/freesurface command: density is required");
  if (fill_mode_ == 1 && !(fill_height_ >= domain->boxlo[2] && fill_height_ <= domain->boxhi[2]))
    error->all(FLERR,
               "Illegal fix lb/freesurface command: fill_height {} lies outside the box in z "
               "({} to {}); the initial surface must lie within the box",
               fill_height_, domain->boxlo[2], domain->boxhi[2]);
  if (substeps_ > 1 && md_substeps_ > 1)
    error->all(FLERR, "Illegal fix lb/freesurface command: substeps {} and md_substeps {}: give "
                      "at most one of them > 1 (several LB steps per MD step, or several MD "
                      "steps per LB step)",
               substeps_, md_substeps_);
  if (!coupled_group_.empty() && coupled_group_ == bb_group_)
    error->all(FLERR, "Illegal fix lb/freesurface command: coupled_group and bounceback_group "
                      "must differ");

  // LAMMPS boundaries: p must pair with periodic, f with a wall; s/m move the box faces.
  for (int d = 0; d < 3; ++d)
    for (int side = 0; side < 2; ++side) {
      const int b = domain->boundary[d][side];
      if (b >= 2)
        error->all(FLERR,
                   "Fix lb/freesurface requires fixed (f) or periodic (p) boundaries, "
                   "{} is shrink-wrapped",
                   kFaceNames[2 * d + side]);
    }

  // Outputs, per-atom array, restart.
  vector_flag = 1;
  size_vector = kNumOutputs;
  global_freq = 1;
  extvector = 0;
  peratom_flag = 1;
  size_peratom_cols = kCols;
  peratom_freq = 1;
  restart_global = 1;
  restart_peratom = 1;
  restart_file = 1; // the lattice: fix_lb_freesurface_restart.cpp
  comm_reverse = kCols + kImmersed;
  comm_forward = 6;
  maxexchange = kCols + 6; // pack_exchange
  nevery = 1;
  zero_outputs();

  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  for (int i = 0; i < atom->nmax; ++i) {
    for (int k = 0; k < kCols; ++k) hforce_[i][k] = 0.0;
    for (int k = 0; k < 6; ++k) vprev_[i][k] = 0.0;
  }

  compute_units();
}

/* ---------------------------------------------------------------------- */

FixLBFSFreeSurface::~FixLBFSFreeSurface()
{
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(hforce_);
  memory->destroy(vprev_);
  memory->destroy(immersed_);
}

/* ---------------------------------------------------------------------- */

int FixLBFSFreeSurface::setmask()
{
  return POST_FORCE | END_OF_STEP;
}

/* ----------------------------------------------------------------------
   walls FACE TYPE [FACE TYPE ...]; FACE = x y z (both faces) or xlo ... zhi
------------------------------------------------------------------------- */

void FixLBFSFreeSurface::parse_walls(int narg, char **arg, int &iarg)
{
  ++iarg;
  int npairs = 0;
  while (iarg + 1 < narg) {
    const std::string face = arg[iarg];
    int lo = -1, hi = -1;
    if (face == "x" || face == "y" || face == "z") {
      lo = 2 * (face[0] - 'x');
      hi = lo + 1;
    } else {
      for (int f = 0; f < 6; ++f)
        if (face == kFaceNames[f]) lo = hi = f;
    }
    if (lo < 0) break; // next keyword
    const std::string type = arg[iarg + 1];
    int t = -1;
    for (int k = 0; k < 3; ++k)
      if (type == kFaceTypeNames[k]) t = k;
    if (t < 0)
      error->all(FLERR,
                 "Illegal fix lb/freesurface command: walls {} {} (allowed types: "
                 "noslip, freeslip, periodic)",
                 face, type);
    for (int f = lo; f <= hi; ++f) {
      const int d = f / 2;
      if (domain->periodicity[d] && t != kFacePeriodic)
        error->all(FLERR,
                   "Illegal fix lb/freesurface command: walls {} {}: the LAMMPS box is "
                   "periodic in {} (use periodic or change the boundary command)",
                   face, type, "xyz"[d]);
      if (!domain->periodicity[d] && t == kFacePeriodic)
        error->all(FLERR,
                   "Illegal fix lb/freesurface command: walls {} periodic: the LAMMPS "
                   "box is not periodic in {} (allowed: noslip, freeslip)",
                   face, "xyz"[d]);
      face_type_[f] = t;
    }
    iarg += 2;
    ++npairs;
  }
  if (npairs == 0)
    error->all(FLERR, "Illegal fix lb/freesurface command: walls needs FACE TYPE pairs "
                      "(FACE: x y z xlo xhi ylo yhi zlo zhi; TYPE: noslip freeslip periodic)");
}

/* ----------------------------------------------------------------------
   units: LAMMPS in, lattice inside. Lattice density 1 is rho_f, lattice spacing dx,
   lattice step dt_lb = dt md_substeps / substeps.
------------------------------------------------------------------------- */

void FixLBFSFreeSurface::compute_units()
{
  dt_lb_ = update->dt * md_substeps_ / substeps_;
  if (nu_given_) {
    nu_lat_ = nu_ * dt_lb_ / (dx_ * dx_);
    tau_ = 0.5 + 3.0 * nu_lat_;
  } else {
    tau_ = tau_in_;
    nu_lat_ = (tau_ - 0.5) / 3.0;
    nu_ = nu_lat_ * dx_ * dx_ / dt_lb_;
  }
  for (int d = 0; d < 3; ++d) g_lat_[d] = gravity_[d] * dt_lb_ * dt_lb_ / dx_;
  u_scale_ = dx_ / dt_lb_;
  m_scale_ = rho_f_ * dx_ * dx_ * dx_;
  f_scale_ = m_scale_ * dx_ / (dt_lb_ * dt_lb_);
  mu_ = rho_f_ * nu_;
}

/* ---------------------------------------------------------------------- */

void FixLBFSFreeSurface::init()
{
  if (domain->box_change)
    error->all(FLERR, "Fix lb/freesurface does not support a changing box (fix deform, "
                      "fix box/relax, shrink-wrapping) or changing sub-domains (fix balance)");
  if (comm->layout == Comm::LAYOUT_TILED)
    error->all(FLERR, "Fix lb/freesurface requires a brick processor grid (comm_style brick, "
                      "no balance rcb)");
  if (utils::strmatch(update->integrate_style, "^respa"))
    error->all(FLERR, "Fix lb/freesurface does not support run_style respa");

  compute_units();
  if (built_ && dt_lb_ != dt_lb_built_)
    error->all(FLERR,
               "Fix lb/freesurface: the time step changed after the lattice was built "
               "(LB step {} -> {}); the lattice units are fixed once the fluid exists",
               dt_lb_built_, dt_lb_);
  if (!(tau_ > 0.5))
    error->all(FLERR, "Fix lb/freesurface: tau = {} must be > 0.5 (lattice nu = {})", tau_,
               nu_lat_);
  if (tau_ < 0.51)
    error->warning(FLERR,
                   "Fix lb/freesurface: tau = {:.6g} is close to 0.5; BGK/TRT become "
                   "unstable (tau = 1/2 + 3 nu dt_LB/dx^2: increase nu, decrease dx or "
                   "substeps)",
                   tau_);
  if (tau_ > 2.0)
    error->warning(FLERR,
                   "Fix lb/freesurface: tau = {:.6g} > 2 loses accuracy at walls "
                   "(decrease nu, increase dx or substeps)",
                   tau_);
  const double glat =
      std::sqrt(g_lat_[0] * g_lat_[0] + g_lat_[1] * g_lat_[1] + g_lat_[2] * g_lat_[2]);
  if (glat > 0.01)
    error->all(FLERR,
               "Fix lb/freesurface: lattice gravity {} > 0.01 (decrease the time step "
               "or increase substeps)",
               glat);

  if (fill_mode_ == 2 && domain->find_region(region_id_) < 0)
    error->all(FLERR, "Fix lb/freesurface: region {} does not exist any more", region_id_);
  for (const std::string *g : {&coupled_group_, &bb_group_})
    if (!g->empty() && group->find(*g) < 0)
      error->all(FLERR, "Fix lb/freesurface: group {} does not exist any more", *g);
  if (!coupled_group_.empty() || !bb_group_.empty()) {
    if (!atom->sphere_flag)
      error->all(FLERR, "Fix lb/freesurface: coupled_group/bounceback_group need atom_style "
                        "sphere (radius, omega, torque)");
    coupled_bit_ = coupled_group_.empty() ? 0 : group->bitmask[group->find(coupled_group_)];
    bb_bit_ = bb_group_.empty() ? 0 : group->bitmask[group->find(bb_group_)];
    // An atom in both groups would be coupled twice. One reduction: {in both, largest
    // coupled radius, -smallest coupled radius} (max of -r is -min r).
    double red[3] = {0.0, 0.0, -HUGE_VAL};
    for (int i = 0; i < atom->nlocal; ++i) {
      if ((atom->mask[i] & coupled_bit_) && (atom->mask[i] & bb_bit_)) red[0] = 1.0;
      if (atom->mask[i] & coupled_bit_) {
        red[1] = std::max(red[1], atom->radius[i]);
        red[2] = std::max(red[2], -atom->radius[i]);
      }
    }
    LBFS_MPI(MPI_Allreduce, MPI_IN_PLACE, red, 3, MPI_DOUBLE, MPI_MAX, world);
    const double rall = red[1], rmin = -red[2];
    if (red[0] > 0.0)
      error->all(FLERR, "Fix lb/freesurface: an atom belongs to both coupled_group and "
                        "bounceback_group");
    check_grain_resolution(rmin);
    // Ghost copies of suspended particles need their velocity (u_p of the forcing).
    if (coupled_bit_ && comm->nprocs > 1 && !comm->ghost_velocity)
      error->all(FLERR, "Fix lb/freesurface: coupled_group on several MPI ranks needs "
                        "comm_modify vel yes (ghost particles must carry v and omega)");
    // Direct forcing sums each rank's nodes onto local and ghost atoms, then reverse-
    // communicates: every particle reaching into a sub-domain must be a ghost there.
    if (coupled_bit_ && comm->nprocs > 1 && comm->get_comm_cutoff() < rall + dx_)
      error->all(FLERR,
                 "Fix lb/freesurface: the ghost cutoff {} is shorter than the largest "
                 "coupled_group radius + dx = {}; use comm_modify cutoff",
                 comm->get_comm_cutoff(), rall + dx_);
  }
}

/* ----------------------------------------------------------------------
   coupled_group grains must span lattice nodes (docs/fix_lb_freesurface.md, Restrictions):
   a grain of radius <= sqrt(3)/2 dx can sit between nodes and cover none (no fluid force
   at all); below 2 dx the number of forced nodes, i.e. its hydrodynamic volume, varies with
   its position by up to 30 % rms (6.5 % at 2 dx, 26 % at 1 dx). rmin: smallest radius, all
   ranks.
------------------------------------------------------------------------- */

void FixLBFSFreeSurface::check_grain_resolution(double rmin)
{
  if (!coupled_bit_ || !std::isfinite(rmin)) return; // no coupled grain
  const double a = rmin / dx_;
  if (a <= 0.5 * std::sqrt(3.0))
    error->all(FLERR,
               "Fix lb/freesurface: coupled_group grain radius {} = {:.4g} dx is too small "
               "for direct forcing: at radius <= 0.866 dx (sqrt(3)/2) a grain between "
               "lattice nodes covers none and feels no fluid force; use a smaller dx, "
               "larger grains or bounceback_group",
               rmin, a);
  if (a < 2.0 && comm->me == 0)
    error->warning(FLERR,
                   "Fix lb/freesurface: coupled_group grain radius {} = {:.4g} dx is below "
                   "2 dx: the number of nodes it covers, i.e. its hydrodynamic volume, "
                   "changes with its position on the lattice (2 to 8 nodes at 1 dx, rms 26 %); "
                   "radius >= 2 dx is advised (the seed paper uses 5 dx)",
                   rmin, a);
}

/* ----------------------------------------------------------------------
   global box -> cells; my sub-domain -> offset and extent (error if not on lattice planes)
------------------------------------------------------------------------- */

void FixLBFSFreeSurface::map_lattice(int offset[3], int extent[3])
{
  const double tol = 1e-6;
  for (int d = 0; d < 3; ++d) {
    const double n = domain->prd[d] / dx_;
    nglobal_[d] = static_cast<int>(std::lround(n));
    if (nglobal_[d] < 1 || std::fabs(n - nglobal_[d]) > tol * std::max(1.0, n))
      error->all(FLERR,
                 "Fix lb/freesurface: the box length in {} ({}) is not a multiple of "
                 "dx ({}): {} cells",
                 "xyz"[d], domain -> prd[d], dx_, n);
  }
  int bad = 0;
  for (int d = 0; d < 3; ++d) {
    const double lo = (domain->sublo[d] - domain->boxlo[d]) / dx_;
    const double hi = (domain->subhi[d] - domain->boxlo[d]) / dx_;
    const long ilo = std::lround(lo), ihi = std::lround(hi);
    if (std::fabs(lo - ilo) > tol * std::max(1.0, lo) ||
        std::fabs(hi - ihi) > tol * std::max(1.0, hi) || ihi <= ilo)
      bad = 1;
    offset[d] = static_cast<int>(ilo);
    extent[d] = static_cast<int>(ihi - ilo);
  }
  int any = 0;
  LBFS_MPI(MPI_Allreduce, &bad, &any, 1, MPI_INT, MPI_MAX, world);
  if (any)
    error->all(FLERR,
               "Fix lb/freesurface: the LAMMPS sub-domains do not lie on lattice planes "
               "({} x {} x {} cells on a {} x {} x {} processor grid); choose the box, "
               "dx and the processors command so that every sub-domain holds a whole "
               "number of cells (and do not use balance)",
               nglobal_[0], nglobal_[1], nglobal_[2], comm->procgrid[0], comm->procgrid[1],
               comm->procgrid[2]);
}

/* ---------------------------------------------------------------------- */

void FixLBFSFreeSurface::build_lattice()
{
  int offset[3], extent[3];
  map_lattice(offset, extent);
  for (int d = 0; d < 3; ++d) {
    my_offset_[d] = offset[d];
    my_extent_[d] = extent[d];
  }

  Impl &m = *impl_;
  m.domain.size = {nglobal_[0], nglobal_[1], nglobal_[2]};
  for (int f = 0; f < 6; ++f)
    m.domain.faces[f] =
        face_type_[f] == kFacePeriodic
            ? lbfs::FaceType::kPeriodic
            : (face_type_[f] == kFaceNoSlip ? lbfs::FaceType::kNoSlip : lbfs::FaceType::kFreeSlip);
  dt_lb_built_ = dt_lb_;
  m.params.tau = tau_;
  m.params.collision = collision_ == 0 ? lbfs::Collision::kBgk : lbfs::Collision::kTrt;
  m.params.gravity = {g_lat_[0], g_lat_[1], g_lat_[2]};
  m.params.rho0 = 1.0;
  m.params.rho_gas = rho_gas_;

  // lbm_core's exchange on LAMMPS's processor grid, over LAMMPS's communicator.
  lbfs::ProcessGrid grid;
  for (int d = 0; d < 3; ++d) {
    grid.dims[d] = comm->procgrid[d];
    grid.coords[d] = comm->myloc[d];
    grid.neighbours[d][0] = comm->procneigh[d][0];
    grid.neighbours[d][1] = comm->procneigh[d][1];
  }
  try {
    auto halo = std::make_unique<lbfs::MpiHaloExchange>(
        m.domain, world, grid, lbfs::Int3{offset[0], offset[1], offset[2]},
        lbfs::Int3{extent[0], extent[1], extent[2]});
    m.fluid = std::make_unique<lbfs::Fluid>(m.domain, m.params, std::move(halo));
  } catch (lbfs::Error &e) {
    error->all(FLERR, "Fix lb/freesurface: {}", e.what());
  }

  const bool restored = !restart_state_.empty();
  if (restored) {
    restore_state();
  } else {
    // Initial liquid at rest with the hydrostatic density of F = rho0 g:
    // rho = rho_gas + 3 rho0 g.(x_surface - x) along gravity (exactly linear, fluid.md).
    const double h = dx_;
    const double *blo = domain->boxlo;
    Region *region = nullptr;
    if (fill_mode_ == 2) {
      region = domain->regions[domain->find_region(region_id_)];
      region->prematch();
    }
    const double top = fill_mode_ == 1 ? (fill_height_ - blo[2]) / h : 0.0;
    const double rg = rho_gas_;
    // Along a periodic z the hydrostatic profile cannot close: start uniform there.
    const double gz = domain->periodicity[2] ? 0.0 : g_lat_[2];
    const int nz = nglobal_[2];
    auto init = [&](lbfs::Int3 g) {
      lbfs::CellInit ci;
      const double zc = g.z + 0.5;
      if (fill_mode_ == 0) {
        ci.type = lbfs::kLiquid;
        ci.rho = rg - 3.0 * gz * (nz - zc);
      } else if (fill_mode_ == 1) {
        ci.rho = rg - 3.0 * gz * (top - zc);
        if (g.z + 1 <= top) {
          ci.type = lbfs::kLiquid;
        } else if (g.z < top) {
          ci.type = lbfs::kInterface;
          ci.fill = top - g.z;
        } else {
          ci.type = lbfs::kGas;
        }
      } else {
        const double x = blo[0] + (g.x + 0.5) * h, y = blo[1] + (g.y + 0.5) * h,
                     z = blo[2] + (g.z + 0.5) * h;
        ci.type = region->match(x, y, z) ? lbfs::kLiquid : lbfs::kGas;
        ci.rho = rg;
      }
      if (!(ci.rho > 0.0)) ci.rho = rg;
      return ci;
    };
    try {
      m.fluid->initialize(init);
    } catch (lbfs::Error &e) {
      // A bad cell is seen by its owner only (the others may wait in the exchange): one.
      error->one(FLERR, "Fix lb/freesurface: {}", e.what());
    }
  }
  try {
    if (bb_bit_) m.impactor = std::make_unique<lbfs::MovingSpheres>(*m.fluid);
    if (coupled_bit_) m.suspension = std::make_unique<lbfs::DirectForcing>(*m.fluid);
    gather_bodies();
    if (m.impactor) {
      // After a restart the restored flags already hold the bodies' solid cells; MovingSpheres
      // treats solid cells it does not own as foreign solids and would skip them. Hand them back
      // as empty cells (they hold no mass: fill = mass = 0) so that place() re-adopts exactly
      // the same cells; their PDFs are kept, so the continued run is bitwise the same.
      if (restored)
        for (lbfs::Block &b : m.fluid->blocks())
          for (std::size_t c = 0; c < b.ncells(); ++c)
            if (lbfs::is_moving_solid(b.type(c))) b.set_type(c, lbfs::kGas);
      m.impactor->set_spheres(m.bb_states);
      m.impactor->place(*m.fluid); // initial voxelisation, before the stepper measures mass
    }
    // The couplings' sweeps run in this order around stream-collide: bounce-back first (it
    // changes cell types), then direct forcing (applied inside the kernel, loads summed after).
    lbfs::Couplings couplings;
    if (m.impactor) couplings.push_back(m.impactor.get());
    if (m.suspension) couplings.push_back(m.suspension.get());
    m.stepper = std::make_unique<lbfs::FreeSurfaceStepper>(*m.fluid, lbfs::FreeSurfaceOptions{},
                                                           couplings);
    if (comm->me == 0)
      utils::logmesg(lmp, "fix lb/freesurface {}: one LB step, sweep by sweep:\n{}", id,
                     m.stepper->schedule());
  } catch (lbfs::Error &e) {
    error->all(FLERR, "Fix lb/freesurface: {}", e.what());
  }
  built_ = true;
}

/* ---------------------------------------------------------------------- */

void FixLBFSFreeSurface::setup(int /*vflag*/)
{
  if (!built_) {
    build_lattice();
  } else {
    int offset[3], extent[3];
    map_lattice(offset, extent);
    int changed = 0, any = 0;
    for (int d = 0; d < 3; ++d) changed |= offset[d] != my_offset_[d] || extent[d] != my_extent_[d];
    LBFS_MPI(MPI_Allreduce, &changed, &any, 1, MPI_INT, MPI_MAX, world);
    if (any)
      error->all(FLERR, "Fix lb/freesurface: the LAMMPS sub-domains changed since the lattice "
                        "was built (balance or processors?); the lattice cannot follow");
  }

  wall_warned_ = false; // the wall-contact warning of gather_bodies(): once per run
  const double body = max_body_speed() / u_scale_; // collective: all ranks

  // Compressibility of the liquid column: the hydrostatic density rises by 3 g_lb H_lb from the
  // surface to the bottom (fluid.md, "Body force"); H_lb = liquid depth along gravity in cells,
  // measured from the lattice (liquid and interface cells; along z without gravity on the
  // liquid, for the speed estimate below). Only gravity along walled axes builds a column (on a
  // periodic axis the fluid starts uniform, build_lattice). Collective.
  double gcol[3];
  for (int d = 0; d < 3; ++d) gcol[d] = domain->periodicity[d] ? 0.0 : g_lat_[d];
  const double glat = std::sqrt(gcol[0] * gcol[0] + gcol[1] * gcol[1] + gcol[2] * gcol[2]);
  double depth = 0.0; // H_lb
  {
    const double gdir[3] = {glat > 0.0 ? gcol[0] / glat : 0.0, glat > 0.0 ? gcol[1] / glat : 0.0,
                            glat > 0.0 ? gcol[2] / glat : 1.0};
    double ext[2] = {-HUGE_VAL, -HUGE_VAL}; // {max, -min} of the cell centres along gdir
    for (const lbfs::Block &b : impl_->fluid->blocks()) {
      const lbfs::Int3 e = b.extent(), o = b.offset();
      for (int z = 0; z < e.z; ++z)
        for (int y = 0; y < e.y; ++y)
          for (int x = 0; x < e.x; ++x) {
            if (!lbfs::is_fluid(b.type(b.index(x, y, z)))) continue;
            const double s = gdir[0] * (o.x + x) + gdir[1] * (o.y + y) + gdir[2] * (o.z + z);
            ext[0] = std::max(ext[0], s);
            ext[1] = std::max(ext[1], -s);
          }
    }
    LBFS_MPI(MPI_Allreduce, MPI_IN_PLACE, ext, 2, MPI_DOUBLE, MPI_MAX, world);
    if (std::isfinite(ext[0]) && std::isfinite(ext[1])) depth = ext[0] + ext[1] + 1.0;
  }
  const double drho = 3.0 * glat * depth;
  if (drho > 0.01 && !units_printed_) {
    const std::string what = fmt::format(
        "Fix lb/freesurface: the hydrostatic density range of the liquid, 3 g_lb H_lb = "
        "{:.3g} ({:.3g} %, g_lb = {:.3g}, H_lb = {:.6g} cells of liquid along gravity)",
        drho, 100.0 * drho, glat, depth);
    const char *remedy =
        "the lattice fluid is compressible (c_s^2 = 1/3): use a finer dx, or a smaller "
        "time step at fixed nu (through tau: dt_LB = (tau - 1/2) dx^2 / (3 nu)), or, for a "
        "closed box with no free surface, no gravity on the liquid and fix gravity on the "
        "bodies with their excess weight (1 - rho_f/rho_s) g";
    if (drho > 0.1)
      error->all(FLERR, "{} exceeds 10 %; {}", what, remedy);
    if (comm->me == 0) error->warning(FLERR, "{} exceeds 1 %; {}", what, remedy);
  }

  // Mach number a body starting at rest will reach (docs/fix_lb_freesurface.md, "Units"): the
  // lesser of the free-fall speed over the liquid depth, sqrt(2 a H) with a = F/(m + m_f/2),
  // and the Stokes settling speed F/(6 pi mu R); both are upper bounds of the real speed.
  // F = m g_body - rho_f V g_liquid, g_body the sum of the fix gravity instances acting on it.
  double est[2] = {0.0, 0.0}; // {speed, 1 if it is the Stokes estimate}
  if ((coupled_bit_ | bb_bit_) && atom->rmass) {
    std::vector<std::pair<int, const double *>> gfix;
    for (int f = 0; f < modify->nfix; ++f) {
      int dim = 0;
      if (!utils::strmatch(modify->fix[f]->style, "^gravity")) continue;
      const auto *gv = static_cast<const double *>(modify->fix[f]->extract("gvec", dim));
      if (gv) gfix.emplace_back(modify->fix[f]->groupbit, gv);
    }
    for (int i = 0; i < atom->nlocal; ++i) {
      if (!(atom->mask[i] & (coupled_bit_ | bb_bit_))) continue;
      const double m = atom->rmass[i], r = atom->radius[i];
      const double vol = 4.0 / 3.0 * M_PI * r * r * r;
      double F[3];
      for (int k = 0; k < 3; ++k) F[k] = -rho_f_ * vol * gravity_[k];
      for (const auto &g : gfix)
        if (atom->mask[i] & g.first)
          for (int k = 0; k < 3; ++k) F[k] += m * g.second[k];
      const double fn = std::sqrt(F[0] * F[0] + F[1] * F[1] + F[2] * F[2]);
      const double a = fn / (m + 0.5 * rho_f_ * vol);
      const double h = depth * dx_;
      const double u_ff = std::sqrt(2.0 * a * h), u_st = fn / (6.0 * M_PI * mu_ * r);
      const double u = std::min(u_ff, u_st);
      if (u > est[0]) {
        est[0] = u;
        est[1] = u_st < u_ff ? 1.0 : 0.0;
      }
    }
    // The largest estimate over ranks, with its kind: max of (speed, kind) pairs.
    struct {
      double v;
      int rank;
    } mine{est[0], comm->me}, top{0.0, 0};
    LBFS_MPI(MPI_Allreduce, &mine, &top, 1, MPI_DOUBLE_INT, MPI_MAXLOC, world);
    LBFS_MPI(MPI_Bcast, est, 2, MPI_DOUBLE, top.rank, world);
    est[0] /= u_scale_;
  }

  if (!units_printed_ && comm->me == 0) {
    utils::logmesg(
        lmp,
        "fix lb/freesurface {}: lattice {} x {} x {} cells on {} x {} x {} procs\n"
        "  dx = {:.6g}, dt_LB = {:.6g} ({} LB step(s) per MD step, {} MD step(s) per LB step), "
        "density = {:.6g}\n"
        "  lattice nu = {:.6g}, tau = {:.6g} ({}), g_lattice = ({:.6g}, {:.6g}, {:.6g})\n"
        "  dynamic viscosity = {:.6g}, atmosphere density (lattice) = {:.6g}\n"
        "  fastest body: lattice speed {:.4g}, Mach {:.4g}\n"
        "  hydrostatic density range 3 g_lb H_lb = {:.4g} (H_lb = {:.6g} cells of liquid "
        "along gravity)\n"
        "  estimated body speed from rest: lattice speed {:.4g}, Mach {:.4g} ({})\n",
        id, nglobal_[0], nglobal_[1], nglobal_[2], comm->procgrid[0], comm->procgrid[1],
        comm->procgrid[2], dx_, dt_lb_, substeps_, md_substeps_, rho_f_, nu_lat_, tau_,
        collision_ == 0 ? "bgk" : "trt", g_lat_[0], g_lat_[1], g_lat_[2], mu_, rho_gas_, body,
        body * std::sqrt(3.0), drho, depth, est[0], est[0] * std::sqrt(3.0),
        !(coupled_bit_ | bb_bit_) ? "no coupled body"
        : est[1] > 0.0            ? "Stokes settling speed F/(6 pi mu R)"
                                  : "free fall over the liquid depth, sqrt(2 a H)");
  }
  units_printed_ = true;
  check_body_speed(body, true);

  // Diagnostics of the current state (a continued run shows the last step's values).
  if (lb_steps_ == 0) {
    outputs_[kOutMass] = impl_->fluid->total_mass() * m_scale_;
    long long nif = 0;
    for (const lbfs::Block &b : impl_->fluid->blocks()) {
      const lbfs::Int3 e = b.extent();
      for (int z = 0; z < e.z; ++z)
        for (int y = 0; y < e.y; ++y)
          for (int x = 0; x < e.x; ++x) nif += b.type(b.index(x, y, z)) == lbfs::kInterface;
    }
    outputs_[kOutInterface] = static_cast<double>(impl_->fluid->halo().sum(nif));
  }

  // The initial state in the VTK series (step 0 of the first run).
  if (vtk_every_ > 0 && lb_steps_ == 0 && update->ntimestep % vtk_every_ == 0) write_vtk();

  // Suspended particles must start inside the liquid (their centre cell liquid).
  if (coupled_bit_ && lb_steps_ == 0) {
    const int n = count_outside_liquid();
    if (n > 0)
      error->all(FLERR,
                 "Fix lb/freesurface: {} coupled_group particle(s) start outside the "
                 "liquid (centre cell not liquid); place suspended particles inside the "
                 "initial liquid",
                 n);
  }

  // The interior-fluid term needs the grains' previous velocities: a new run without them
  // starts from the current ones; before the first fluid step the grains get the buoyancy of
  // full immersion (their centre cells are liquid) instead of no force at all.
  if (physical_grains_ && coupled_bit_) {
    if (!vprev_valid_) remember_grain_motion();
    if (lb_steps_ == 0)
      for (int i = 0; i < atom->nlocal; ++i)
        if (atom->mask[i] & coupled_bit_) {
          const double vol = 4.0 / 3.0 * M_PI * std::pow(atom->radius[i], 3);
          for (int k = 0; k < 3; ++k) hforce_[i][k] = -rho_f_ * vol * gravity_[k];
        }
  }

  // Hydrodynamic forces of the last step act again in the first half-kick of this run, as
  // they would have in an uninterrupted run.
  double **f = atom->f;
  double **torque = atom->torque;
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; ++i) {
    for (int k = 0; k < 3; ++k) f[i][k] += hforce_[i][k];
    if (torque)
      for (int k = 0; k < 3; ++k) torque[i][k] += hforce_[i][3 + k];
  }
}

/* ----------------------------------------------------------------------
   post_force: x(t+dt) and v(t+dt/2) are current; advance the fluid by one MD step
   (substeps LB steps) and add the hydrodynamic forces to f/torque.
------------------------------------------------------------------------- */

void FixLBFSFreeSurface::post_force(int /*vflag*/)
{
  // md_substeps n: the fluid advances on every n-th MD step (by Delta t_LB = n Delta t); in
  // between the grains and bodies get the hydrodynamic forces of its last step again, so the
  // impulse over the n MD steps is that of the LB step.
  if (md_substeps_ > 1 && update->ntimestep % md_substeps_ != 0) {
    apply_hydro_forces();
    return;
  }
  const double body = max_body_speed() / u_scale_;
  check_body_speed(body, false);
  advance_fluid();
  outputs_[kOutBodySpeed] = body;
}

void FixLBFSFreeSurface::apply_hydro_forces()
{
  double **f = atom->f;
  double **torque = atom->torque;
  for (int i = 0; i < atom->nlocal; ++i) {
    for (int k = 0; k < 3; ++k) f[i][k] += hforce_[i][k];
    if (torque)
      for (int k = 0; k < 3; ++k) torque[i][k] += hforce_[i][3 + k];
  }
}

/* ---------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   The coupled step, in three parts: the bodies from LAMMPS to the lattice, the fluid steps of
   this MD step, the hydrodynamic forces back to the atoms.
------------------------------------------------------------------------- */

void FixLBFSFreeSurface::advance_fluid()
{
  // Previous velocities of the grains' ghost copies (interior-fluid term).
  if (physical_grains_ && coupled_bit_ && vprev_valid_) comm->forward_comm_fix(this, 6);
  gather_bodies();
  step_fluid();
  scatter_forces();
}

// substeps_ LB steps with the bodies on their straight path over this MD step; the loads,
// wall forces and immersion sums of every step are summed into impl_->sums.
void FixLBFSFreeSurface::step_fluid()
{
  Impl &m = *impl_;
  const bool interior = physical_grains_ && coupled_bit_ && vprev_valid_;
  const std::size_t nbb = m.bb_states.size(), ndf = m.df_states.size();
  Impl::StepSums &sum = m.sums;
  sum.bb_load.assign(6 * nbb, 0.0);
  sum.df_load.assign(6 * ndf, 0.0);
  sum.df_stress.assign(6 * ndf, 0.0);
  sum.df_inner.assign(physical_grains_ ? 6 * ndf : 0, 0.0);
  sum.df_immersed.assign(physical_grains_ ? kImmersed * ndf : 0, 0.0);
  sum.outside.assign(ndf, 0);
  std::vector<double> &bb_load = sum.bb_load, &df_load = sum.df_load, &df_inner = sum.df_inner,
                      &df_immersed = sum.df_immersed, &df_stress = sum.df_stress;
  std::vector<lbfs::SphereState> df_prev;
  if (interior) { // the same copies as df_states, with last step's velocities (lattice units)
    df_prev = m.df_states;
    for (std::size_t p = 0; p < ndf; ++p)
      for (int k = 0; k < 3; ++k) {
        df_prev[p].v[k] = vprev_[m.df_index[p]][k] / u_scale_;
        df_prev[p].omega[k] = vprev_[m.df_index[p]][3 + k] * dt_lb_;
      }
  }
  double *wall = sum.wall;
  for (int k = 0; k < 18; ++k) wall[k] = 0.0;
  double &umax = sum.umax;
  umax = 0.0;
  std::vector<unsigned char> &outside_flag = sum.outside;
  for (int s = 0; s < substeps_; ++s) {
    try {
      // Substep s of n: the bodies move on a straight line at v(t + dt/2) and reach x(t + dt)
      // in the last substep (v_lat is in cells per LB step).
      const double back = static_cast<double>(substeps_ - 1 - s);
      auto at_substep = [back](std::vector<lbfs::SphereState> st) {
        if (back != 0.0)
          for (lbfs::SphereState &b : st)
            for (int k = 0; k < 3; ++k) b.x[k] -= back * b.v[k];
        return st;
      };
      if (m.impactor) {
        m.impactor->set_spheres(at_substep(m.bb_states));
        // Implicit Ladd term (docs/fix_lb_freesurface.md, "Bounce-back bodies: implicit
        // coupling") where one LB step is one MD step; explicit with substeps / md_substeps.
        const bool implicit = substeps_ == 1 && md_substeps_ == 1;
        m.impactor->set_response(implicit ? m.bb_response : std::vector<lbfs::SphereResponse>{});
      }
      if (m.suspension) {
        m.suspension->set_particles(at_substep(m.df_states));
        // The grains' velocity changes once per MD step: in the first substep.
        if (interior && s == 0) m.suspension->set_previous_motion(df_prev);
      }
      m.stepper->step();
    } catch (lbfs::UnstableError &e) {
      error->one(FLERR,
                 "Fix lb/freesurface: the fluid became unstable at LB step {} "
                 "(MD step {}): {}",
                 lb_steps_ + 1, update->ntimestep, e.what());
    } catch (lbfs::Error &e) {
      error->one(FLERR, "Fix lb/freesurface: {}", e.what());
    }
    ++lb_steps_;
    const lbfs::StepStats &st = m.stepper->stats();
    for (int f = 0; f < 6; ++f)
      for (int k = 0; k < 3; ++k) wall[3 * f + k] += st.wall_force[f][k];
    umax = std::max(umax, st.max_velocity);
    if (m.impactor) {
      const auto &ld = m.impactor->loads();
      for (std::size_t b = 0; b < nbb; ++b)
        for (int k = 0; k < 3; ++k) {
          bb_load[6 * b + k] += ld[b].force[k];
          bb_load[6 * b + 3 + k] += ld[b].torque[k];
        }
    }
    if (m.suspension) {
      const auto &ld = m.suspension->loads();
      for (std::size_t p = 0; p < ndf; ++p)
        for (int k = 0; k < 3; ++k) {
          df_load[6 * p + k] += ld[p].force[k];
          df_load[6 * p + 3 + k] += ld[p].torque[k];
        }
      // Symmetric part of the stresslet, xx yy zz xy xz yz (the antisymmetric part is the
      // torque already in df_load).
      const auto &sl = m.suspension->stresslets();
      static constexpr int kA[6] = {0, 1, 2, 0, 0, 1}, kB[6] = {0, 1, 2, 1, 2, 2};
      for (std::size_t p = 0; p < ndf; ++p)
        for (int k = 0; k < 6; ++k)
          df_stress[6 * p + k] +=
              0.5 * (sl[p].s[3 * kA[k] + kB[k]] + sl[p].s[3 * kB[k] + kA[k]]);
      if (physical_grains_) {
        const auto &in = m.suspension->interior_loads();
        const auto &im = m.suspension->immersion();
        for (std::size_t p = 0; p < ndf; ++p) {
          for (int k = 0; k < 3; ++k) {
            df_inner[6 * p + k] += in[p].force[k];
            df_inner[6 * p + 3 + k] += in[p].torque[k];
          }
          double *q = &df_immersed[kImmersed * p];
          q[0] += im[p].weight;
          q[1] += im[p].nodes;
          for (int k = 0; k < 3; ++k) {
            q[2 + k] += im[p].weighted_r[k];
            q[5 + k] += im[p].r[k];
          }
        }
      }
      const auto &flag = m.suspension->outside_liquid();
      for (std::size_t p = 0; p < ndf && p < flag.size(); ++p)
        if (flag[p]) outside_flag[p] = 1;
    }
  }

}

// Hydrodynamic force and torque of the LB steps onto the atoms: bounce-back bodies (summed over
// ranks), direct-forced grains (ghost copies reverse-communicated; buoyancy and interior term
// under convention physical); the output vector.
void FixLBFSFreeSurface::scatter_forces()
{
  Impl &m = *impl_;
  const std::size_t nbb = m.bb_states.size(), ndf = m.df_states.size();
  Impl::StepSums &sum = m.sums;
  const std::vector<double> &bb_load = sum.bb_load, &df_load = sum.df_load,
                            &df_inner = sum.df_inner, &df_immersed = sum.df_immersed,
                            &df_stress = sum.df_stress;
  const std::vector<unsigned char> &outside_flag = sum.outside;
  const double *wall = sum.wall;
  const double umax = sum.umax;
  // Per-atom hydrodynamic force/torque (mean over the substeps, LAMMPS units).
  const double fs = f_scale_ / substeps_, ts = f_scale_ * dx_ / substeps_;
  const int nall = atom->nlocal + atom->nghost;
  for (int i = 0; i < nall; ++i)
    for (int k = 0; k < kCols; ++k) hforce_[i][k] = 0.0;

  // Direct forcing: this rank's nodes on owned and ghost copies, ghosts reverse-communicated.
  long long out_all = 0;
  double grain_totals[6] = {0, 0, 0, 0, 0, 0};
  if (coupled_bit_) {
    for (std::size_t p = 0; p < ndf; ++p) {
      const int i = m.df_index[p];
      for (int k = 0; k < 3; ++k) {
        hforce_[i][k] = df_load[6 * p + k] * fs;
        hforce_[i][3 + k] = df_load[6 * p + 3 + k] * ts;
      }
      // Stresslet: force x length, like the torque.
      for (int k = 0; k < 6; ++k) hforce_[i][6 + k] = df_stress[6 * p + k] * ts;
    }
    reverse_width_ = kCols;
    if (physical_grains_) {
      // Interior-fluid momentum (per MD step) and the substep mean of the immersion sums.
      for (int i = 0; i < nall; ++i)
        for (int k = 0; k < kImmersed; ++k) immersed_[i][k] = 0.0;
      for (std::size_t p = 0; p < ndf; ++p) {
        const int i = m.df_index[p];
        for (int k = 0; k < 3; ++k) {
          hforce_[i][k] += df_inner[6 * p + k] * fs;
          hforce_[i][3 + k] += df_inner[6 * p + 3 + k] * ts;
        }
        for (int k = 0; k < kImmersed; ++k)
          immersed_[i][k] = df_immersed[kImmersed * p + k] / substeps_;
      }
      reverse_width_ = kCols + kImmersed;
    }
    comm->reverse_comm_fix(this, reverse_width_);
    if (physical_grains_) {
      // Totals for the output vector (summed over ranks below): buoyancy from the owners, the
      // interior part from every copy (each holds its own rank's nodes once).
      add_grain_buoyancy(grain_totals);
      for (std::size_t p = 0; p < ndf; ++p)
        for (int k = 0; k < 3; ++k) grain_totals[3 + k] += df_inner[6 * p + k] * fs;
    }
    // Particles with a node outside the liquid: a particle split over ranks counts once.
    std::vector<double> mine;
    for (std::size_t p = 0; p < ndf; ++p)
      if (outside_flag[p]) mine.push_back(static_cast<double>(atom->tag[m.df_index[p]]));
    std::vector<double> all = allgather_doubles(mine, world);
    std::sort(all.begin(), all.end());
    out_all = std::unique(all.begin(), all.end()) - all.begin();
    if (out_all > 0 && !outside_warned_ && comm->me == 0)
      error->warning(FLERR,
                     "Fix lb/freesurface: {} coupled_group particle(s) reach out of the "
                     "liquid at step {} (interface nodes weighted by fill, gas nodes "
                     "skipped); see output f_{}[29]",
                     out_all, update->ntimestep, id);
    if (out_all > 0) outside_warned_ = true;
  }
  outputs_[kOutOutside] = static_cast<double>(out_all);

  // Bounce-back bodies: every rank holds every body; the ranks' link sums and the grains'
  // totals are summed in one reduction.
  const bool grain_sums = physical_grains_ && coupled_bit_;
  for (int k = 0; k < 6; ++k) outputs_[kOutBodyForce + k] = 0.0;
  if (nbb || grain_sums) {
    std::vector<double> total(bb_load);
    if (grain_sums) total.insert(total.end(), grain_totals, grain_totals + 6);
    LBFS_MPI(MPI_Allreduce, MPI_IN_PLACE, total.data(), static_cast<int>(total.size()),
             MPI_DOUBLE, MPI_SUM, world);
    for (std::size_t b = 0; b < nbb; ++b)
      for (int k = 0; k < 3; ++k) {
        outputs_[kOutBodyForce + k] += total[6 * b + k] * fs;
        outputs_[kOutBodyTorque + k] += total[6 * b + 3 + k] * ts;
      }
    // The owner of each body (no atom map needed: bb_tags is sorted).
    for (int i = 0; i < atom->nlocal && nbb; ++i) {
      if (!(atom->mask[i] & bb_bit_)) continue;
      const auto it = std::lower_bound(m.bb_tags.begin(), m.bb_tags.end(), atom->tag[i]);
      const std::size_t b = static_cast<std::size_t>(it - m.bb_tags.begin());
      for (int k = 0; k < 3; ++k) {
        hforce_[i][k] = total[6 * b + k] * fs;
        hforce_[i][3 + k] = total[6 * b + 3 + k] * ts;
      }
    }
    if (grain_sums)
      for (int k = 0; k < 3; ++k) {
        outputs_[kOutBuoyancy + k] = total[6 * nbb + k];
        outputs_[kOutInterior + k] = total[6 * nbb + 3 + k];
      }
  }

  double **f = atom->f;
  double **torque = atom->torque;
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; ++i) {
    for (int k = 0; k < 3; ++k) f[i][k] += hforce_[i][k];
    if (torque)
      for (int k = 0; k < 3; ++k) torque[i][k] += hforce_[i][3 + k];
  }

  const lbfs::StepStats &st = m.stepper->stats();
  // Wall forces: mean over the substeps of this MD step, in LAMMPS force units.
  for (int k = 0; k < 18; ++k) outputs_[kOutWallForce + k] = wall[k] / substeps_ * f_scale_;
  outputs_[kOutMass] = st.mass * m_scale_;
  outputs_[kOutInterface] = static_cast<double>(st.n_interface);
  outputs_[kOutMaxSpeed] = umax;
  remember_grain_motion();
}

/* ----------------------------------------------------------------------
   Buoyancy of the coupled grains (convention physical): Archimedes' force of the immersed part,
   -rho_f V_imm g with g the liquid's gravity, from the node sums reverse-communicated to the
   owners (lbfs::buoyancy_load). Added to hforce_; total[0..2] gets this rank's sum.
------------------------------------------------------------------------- */

void FixLBFSFreeSurface::add_grain_buoyancy(double total[3])
{
  const double *radius = atom->radius;
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(atom->mask[i] & coupled_bit_)) continue;
    lbfs::SphereImmersion im;
    im.weight = immersed_[i][0];
    im.nodes = immersed_[i][1];
    for (int k = 0; k < 3; ++k) {
      im.weighted_r[k] = immersed_[i][2 + k];
      im.r[k] = immersed_[i][5 + k];
    }
    const double r = radius[i] / dx_;
    const lbfs::SphereLoad b = lbfs::buoyancy_load(im, 4.0 / 3.0 * M_PI * r * r * r, 1.0, g_lat_);
    for (int k = 0; k < 3; ++k) {
      hforce_[i][k] += b.force[k] * f_scale_;
      hforce_[i][3 + k] += b.torque[k] * f_scale_ * dx_;
      total[k] += b.force[k] * f_scale_;
    }
  }
}

// The grains' velocities of this fluid step, for the interior-fluid term of the next one.
void FixLBFSFreeSurface::remember_grain_motion()
{
  if (!physical_grains_ || !coupled_bit_) return;
  double **v = atom->v, **omega = atom->omega;
  for (int i = 0; i < atom->nlocal; ++i)
    for (int k = 0; k < 3; ++k) {
      vprev_[i][k] = v[i][k];
      vprev_[i][3 + k] = omega ? omega[i][k] : 0.0;
    }
  vprev_valid_ = true;
}

/* ----------------------------------------------------------------------
   LAMMPS atoms -> lattice spheres: x_lat = (x - boxlo)/dx - 1/2 (node of cell i at i),
   v_lat = v dt_lb/dx, omega_lat = omega dt_lb, radius_lat = radius/dx
------------------------------------------------------------------------- */

void FixLBFSFreeSurface::gather_bodies()
{
  Impl &m = *impl_;
  double **x = atom->x, **v = atom->v, **omega = atom->omega;
  double *radius = atom->radius;
  const int *mask = atom->mask;
  const tagint *tag = atom->tag;
  const double *blo = domain->boxlo;
  auto to_lattice = [&](int i) {
    lbfs::SphereState s;
    for (int k = 0; k < 3; ++k) {
      s.x[k] = (x[i][k] - blo[k]) / dx_ - 0.5;
      s.v[k] = v[i][k] / u_scale_;
      s.omega[k] = omega ? omega[i][k] * dt_lb_ : 0.0;
    }
    s.radius = radius[i] / dx_;
    return s;
  };

  if (bb_bit_) {
    // tag, x3, v3, omega3, radius, mass (lattice units; the mass for the implicit Ladd term)
    constexpr int kRec = 12;
    std::vector<double> mine;
    for (int i = 0; i < atom->nlocal; ++i)
      if (mask[i] & bb_bit_) {
        const lbfs::SphereState s = to_lattice(i);
        mine.push_back(static_cast<double>(tag[i]));
        mine.insert(mine.end(), s.x, s.x + 3);
        mine.insert(mine.end(), s.v, s.v + 3);
        mine.insert(mine.end(), s.omega, s.omega + 3);
        mine.push_back(s.radius);
        mine.push_back(atom->rmass ? atom->rmass[i] / m_scale_ : 0.0);
      }
    std::vector<double> all = allgather_doubles(mine, world);
    std::map<tagint, std::pair<lbfs::SphereState, lbfs::SphereResponse>> bytag;
    for (std::size_t r = 0; r < all.size() / kRec; ++r) {
      const double *q = &all[r * kRec];
      lbfs::SphereState s;
      lbfs::SphereResponse resp;
      for (int k = 0; k < 3; ++k) {
        s.x[k] = q[1 + k];
        s.v[k] = q[4 + k];
        s.omega[k] = q[7 + k];
      }
      s.radius = q[10];
      // Velocity Verlet (fix nve/sphere): the body moves at v(t) = v(t - dt/2) + dt/(2m) F(t)
      // when the fluid step's force acts, so h = 1/2; inertia of a solid sphere 0.4 m r^2.
      // Other loads (gravity, contacts) are left out of the response: what is on the atom at
      // this point depends on the order of the fixes, and a result (and a restart) must not.
      resp.mass = q[11];
      resp.inertia = 0.4 * q[11] * s.radius * s.radius;
      resp.h = 0.5;
      bytag[static_cast<tagint>(q[0])] = {s, resp};
    }
    std::vector<tagint> tags;
    std::vector<lbfs::SphereState> states;
    m.bb_response.clear();
    for (const auto &kv : bytag) {
      tags.push_back(kv.first);
      states.push_back(kv.second.first);
      m.bb_response.push_back(kv.second.second);
    }
    if (m.impactor && !m.bb_tags.empty() && tags != m.bb_tags)
      error->all(FLERR,
                 "Fix lb/freesurface: the atoms of bounceback_group {} changed ({} -> {} "
                 "bodies); the bounce-back bodies must stay the same",
                 bb_group_, m.bb_tags.size(), tags.size());
    if (tags.empty())
      error->all(FLERR, "Fix lb/freesurface: bounceback_group {} holds no atoms", bb_group_);
    m.bb_tags = tags;
    m.bb_states = states;
    // A body reaching into a lattice wall (box faces lie half-way between the outermost nodes
    // and the ghost nodes, at -1/2 and n - 1/2 in lattice coordinates) loses the bounce-back
    // links on that side and overlaps the wall: warn once per run, naming the body and face.
    for (std::size_t b = 0; b < states.size() && !wall_warned_; ++b)
      for (int f = 0; f < 6 && !wall_warned_; ++f) {
        if (face_type_[f] == kFacePeriodic) continue;
        const int d = f / 2;
        const double pen = f % 2 == 0 ? -0.5 - (states[b].x[d] - states[b].radius)
                                      : states[b].x[d] + states[b].radius - (nglobal_[d] - 0.5);
        if (pen <= 0.0) continue;
        wall_warned_ = true;
        if (comm->me == 0)
          error->warning(FLERR,
                         "Fix lb/freesurface: bounceback_group body (atom ID {}) reaches {:.3g} "
                         "cells into the {} wall ({}) at step {}: its cells inside the wall "
                         "do not belong to it and no fluid lies between it and the wall; keep "
                         "it off the wall (a contact model, e.g. fix wall/suspension)",
                         tags[b], pen, kFaceNames[f], kFaceTypeNames[face_type_[f]],
                         update->ntimestep);
      }
  }

  m.df_states.clear();
  m.df_index.clear();
  if (coupled_bit_) {
    // One copy per tag: the owned atom if this rank has it, else its first ghost image
    // (lbm_core voxelises with the minimum image, so further images would count twice).
    std::unordered_map<tagint, int> seen;
    const int nall = atom->nlocal + atom->nghost;
    for (int i = 0; i < nall; ++i) {
      if (!(mask[i] & coupled_bit_)) continue;
      if (!seen.emplace(tag[i], i).second) continue;
      m.df_states.push_back(to_lattice(i));
      m.df_index.push_back(i);
    }
  }
}

/* ---------------------------------------------------------------------- */

int FixLBFSFreeSurface::count_outside_liquid()
{
  const lbfs::Fluid &fl = *impl_->fluid;
  int n = 0;
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(atom->mask[i] & coupled_bit_)) continue;
    lbfs::Int3 g;
    for (int k = 0; k < 3; ++k) {
      int c = static_cast<int>(std::floor((atom->x[i][k] - domain->boxlo[k]) / dx_));
      g[k] = std::min(std::max(c, 0), nglobal_[k] - 1);
    }
    if (fl.owns(g) && fl.sample(g).type != lbfs::kLiquid) ++n;
  }
  int all = 0;
  LBFS_MPI(MPI_Allreduce, &n, &all, 1, MPI_INT, MPI_SUM, world);
  return all;
}

/* ---------------------------------------------------------------------- */

double FixLBFSFreeSurface::max_body_speed()
{
  const int mask_any = coupled_bit_ | bb_bit_;
  double vmax2 = 0.0;
  if (mask_any) {
    double **v = atom->v;
    const int *mask = atom->mask;
    for (int i = 0; i < atom->nlocal; ++i)
      if (mask[i] & mask_any)
        vmax2 = std::max(vmax2, v[i][0] * v[i][0] + v[i][1] * v[i][1] + v[i][2] * v[i][2]);
  }
  double all = 0.0;
  LBFS_MPI(MPI_Allreduce, &vmax2, &all, 1, MPI_DOUBLE, MPI_MAX, world);
  return std::sqrt(all);
}

void FixLBFSFreeSurface::check_body_speed(double u, bool at_setup)
{
  if (u > 0.25)
    error->all(FLERR,
               "Fix lb/freesurface: a coupled body moves at lattice speed {:.4g} (Mach "
               "{:.3g}) > 0.25 at step {}; reduce the time step or increase dx/substeps",
               u, u * std::sqrt(3.0), update->ntimestep);
  if (u > max_speed_ && (!speed_warned_ || at_setup)) {
    if (comm->me == 0)
      error->warning(FLERR,
                     "Fix lb/freesurface: a coupled body moves at lattice speed {:.4g} "
                     "(Mach {:.3g}) > {} at step {}: compressibility errors grow",
                     u, u * std::sqrt(3.0), max_speed_, update->ntimestep);
    speed_warned_ = true;
  }
}

/* ---------------------------------------------------------------------- */

void FixLBFSFreeSurface::end_of_step()
{
  if (vtk_every_ > 0 && update->ntimestep % vtk_every_ == 0) write_vtk();
}

void FixLBFSFreeSurface::write_vtk()
{
  // <prefix>_<step>_b<k>.vti per rank (+ <prefix>_<step>.pvti from rank 0 when decomposed),
  // in LAMMPS units on the box (cell corners at boxlo + i dx), so ParaView overlays the dumps.
  const std::string base = fmt::format("{}_{}", vtk_prefix_, update->ntimestep);
  lbfs::VtkUnits u;
  for (int d = 0; d < 3; ++d) u.origin[d] = domain->boxlo[d];
  u.spacing = dx_;
  u.density = rho_f_;
  u.velocity = u_scale_;
  u.pressure = rho_f_ * u_scale_ * u_scale_; // lattice pressure unit rho_f (dx/dt_LB)^2
  try {
    lbfs::write_vti(*impl_->fluid, base, u);
  } catch (lbfs::Error &e) {
    error->one(FLERR, "Fix lb/freesurface: vtk output: {}", e.what());
  }
}

/* ---------------------------------------------------------------------- */

void FixLBFSFreeSurface::zero_outputs()
{
  for (double &o : outputs_) o = 0.0;
}

double FixLBFSFreeSurface::compute_vector(int n)
{
  if (n < 0 || n >= kNumOutputs) return 0.0;
  return outputs_[n];
}

void *FixLBFSFreeSurface::extract(const char *name, int &dim)
{
  dim = 0;
  compute_units();
  if (strcmp(name, "viscosity") == 0) return &mu_;
  if (strcmp(name, "density") == 0) return &rho_f_;
  if (strcmp(name, "dx") == 0) return &dx_;
  return nullptr;
}

// write_restart(), write_restart_file(), restart(), restore_state():
// fix_lb_freesurface_restart.cpp.
lbfs::Fluid &FixLBFSFreeSurface::fluid()
{
  return *impl_->fluid;
}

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
      bytes += static_cast<double>(b.ncells()) * (2 * 19 + 1 + 1 + 4 + 4) * sizeof(double);
  return bytes;
}
