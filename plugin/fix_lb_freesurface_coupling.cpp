/* ----------------------------------------------------------------------
   LBFS: fix lb/freesurface, the coupled step: post_force reads gather bodies -> fluid steps ->
   scatter forces; buoyancy and the interior-fluid term of the grains. The per-atom state they
   use lives in fix_lb_freesurface_atoms.cpp.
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
#include "utils.h"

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
  const double t0 = MPI_Wtime();
  if (physical_grains_ && coupled_bit_ && vprev_valid_) comm->forward_comm_fix(this, 6);
  gather_bodies();
  step_fluid();
  scatter_forces();
  t_fluid_ += MPI_Wtime() - t0;
}

// Where the fluid's time went in this run, on rank 0: each sweep of the LB step (the schedule
// printed at setup), and the coupling's own work outside them (gathering the bodies, summing
// and scattering their loads, communication). A user's first look at a slow run.
void FixLBFSFreeSurface::post_run()
{
  const long long steps = lb_steps_ - lb_steps_setup_;
  if (comm->me != 0 || steps <= 0 || t_fluid_ <= 0.0) return;
  std::string out = fmt::format("fix lb/freesurface {}: {} LB steps in {:.4g} s of wall time on rank 0 "
                                "({:.4g} ms per LB step):\n",
                                id, steps, t_fluid_, 1e3 * t_fluid_ / static_cast<double>(steps));
  double in_sweeps = 0.0;
  for (const auto &st : impl_->stepper->sweep_times()) {
    out += fmt::format("  {:<36} {:9.4g} s {:5.1f} %\n", st.first, st.second, 100.0 * st.second / t_fluid_);
    in_sweeps += st.second;
  }
  const double rest = t_fluid_ - in_sweeps;
  out += fmt::format("  {:<36} {:9.4g} s {:5.1f} %\n", "coupling (gather, loads)", rest, 100.0 * rest / t_fluid_);
  utils::logmesg(lmp, out);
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
        // coupling") where one MD step holds at most one LB step (md_substeps: the LB step's
        // impulse F changes v by F/M between LB steps, as without); explicit with substeps.
        m.impactor->set_response(substeps_ == 1 ? m.bb_response : std::vector<lbfs::SphereResponse>{});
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
    // to[6 b .. 6 b + 5] += force and torque of body b
    auto add_loads = [](std::vector<double> &to, const std::vector<lbfs::SphereLoad> &ld) {
      for (std::size_t b = 0; b < to.size() / 6; ++b)
        for (int k = 0; k < 3; ++k) {
          to[6 * b + k] += ld[b].force[k];
          to[6 * b + 3 + k] += ld[b].torque[k];
        }
    };
    if (m.impactor) add_loads(bb_load, m.impactor->loads());
    if (m.suspension) {
      add_loads(df_load, m.suspension->loads());
      // Symmetric part of the stresslet, xx yy zz xy xz yz (the antisymmetric part is the
      // torque already in df_load).
      const auto &sl = m.suspension->stresslets();
      static constexpr int kA[6] = {0, 1, 2, 0, 0, 1}, kB[6] = {0, 1, 2, 1, 2, 2};
      for (std::size_t p = 0; p < ndf; ++p)
        for (int k = 0; k < 6; ++k)
          df_stress[6 * p + k] +=
              0.5 * (sl[p].s(kA[k], kB[k]) + sl[p].s(kB[k], kA[k]));
      if (physical_grains_) {
        add_loads(df_inner, m.suspension->interior_loads());
        const auto &im = m.suspension->immersion();
        for (std::size_t p = 0; p < ndf; ++p) {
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
    if (nbb) mean_of_two_lb_steps(total.data(), 6 * nbb);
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

  apply_hydro_forces();

  const lbfs::StepStats &st = m.stepper->stats();
  // Wall forces: mean over the substeps of this MD step, in LAMMPS force units.
  for (int k = 0; k < 18; ++k) outputs_[kOutWallForce + k] = wall[k] / substeps_ * f_scale_;
  outputs_[kOutMass] = st.mass * m_scale_;
  outputs_[kOutInterface] = static_cast<double>(st.n_interface);
  outputs_[kOutMaxSpeed] = umax;
  remember_grain_motion();
}

/* ----------------------------------------------------------------------
   md_substeps n > 1: the load of one LB step on a bounce-back body acts unchanged on the n MD
   steps up to the next LB step, and that load rings at period 2 LB steps (the lattice's
   odd-even mode after voxel events, barely damped as tau -> 1/2: in the main job at
   dt_LB = 1e-3/8 the rms of its period-2 band is 75 F0 on a mean of 235 F0, docs/
   fix_lb_freesurface.md). So the body gets the mean of the last two LB steps' loads,
   (L_j + L_(j-1))/2 -- the shortest mean that cancels period 2, as the mean over an even
   number of `substeps` does -- and the half of L_j not yet given waits in bb_pending_ (summed
   over ranks, the same on every rank; in the restart record): fluid + bodies + pending is
   conserved. With md_substeps 1 a pending half (a restart) is given at the next LB step.
   load: the first n values of the reduced loads, 6 per body (lattice units).
------------------------------------------------------------------------- */

void FixLBFSFreeSurface::mean_of_two_lb_steps(double *load, std::size_t n)
{
  if (bb_pending_.size() != n) bb_pending_.assign(n, 0.0);
  for (std::size_t q = 0; q < n; ++q) {
    const double keep = md_substeps_ > 1 ? 0.5 * load[q] : 0.0;
    load[q] += bb_pending_[q] - keep;
    bb_pending_[q] = keep;
  }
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
        mine.insert(mine.end(), s.x.data(), s.x.data() + 3);
        mine.insert(mine.end(), s.v.data(), s.v.data() + 3);
        mine.insert(mine.end(), s.omega.data(), s.omega.data() + 3);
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
