#pragma once
// HaloExchange over MPI: one block per rank of a 3-d process grid. Messages go only to the six
// face neighbours (three-phase scheme, see halo_exchange.h); the DomainSpec's faces decide
// periodicity. Two ways in:
//   * a caller's 3-d Cartesian communicator, split evenly or by explicit cuts (tests, stand-alone
//     drivers); its periods flags are ignored;
//   * any communicator plus the caller's own grid and sub-box (the LAMMPS plugin hands it
//     comm->procgrid, comm->myloc, comm->procneigh and `world`).
// Reductions are batched: reduce() is one MPI_Allreduce however many values it carries.

#include "halo_exchange.h"

#include <mpi.h>

#include <array>
#include <map>
#include <vector>

namespace lbfs {

// Where this rank sits in a process grid and who its face neighbours are.
struct ProcessGrid {
  Int3 dims{1, 1, 1};      // ranks per axis
  Int3 coords{0, 0, 0};    // this rank's position, 0 <= coords < dims
  // Rank (in the communicator) across face 2d+side. At a box face it is the periodic image
  // (as LAMMPS's procneigh); it is ignored there unless the DomainSpec is periodic along d.
  int neighbours[3][2] = {{0, 0}, {0, 0}, {0, 0}};
};

class MpiHaloExchange : public HaloExchange {
 public:
  // Splits the box evenly over the process grid of `cart` (split_evenly per axis).
  MpiHaloExchange(const DomainSpec &domain, MPI_Comm cart);
  // Explicit split: cuts[d] holds dims[d] + 1 increasing offsets from 0 to domain.size[d].
  MpiHaloExchange(const DomainSpec &domain, MPI_Comm cart, const std::array<std::vector<int>, 3> &cuts);
  // The caller's grid: this rank holds cells [offset, offset + extent). Collective; throws
  // lbfs::Error on every rank if neighbouring sub-boxes do not share their faces cell for cell
  // or the sub-boxes at the grid's ends do not touch the box faces.
  MpiHaloExchange(const DomainSpec &domain, MPI_Comm comm, const ProcessGrid &grid, Int3 offset, Int3 extent);
  ~MpiHaloExchange() override;
  MpiHaloExchange(const MpiHaloExchange &) = delete;
  MpiHaloExchange &operator=(const MpiHaloExchange &) = delete;

  using HaloExchange::sum;
  void exchange(Field f) override;
  void reverse_add(Field f) override;
  void reduce(double *sums, int nsum, double *maxes, int nmax) override;
  long long sum(long long local) override;
  std::vector<std::array<Int3, 2>> all_boxes() override;
  int rank() const override { return rank_; }

  MPI_Comm comm() const { return comm_; }
  // Collectives (reductions, gathers) issued so far on this rank: tests count them per step.
  long long collectives() const { return collectives_; }
  // Point-to-point traffic so far from this rank to other ranks (halo exchanges and reverse
  // adds; a periodic face with one rank along its axis sends to itself and is not counted): the
  // measured input of the scaling model in docs/performance.md.
  long long messages_sent() const { return messages_; }
  long long bytes_sent() const { return bytes_; }

 private:
  void init(const DomainSpec &domain, const ProcessGrid &grid, Int3 offset, Int3 extent);
  void sendrecv(int to, int from, int tag);
  MPI_Comm comm_;
  int rank_ = 0;
  int nb_[3][2];    // neighbour rank per axis and side; MPI_PROC_NULL at wall faces
  std::vector<unsigned char> send_, recv_;
  // Mixed sum/max reductions: one contiguous datatype per length (cached), one user op.
  std::vector<double> red_;
  std::map<int, MPI_Datatype> red_types_;
  MPI_Op sum_max_op_ = MPI_OP_NULL;
  long long collectives_ = 0;
  long long messages_ = 0, bytes_ = 0;
};

}    // namespace lbfs
