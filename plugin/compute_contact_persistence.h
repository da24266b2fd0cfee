/* LBFS compute contact/persistence: H0 persistent homology of the normal contact-force network
   (paper Sec. III.F, App. C). The algorithm is persistence_h0.h; this class gathers the links
   from pair granular/suspension (and fix wall/suspension). See
   docs/compute_contact_persistence.md. */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(contact/persistence,ComputeLBFSContactPersistence);
// clang-format on
#else

#ifndef LBFS_COMPUTE_CONTACT_PERSISTENCE_H
#define LBFS_COMPUTE_CONTACT_PERSISTENCE_H

#include "compute.h"

#include <string>

namespace LAMMPS_NS {

class ComputeLBFSContactPersistence : public Compute {
 public:
  ComputeLBFSContactPersistence(class LAMMPS *, int, char **);
  ~ComputeLBFSContactPersistence() override;
  void init() override;
  void init_list(int, class NeighList *) override;
  void compute_vector() override;
  void compute_local() override;
  double memory_usage() override;

 private:
  double norm_value;     // > 0: the `norm` number; 0: F0 from density, amin, gravity
  double rho_f, grav;    // F0 = 4/3 pi rho_f amin^3 g
  double amin;           // > 0 when given; else the smallest radius of the group (init)
  double fnorm;          // the normalisation in use (init)
  int impactor_bit;      // group bit of `impactor`, 0 without
  std::string wall_id;
  class FixLBFSWallSuspension *wall;
  class Pair *pair;
  class NeighList *list;
  double vec[5];
  int nrows_max;

  void compute_diagram();
};

}    // namespace LAMMPS_NS

#endif
#endif
