/* ----------------------------------------------------------------------
   LBFS: fix lb/freesurface, the lattice on LAMMPS's processor grid: which cells each rank owns,
   building the fluid (initial liquid, couplings, stepper), and the setup of every run (checks
   and the printout of units, density range and speed estimates).
------------------------------------------------------------------------- */

#include "fix_lb_freesurface.h"
#include "fix_lb_freesurface_impl.h"

#include "lbfs_mpi_check.h"

#include "lbm_core/fluid.h"
#include "lbm_core/free_surface_stepper.h"
#include "lbm_core/halo_exchange_mpi.h"
#include "lbm_core/initial_state.h"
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
  m.params.precision = float_pdfs_ ? lbfs::PdfPrecision::kFloat : lbfs::PdfPrecision::kDouble;
  m.params.gravity = g_lat_;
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
    // Liquid at rest with the hydrostatic density of F = rho0 g below the fill height (the
    // whole box for fill_mode 0), or the region's cells at rho_gas.
    const double h = dx_;
    const double *blo = domain->boxlo;
    Region *region = nullptr;
    if (fill_mode_ == 2) {
      region = domain->regions[domain->find_region(region_id_)];
      region->prematch();
    }
    const lbfs::RestingLiquid resting(m.domain, m.params,
                                      fill_mode_ == 1 ? (fill_height_ - blo[2]) / h : nglobal_[2]);
    auto init = [&](lbfs::Int3 g) {
      if (fill_mode_ != 2) return resting(g);
      lbfs::CellInit ci;
      const double x = blo[0] + (g.x + 0.5) * h, y = blo[1] + (g.y + 0.5) * h,
                   z = blo[2] + (g.z + 0.5) * h;
      ci.type = region->match(x, y, z) ? lbfs::kLiquid : lbfs::kGas;
      ci.rho = rho_gas_;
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
    if (bb_bit_) { // quiet re-voxelisation (docs/fix_lb_freesurface.md, bounce-back bodies)
      lbfs::MovingSphereOptions bb;
      bb.constant_volume = bb.refill_nonequilibrium = true;
      bb.load_release_steps = bb_release_; // bounceback_release
      m.impactor = std::make_unique<lbfs::MovingSpheres>(*m.fluid, bb);
    }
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
      if (restored) restore_held();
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
  t_fluid_ = 0.0;
  lb_steps_setup_ = lb_steps_;
  impl_->stepper->reset_timing();
  const double body = max_body_speed() / u_scale_; // collective: all ranks

  // Compressibility of the liquid column: the hydrostatic density rises by 3 g_lb H_lb from the
  // surface to the bottom (fluid.md, "Body force"); H_lb = liquid depth along gravity in cells,
  // measured from the lattice (liquid and interface cells; along z without gravity on the
  // liquid, for the speed estimate below). Only gravity along walled axes builds a column (on a
  // periodic axis the fluid starts uniform, build_lattice). Collective.
  Eigen::Vector3d gcol = g_lat_;
  for (int d = 0; d < 3; ++d)
    if (domain->periodicity[d]) gcol[d] = 0.0;
  const double glat = gcol.norm();
  double depth = 0.0; // H_lb
  {
    const Eigen::Vector3d gdir = glat > 0.0 ? Eigen::Vector3d(gcol / glat) : Eigen::Vector3d::UnitZ();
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
      Eigen::Vector3d F = -rho_f_ * vol * gravity_;    // buoyancy and the atoms' gravity
      for (const auto &g : gfix)
        if (atom->mask[i] & g.first) F += m * Eigen::Map<const Eigen::Vector3d>(g.second);
      const double fn = F.norm();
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

  // What the lattice holds (Block::bytes_by_field, capacities summed over ranks; the couplings'
  // own lists are not counted). Collective.
  std::string memory;
  if (!units_printed_) {
    // The rows the first step will hold for the interface moments (it would do this itself).
    for (lbfs::Block &b : impl_->fluid->blocks()) b.hold_surface_rows();
    const auto fields = impl_->fluid->blocks().front().bytes_by_field();
    std::vector<double> bytes(fields.size(), 0.0);
    for (const lbfs::Block &b : impl_->fluid->blocks()) {
      const auto bf = b.bytes_by_field();
      for (std::size_t k = 0; k < bf.size(); ++k) bytes[k] += static_cast<double>(bf[k].second);
    }
    LBFS_MPI(MPI_Allreduce, MPI_IN_PLACE, bytes.data(), static_cast<int>(bytes.size()), MPI_DOUBLE,
             MPI_SUM, world);
    const double cells = static_cast<double>(nglobal_[0]) * nglobal_[1] * nglobal_[2];
    double total = 0.0;
    std::string list;
    for (std::size_t k = 0; k < bytes.size(); ++k) {
      total += bytes[k];
      if (bytes[k] > 0.0) list += fmt::format("{}{} {:.1f}", list.empty() ? "" : ", ", fields[k].first, bytes[k] / cells);
    }
    memory = fmt::format("  lattice memory: {:.1f} MB = {:.1f} bytes per cell (fields, bytes per cell: {})\n",
                         total / 1e6, total / cells, list);
  }
  if (!units_printed_ && comm->me == 0) {
    utils::logmesg(
        lmp,
        "fix lb/freesurface {}: lattice {} x {} x {} cells on {} x {} x {} procs\n"
        "  dx = {:.6g}, dt_LB = {:.6g} ({} LB step(s) per MD step, {} MD step(s) per LB step), "
        "density = {:.6g}\n"
        "  lattice nu = {:.6g}, tau = {:.6g} ({}, {} PDFs), g_lattice = ({:.6g}, {:.6g}, {:.6g})\n"
        "  dynamic viscosity = {:.6g}, atmosphere density (lattice) = {:.6g}\n"
        "  fastest body: lattice speed {:.4g}, Mach {:.4g}\n"
        "  hydrostatic density range 3 g_lb H_lb = {:.4g} (H_lb = {:.6g} cells of liquid "
        "along gravity)\n"
        "  estimated body speed from rest: lattice speed {:.4g}, Mach {:.4g} ({})\n",
        id, nglobal_[0], nglobal_[1], nglobal_[2], comm->procgrid[0], comm->procgrid[1],
        comm->procgrid[2], dx_, dt_lb_, substeps_, md_substeps_, rho_f_, nu_lat_, tau_,
        collision_ == 0 ? "bgk" : "trt", float_pdfs_ ? "float" : "double", g_lat_[0], g_lat_[1], g_lat_[2], mu_, rho_gas_, body,
        body * std::sqrt(3.0), drho, depth, est[0], est[0] * std::sqrt(3.0),
        !(coupled_bit_ | bb_bit_) ? "no coupled body"
        : est[1] > 0.0            ? "Stokes settling speed F/(6 pi mu R)"
                                  : "free fall over the liquid depth, sqrt(2 a H)");
    utils::logmesg(lmp, memory);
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
    if (lb_steps_ == 0) {
      lbfs::SphereImmersion full; // one node, fully immersed, at the centre
      full.weight = full.nodes = 1.0;
      for (int i = 0; i < atom->nlocal; ++i)
        if (atom->mask[i] & coupled_bit_) {
          const double vol = 4.0 / 3.0 * M_PI * std::pow(atom->radius[i], 3);
          const lbfs::SphereLoad b = lbfs::buoyancy_load(full, vol, rho_f_, gravity_);
          for (int k = 0; k < 3; ++k) hforce_[i][k] = b.force[k];
        }
    }
  }

  // Hydrodynamic forces of the last step act again in the first half-kick of this run, as
  // they would have in an uninterrupted run.
  apply_hydro_forces();
}
