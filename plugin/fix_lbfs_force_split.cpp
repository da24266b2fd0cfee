/* LBFS internal fix LBFS_FORCE_SPLIT (see fix_lbfs_force_split.h). */

#include "fix_lbfs_force_split.h"

#include "compute_force_split.h"

#include "error.h"
#include "modify.h"
#include "update.h"

using namespace LAMMPS_NS;
using namespace FixConst;

FixLBFSForceSplit::FixLBFSForceSplit(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), compute(nullptr)
{
  if (narg != 4) error->all(FLERR, "Illegal fix LBFS_FORCE_SPLIT command (internal to compute force/split)");
  compute_id = arg[3];
}

int FixLBFSForceSplit::setmask()
{
  return POST_FORCE;
}

void FixLBFSForceSplit::init()
{
  const int icompute = modify->find_compute(compute_id);
  compute = icompute < 0 ? nullptr : dynamic_cast<ComputeLBFSForceSplit *>(modify->compute[icompute]);
  if (!compute) error->all(FLERR, "Fix {}: compute force/split {} does not exist", id, compute_id);
}

void FixLBFSForceSplit::setup(int vflag)
{
  post_force(vflag);
}

void FixLBFSForceSplit::post_force(int)
{
  if (compute->matchstep(update->ntimestep)) compute->evaluate_parts();
}
