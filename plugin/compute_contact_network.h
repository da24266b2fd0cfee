/* LBFS compute contact/network: one row per interacting pair (and sphere-wall pair) of
   pair granular/suspension / fix wall/suspension, for plotting the force network. See
   docs/compute_contact_network.md. */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(contact/network,ComputeLBFSContactNetwork);
// clang-format on
#else

#ifndef LBFS_COMPUTE_CONTACT_NETWORK_H
#define LBFS_COMPUTE_CONTACT_NETWORK_H

#include "compute.h"

#include <string>

namespace LAMMPS_NS {

class ComputeLBFSContactNetwork : public Compute {
 public:
  static constexpr int kColumns = 16;
  ComputeLBFSContactNetwork(class LAMMPS *, int, char **);
  ~ComputeLBFSContactNetwork() override;
  void init() override;
  void compute_local() override;
  double memory_usage() override;

 private:
  int contacts_only;
  std::string wall_id;
  class FixLBFSWallSuspension *wall;
  class PairLBFSGranularSuspension *pair;
  int nrows_max;
  double *row(int r);
};

}    // namespace LAMMPS_NS

#endif
#endif
