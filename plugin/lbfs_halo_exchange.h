#pragma once
// LBFS: halo exchange of lbm_core blocks over LAMMPS's Cartesian processor grid.
//
// One lbm_core Block per MPI rank, covering exactly that rank's LAMMPS sub-domain. The six
// neighbours come from LAMMPS (comm->procneigh); messages go over LAMMPS's `world`
// communicator, never MPI_COMM_WORLD (multi-partition runs keep working). The scheme is
// lbm_core's three-phase one (x, then y with x ghosts, then z with x and y ghosts), so edge
// and corner ghosts arrive without diagonal messages and a rank count of 1 reproduces
// lbm_core's LocalHaloExchange exactly. Internal to the plugin (no LAMMPS headers needed).

#include "lbm_core/halo_exchange.h"

#include <mpi.h>

#include <vector>

namespace lbfs {

class LammpsGridHaloExchange : public HaloExchange {
 public:
  // offset/extent: this rank's sub-box in global cells. neighbours[d][side]: rank of the
  // neighbouring sub-domain across face 2d+side (LAMMPS's procneigh); at_edge[d][side]: true
  // where this sub-domain touches the box face (no neighbour unless periodic).
  // Throws lbfs::Error if neighbouring sub-domains do not share their faces cell for cell.
  LammpsGridHaloExchange(const DomainSpec &domain, Int3 offset, Int3 extent, MPI_Comm world,
                         const int neighbours[3][2], const bool at_edge[3][2]);

  void exchange(Field f) override;
  void reverse_add(Field f) override;
  double sum(double local) override;
  double max(double local) override;
  long long sum(long long local) override;
  std::vector<std::array<Int3, 2>> all_boxes() override;
  int rank() const override { return me_; }

  MPI_Comm comm() const { return world_; }

 private:
  int partner(int d, int side) const { return nb_[d][side]; } // MPI_PROC_NULL: none
  MPI_Comm world_;
  int me_ = 0;
  int nb_[3][2];
  std::vector<unsigned char> send_[2], recv_[2];
};

} // namespace lbfs
