/* LBFS: the pair loop shared by compute contact/persistence and compute contact/network.

   The compute requests an occasional half list with newton off (request_contact_list), which
   holds every pair with a ghost atom on both ranks. for_each_owned_pair visits each pair once
   in the whole run, on the rank owning its atom with the smaller ID, and always with that atom
   first: a pair is then evaluated in the same orientation for any decomposition (with unequal
   radii, h = r - a_i - a_j can round differently for (i, j) and (j, i)). */

#ifndef LBFS_CONTACT_PAIRS_H
#define LBFS_CONTACT_PAIRS_H

#include "atom.h"
#include "compute.h"
#include "force.h"
#include "neigh_list.h"
#include "neigh_request.h"
#include "neighbor.h"

namespace LAMMPS_NS {
namespace lbfs_contacts {

inline void request_contact_list(Compute *c, Neighbor *neighbor, Force *force, int instance)
{
  const int irequest = neighbor->request(c, instance);
  neighbor->requests[irequest]->pair = 0;
  neighbor->requests[irequest]->compute = 1;
  neighbor->requests[irequest]->occasional = 1;
  neighbor->requests[irequest]->newton = 2;
  // sized like the pair's list (radius-based or cutoff-based)
  NeighRequest *pairrequest = neighbor->find_request((void *) force->pair);
  if (pairrequest) neighbor->requests[irequest]->size = pairrequest->size;
}

// f(i, j) for each pair of `list` whose atoms both match `mask_any` and of which at least one
// matches `mask_one`; i has the smaller ID and is owned by this rank; j may be a ghost.
template <class F>
void for_each_owned_pair(const Atom *atom, const NeighList *list, int mask_any, int mask_one, F f)
{
  const int *mask = atom->mask;
  const tagint *tag = atom->tag;
  const int nlocal = atom->nlocal;
  for (int ii = 0; ii < list->inum; ii++) {
    const int i0 = list->ilist[ii];
    const int *jlist = list->firstneigh[i0];
    for (int jj = 0; jj < list->numneigh[i0]; jj++) {
      const int j0 = jlist[jj] & NEIGHMASK;
      if (!(mask[i0] & mask_any) || !(mask[j0] & mask_any)) continue;
      if (!(mask[i0] & mask_one) && !(mask[j0] & mask_one)) continue;
      if (tag[i0] == tag[j0]) continue;    // a periodic self-image
      if (tag[i0] < tag[j0])
        f(i0, j0);
      else if (j0 < nlocal)    // else the rank owning j0 visits it
        f(j0, i0);
    }
  }
}

}    // namespace lbfs_contacts
}    // namespace LAMMPS_NS

#endif
