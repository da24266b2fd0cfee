/* LBFS compute force/split: the force on a group split into contact normal, contact
   tangential, lubrication, repulsion (pair granular/suspension and fix wall/suspension) and
   hydrodynamic (fix lb/freesurface) parts, and the force of the group on each wall by part.
   See docs/compute_force_split.md. */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(force/split,ComputeLBFSForceSplit);
// clang-format on
#else

#ifndef LBFS_COMPUTE_FORCE_SPLIT_H
#define LBFS_COMPUTE_FORCE_SPLIT_H

#include "compute.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

class ComputeLBFSForceSplit : public Compute {
 public:
  enum Part { CONTACT_N, CONTACT_T, LUBRICATION, REPULSION, NPAIR_PARTS };
  ComputeLBFSForceSplit(class LAMMPS *, int, char **);
  ~ComputeLBFSForceSplit() override;
  void init() override;
  void compute_vector() override;
  // called by the companion fix in post_force, on the steps this compute is due
  void evaluate_parts();

 private:
  std::string wall_id, fluid_id, fix_id;
  class FixLBFSWallSuspension *wall;
  class Fix *fluid;
  class PairLBFSGranularSuspension *pair;
  int nwall;
  std::vector<double> parts;    // this rank: 4 pair parts x 3, then per wall 4 parts x 3
  std::vector<double> all;      // summed over ranks, the vector
  bigint evaluated_step;
};

}    // namespace LAMMPS_NS

#endif
#endif
