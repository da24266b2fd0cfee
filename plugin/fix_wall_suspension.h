/* LBFS fix wall/suspension: planar walls at box faces with the contact, friction, lubrication
   and repulsion model of pair granular/suspension (sphere-plane forms). See
   docs/fix_wall_suspension.md. */

#ifdef FIX_CLASS
// clang-format off
FixStyle(wall/suspension,FixLBFSWallSuspension);
// clang-format on
#else

#ifndef LBFS_FIX_WALL_SUSPENSION_H
#define LBFS_FIX_WALL_SUSPENSION_H

#include "fix.h"
#include "suspension_kernels.h"

namespace LAMMPS_NS {

class FixLBFSWallSuspension : public Fix {
 public:
  FixLBFSWallSuspension(class LAMMPS *, int, char **);
  ~FixLBFSWallSuspension() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_force(int) override;
  void min_post_force(int) override;
  void reset_dt() override;
  double compute_vector(int) override;
  double memory_usage() override;
  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;

  // For compute contact/persistence and contact/network: the walls in use, the wall model, and
  // the interaction of local atom i (in this fix's group) with wall w in its current state:
  // false when i is out of the model's reach, else its parts in `out` (gap, normal contact
  // force, ...), the wall normal n (towards the atom) and the centre's distance from the wall.
  // Evaluated anew; nothing is stored or updated.
  int num_walls() const { return nwall; }
  const lbfs::suspension::PairModel &wall_model() const { return model; }
  bool wall_interaction(int i, int w, lbfs::suspension::PairOutput &out,
                        lbfs::suspension::Vec3 &n, double &dist) const;

 protected:
  static constexpr int MAXWALL = 6;
  int nwall;
  int wdim[MAXWALL], wside[MAXWALL];    // dimension 0..2, side -1 (lo) / +1 (hi)
  int wedge[MAXWALL];                   // 1: at the box face (EDGE), 0: at wcoord
  double wcoord[MAXWALL];
  lbfs::suspension::PairModel model;
  lbfs::suspension::PairConstants consts;    // model with mu_f, rebuilt in init()
  double mu_f;
  int viscosity_set;
  double viscosity_keyword;
  double dt;
  int use_history, nhist;    // per-atom doubles per wall (0 when frictionless)
  double **history;          // [atom][wall * nhist + k]
  double fwall[3 * MAXWALL], fwall_all[3 * MAXWALL];
  int force_flag;
  // distance of centre xi from wall w and the wall's unit normal towards the atom
  double wall_distance(int w, const double *xi, lbfs::suspension::Vec3 &n) const;
};

}    // namespace LAMMPS_NS

#endif
#endif
