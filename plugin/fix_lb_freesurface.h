/* -*- c++ -*- ----------------------------------------------------------
   LBFS: fix lb/freesurface — a free-surface lattice Boltzmann fluid (lbm_core) inside LAMMPS,
   on LAMMPS's processor grid, coupled to DEM spheres. See docs/fix_lb_freesurface.md.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(lb/freesurface,FixLBFSFreeSurface);
// clang-format on
#else

#ifndef LBFS_FIX_LB_FREESURFACE_H
#define LBFS_FIX_LB_FREESURFACE_H

#include "fix.h"

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace lbfs {
class Fluid;
}

namespace LAMMPS_NS {

class FixLBFSFreeSurface : public Fix {
 public:
  FixLBFSFreeSurface(class LAMMPS *, int, char **);
  ~FixLBFSFreeSurface() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_force(int) override;
  void end_of_step() override;
  void post_run() override;
  double compute_vector(int) override;
  void *extract(const char *, int &) override;

  // restart: fix_lb_freesurface_restart.cpp (the lattice in a side file, MPI-IO)
  void write_restart(FILE *) override;
  void write_restart_file(const char *) override;
  void restart(char *) override;

  // per-atom arrays (fix_lb_freesurface_atoms.cpp): hforce_ and vprev_ migrate with their
  // atoms, and are in the restart file (the loads' force and torque, the previous velocities);
  // vprev_ goes forward to ghosts, hforce_ and immersed_ back from them
  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;
  double memory_usage() override;

  // Number of entries of the global output vector (documented in docs/fix_lb_freesurface.md).
  static constexpr int kNumOutputs = 35;

 private:
  struct Impl; // lbm_core objects (no lbm_core types in this header)
  std::unique_ptr<Impl> impl_;

  // ---- parameters as given (LAMMPS units unless noted) ----
  double dx_ = 0.0;
  double nu_ = 0.0;     // kinematic viscosity, if given
  double tau_in_ = 0.0; // relaxation time, if given
  bool nu_given_ = false, tau_given_ = false;
  double rho_f_ = 0.0;   // fluid density (mass / length^3)
  double rho_gas_ = 1.0; // atmosphere density, lattice units
  Eigen::Vector3d gravity_ = Eigen::Vector3d::Zero();
  int fill_mode_ = 0; // 0: whole box liquid, 1: fill_height, 2: region
  double fill_height_ = 0.0;
  std::string region_id_;
  int face_type_[6]; // 0 periodic, 1 noslip, 2 freeslip (order xlo xhi ylo yhi zlo zhi)
  std::string coupled_group_, bb_group_;
  int coupled_bit_ = 0, bb_bit_ = 0;
  int collision_ = 1; // 0 bgk, 1 trt
  bool float_pdfs_ = false;    // precision float: PDFs stored as float departures from w_i
  int vtk_every_ = 0;
  std::string vtk_prefix_;
  int substeps_ = 1;    // LB steps per MD step
  int md_substeps_ = 1; // MD steps per LB step
  double max_speed_ = 0.1; // lattice speed above which a body triggers a warning
  // bounceback_release T: the bounce-back bodies' load is released over T LB steps (1: at once)
  double bb_release_ = 5.0;
  // Momentum balance of coupled_group grains (docs/fix_lb_freesurface.md, "convention"):
  // physical = buoyancy of the immersed part + interior-fluid correction; authors = neither.
  bool physical_grains_ = true;

  // ---- derived units (set by compute_units()) ----
  double dt_lb_ = 0.0, nu_lat_ = 0.0, tau_ = 0.0;
  Eigen::Vector3d g_lat_ = Eigen::Vector3d::Zero();
  double u_scale_ = 1.0; // LAMMPS velocity of lattice velocity 1 (dx/dt_lb)
  double f_scale_ = 1.0; // LAMMPS force of lattice force 1 (rho_f dx^4 / dt_lb^2)
  double m_scale_ = 1.0; // LAMMPS mass of lattice mass 1 (rho_f dx^3)
  double mu_ = 0.0;      // dynamic viscosity rho_f nu, exposed through extract()
  void compute_units();

  // ---- state ----
  int nglobal_[3] = {0, 0, 0};
  int my_offset_[3] = {0, 0, 0}, my_extent_[3] = {0, 0, 0};
  bool built_ = false;
  double dt_lb_built_ = 0.0; // LB step the lattice was built with
  bool units_printed_ = false;
  bool speed_warned_ = false;
  bool outside_warned_ = false;
  bool wall_warned_ = false; // a bounce-back body reached a lattice wall (once per run)
  long long lb_steps_ = 0;
  // This run (since setup): wall time of the fluid's part of the MD steps (advance_fluid) and
  // the LB steps taken, for the timing table of post_run().
  double t_fluid_ = 0.0;
  long long lb_steps_setup_ = 0;
  double outputs_[kNumOutputs];
  double **hforce_ = nullptr; // per-atom hydrodynamic force (3) and torque (3)
  double **vprev_ = nullptr;  // per-atom v, omega of the last fluid step (interior fluid)
  double **immersed_ = nullptr; // per-atom node sums of lbfs::SphereImmersion (transient)
  bool vprev_valid_ = false;  // vprev_ holds the velocities of a previous step
  int reverse_width_ = 12;    // values per atom in the reverse communication
  int nmax_ = 0;
  std::vector<double> restart_state_;  // the record read by restart(), until restore_state()
  std::string lattice_file_;           // its side file
  std::vector<double> restart_held_;   // bounce-back load not yet released: 6 per body, summed
  // md_substeps > 1: half of the last LB step's bounce-back load, still to give (6 per body,
  // summed over ranks, lattice units; mean_of_two_lb_steps()); restart_pending_ as read
  std::vector<double> bb_pending_, restart_pending_;
  std::uint64_t lattice_checksum_ = 0; // of the state write_restart() recorded
  long lattice_name_at_ = -1;          // rank 0: where the side file's name goes in the record

  void parse_walls(int narg, char **arg, int &iarg);
  void map_lattice(int offset[3], int extent[3]);
  void build_lattice();
  void restore_state();
  std::vector<double> held_load(); // bounce-back load not yet released, summed (collective)
  void restore_held();             // restart_held_ into the bounce-back bodies
  lbfs::Fluid &fluid(); // for the restart unit (Impl is private to fix_lb_freesurface.cpp)
  void report_lattice_io(const char *what, const std::string &file, double seconds);
  void advance_fluid();
  void step_fluid();
  void scatter_forces();
  void gather_bodies();
  void add_grain_buoyancy(double total[3]);
  void apply_hydro_forces();
  void mean_of_two_lb_steps(double *load, std::size_t n);
  void remember_grain_motion();
  int count_outside_liquid();
  double max_body_speed();
  void check_body_speed(double speed_lattice, bool at_setup);
  void write_vtk();
  void check_grain_resolution(double rmin);
  std::vector<double> allgather_doubles(const std::vector<double> &mine, MPI_Comm comm);
  void zero_outputs();
};

} // namespace LAMMPS_NS

#endif
#endif
