#pragma once
// HaloExchange over MPI: one block per rank of a 3-d Cartesian communicator supplied by the
// caller. The DomainSpec's faces decide periodicity (the communicator's own periods flags are
// ignored, so a communicator that is periodic everywhere, like LAMMPS's, is fine). Messages go
// only to the six face neighbours (three-phase scheme, see halo_exchange.h).

#include "halo_exchange.h"

#include <mpi.h>

#include <array>
#include <vector>

namespace lbfs {

class MpiCartHaloExchange : public HaloExchange {
 public:
  // Splits the box evenly over the process grid of `cart` (split_evenly per axis).
  MpiCartHaloExchange(const DomainSpec &domain, MPI_Comm cart);
  // Explicit split: cuts[d] holds dims[d] + 1 increasing offsets from 0 to domain.size[d].
  MpiCartHaloExchange(const DomainSpec &domain, MPI_Comm cart, const std::array<std::vector<int>, 3> &cuts);

  using HaloExchange::sum;
  void exchange(Field f) override;
  void reverse_add(Field f) override;
  double sum(double local) override;
  void sum(double *v, int n) override;
  double max(double local) override;
  long long sum(long long local) override;
  std::vector<std::array<Int3, 2>> all_boxes() override;
  int rank() const override { return rank_; }

 private:
  void sendrecv(int to, int from, int tag);
  void init(const DomainSpec &domain, const std::array<std::vector<int>, 3> &cuts);
  MPI_Comm comm_;
  int rank_ = 0;
  int nb_[3][2];    // neighbour rank per axis and side; MPI_PROC_NULL at wall faces
  std::vector<unsigned char> send_, recv_;
};

}    // namespace lbfs
