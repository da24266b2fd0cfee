/* LBFS internal fix LBFS_FORCE_SPLIT: created by compute force/split. Its post_force runs
   where x(t+dt), v(t+dt/2) and the contact springs are those the forces of the step were
   computed from, and has the compute evaluate its parts there, on the steps it is needed. */

#ifdef FIX_CLASS
// clang-format off
FixStyle(LBFS_FORCE_SPLIT,FixLBFSForceSplit);
// clang-format on
#else

#ifndef LBFS_FIX_LBFS_FORCE_SPLIT_H
#define LBFS_FIX_LBFS_FORCE_SPLIT_H

#include "fix.h"

#include <string>

namespace LAMMPS_NS {

class FixLBFSForceSplit : public Fix {
 public:
  FixLBFSForceSplit(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_force(int) override;

 private:
  std::string compute_id;
  class ComputeLBFSForceSplit *compute;
};

}    // namespace LAMMPS_NS

#endif
#endif
