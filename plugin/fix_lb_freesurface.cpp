/* ----------------------------------------------------------------------
   LBFS: fix lb/freesurface. The plumbing between LAMMPS and lbm_core; this file: keywords and
   units, init checks, the global output vector, VTK output, extract(). The lattice on the
   processor grid and setup: fix_lb_freesurface_lattice.cpp; the coupled step and the per-atom
   state: fix_lb_freesurface_coupling.cpp; restart: fix_lb_freesurface_restart.cpp.
   The physics lives in lbm_core (docs/lbm_core.md); these files only convert and move data.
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
  // an integer >= lo (name: what the message calls the value)
  auto integer_at_least = [&](const char *kw, const char *s, int lo, const char *name) {
    const int v = integer(kw, s);
    if (v < lo)
      error->all(FLERR, "Illegal fix lb/freesurface command: {} must be >= {}, got {}", name, lo, s);
    return v;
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
    } else if (kw == "precision") {
      need(iarg, 1, "precision", "double or float");
      const std::string m = arg[iarg + 1];
      if (m == "double")
        float_pdfs_ = false;
      else if (m == "float")
        float_pdfs_ = true;
      else
        error->all(FLERR, "Illegal fix lb/freesurface command: precision {} (allowed: double, float)",
                   m);
      iarg += 2;
    } else if (kw == "vtk") {
      need(iarg, 2, "vtk", "N (steps, >= 0) and a file prefix");
      vtk_every_ = integer_at_least("vtk", arg[iarg + 1], 0, "vtk N");
      vtk_prefix_ = arg[iarg + 2];
      iarg += 3;
    } else if (kw == "substeps") {
      need(iarg, 1, "substeps", "the number of LB steps per MD step (integer >= 1)");
      substeps_ = integer_at_least("substeps", arg[iarg + 1], 1, "substeps");
      iarg += 2;
    } else if (kw == "md_substeps") {
      need(iarg, 1, "md_substeps", "the number of MD steps per LB step (integer >= 1)");
      md_substeps_ = integer_at_least("md_substeps", arg[iarg + 1], 1, "md_substeps");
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
    } else if (kw == "bounceback_release") {
      need(iarg, 1, "bounceback_release", "a number of LB steps T >= 1 (1: no release filter)");
      bb_release_ = number("bounceback_release", arg[iarg + 1]);
      if (!(bb_release_ >= 1.0) || !std::isfinite(bb_release_))
        error->all(FLERR,
                   "Illegal fix lb/freesurface command: bounceback_release must be a finite "
                   "number of LB steps >= 1 (1: the load at once), got {}",
                   arg[iarg + 1]);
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
                 "bounceback_group bounceback_release collision vtk substeps md_substeps "
                 "convention max_speed)",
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
  g_lat_ = gravity_ * dt_lb_ * dt_lb_ / dx_;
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
  const double glat = g_lat_.norm();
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
