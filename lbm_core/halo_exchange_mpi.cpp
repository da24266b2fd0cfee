#include "halo_exchange_mpi.h"

#include <climits>

namespace lbfs {

namespace {

void check(int rc, const char *what)
{
  if (rc != MPI_SUCCESS) throw Error(std::string("lbfs::MpiCartHaloExchange: ") + what + " failed");
}

int count_of(std::size_t bytes)
{
  if (bytes > static_cast<std::size_t>(INT_MAX)) throw Error("lbfs::MpiCartHaloExchange: message too large");
  return static_cast<int>(bytes);
}

std::array<std::vector<int>, 3> even_cuts(const DomainSpec &domain, MPI_Comm cart)
{
  int topo = MPI_UNDEFINED;
  check(MPI_Topo_test(cart, &topo), "MPI_Topo_test");
  if (topo != MPI_CART) throw Error("lbfs::MpiCartHaloExchange: the communicator has no Cartesian topology");
  int ndims = 0;
  check(MPI_Cartdim_get(cart, &ndims), "MPI_Cartdim_get");
  if (ndims != 3) throw Error("lbfs::MpiCartHaloExchange: the Cartesian communicator must have 3 dimensions");
  int dims[3], periods[3], coords[3];
  check(MPI_Cart_get(cart, 3, dims, periods, coords), "MPI_Cart_get");
  std::array<std::vector<int>, 3> cuts;
  for (int d = 0; d < 3; ++d) cuts[d] = split_evenly(domain.size[d], dims[d]);
  return cuts;
}

}    // namespace

MpiCartHaloExchange::MpiCartHaloExchange(const DomainSpec &domain, MPI_Comm cart) : comm_(cart)
{
  init(domain, even_cuts(domain, cart));
}

MpiCartHaloExchange::MpiCartHaloExchange(const DomainSpec &domain, MPI_Comm cart,
                                         const std::array<std::vector<int>, 3> &cuts)
    : comm_(cart)
{
  even_cuts(domain, cart);    // validates the topology
  init(domain, cuts);
}

void MpiCartHaloExchange::init(const DomainSpec &domain, const std::array<std::vector<int>, 3> &cuts)
{
  int dims[3], periods[3], coords[3];
  check(MPI_Cart_get(comm_, 3, dims, periods, coords), "MPI_Cart_get");
  check(MPI_Comm_rank(comm_, &rank_), "MPI_Comm_rank");
  Int3 off, ext;
  for (int d = 0; d < 3; ++d) {
    const std::vector<int> &c = cuts[d];
    if (static_cast<int>(c.size()) != dims[d] + 1 || c.front() != 0 || c.back() != domain.size[d])
      throw Error("lbfs::MpiCartHaloExchange: cuts of axis " + std::to_string(d) +
                  " must run from 0 to the box size in dims+1 steps");
    for (int k = 0; k < dims[d]; ++k)
      if (c[k + 1] <= c[k]) throw Error("lbfs::MpiCartHaloExchange: every sub-box needs >= 1 cell per axis");
    off[d] = c[coords[d]];
    ext[d] = c[coords[d] + 1] - c[coords[d]];
    for (int side = 0; side < 2; ++side) {
      int nc[3] = {coords[0], coords[1], coords[2]};
      nc[d] += side == 0 ? -1 : 1;
      if (nc[d] < 0 || nc[d] >= dims[d]) {
        if (!domain.periodic(d)) {
          nb_[d][side] = MPI_PROC_NULL;
          continue;
        }
        nc[d] = (nc[d] + dims[d]) % dims[d];
      }
      check(MPI_Cart_rank(comm_, nc, &nb_[d][side]), "MPI_Cart_rank");
    }
  }
  blocks_.emplace_back(domain, off, ext);
}

void MpiCartHaloExchange::exchange(Field f)
{
  Block &b = blocks_[0];
  for (int d = 0; d < 3; ++d)
    for (int side = 0; side < 2; ++side) {
      // Our slab next to face `side` goes to that neighbour; the opposite neighbour's slab
      // fills our ghosts on the other side.
      const int to = nb_[d][side], from = nb_[d][1 - side];
      const Region rs = send_region(b, d, side), rg = ghost_region(b, d, 1 - side);
      const Block::FieldView v = b.view(f);
      pack(b, f, rs, send_);
      recv_.resize(rg.count() * v.ncomp * v.elem_size);
      sendrecv(to, from, 100 + 2 * d + side);
      if (from != MPI_PROC_NULL) unpack(b, f, rg, recv_, false);
    }
}

void MpiCartHaloExchange::reverse_add(Field f)
{
  Block &b = blocks_[0];
  for (int d = 2; d >= 0; --d)
    for (int side = 0; side < 2; ++side) {
      const int to = nb_[d][side], from = nb_[d][1 - side];
      const Region rg = ghost_region(b, d, side), rs = send_region(b, d, 1 - side);
      const Block::FieldView v = b.view(f);
      pack(b, f, rg, send_);
      zero(b, f, rg);
      recv_.resize(rs.count() * v.ncomp * v.elem_size);
      sendrecv(to, from, 200 + 2 * d + side);
      if (from != MPI_PROC_NULL) unpack(b, f, rs, recv_, true);
    }
}

// send_ to `to`, recv_ (already sized) from `from`; MPI_PROC_NULL sides move nothing.
void MpiCartHaloExchange::sendrecv(int to, int from, int tag)
{
  check(MPI_Sendrecv(send_.data(), to == MPI_PROC_NULL ? 0 : count_of(send_.size()), MPI_BYTE, to,
                     tag, recv_.data(), from == MPI_PROC_NULL ? 0 : count_of(recv_.size()),
                     MPI_BYTE, from, tag, comm_, MPI_STATUS_IGNORE),
        "MPI_Sendrecv");
}

double MpiCartHaloExchange::sum(double local)
{
  double g = 0.0;
  check(MPI_Allreduce(&local, &g, 1, MPI_DOUBLE, MPI_SUM, comm_), "MPI_Allreduce");
  return g;
}

void MpiCartHaloExchange::sum(double *v, int n)
{
  check(MPI_Allreduce(MPI_IN_PLACE, v, n, MPI_DOUBLE, MPI_SUM, comm_), "MPI_Allreduce");
}

double MpiCartHaloExchange::max(double local)
{
  double g = 0.0;
  check(MPI_Allreduce(&local, &g, 1, MPI_DOUBLE, MPI_MAX, comm_), "MPI_Allreduce");
  return g;
}

long long MpiCartHaloExchange::sum(long long local)
{
  long long g = 0;
  check(MPI_Allreduce(&local, &g, 1, MPI_LONG_LONG, MPI_SUM, comm_), "MPI_Allreduce");
  return g;
}

std::vector<std::array<Int3, 2>> MpiCartHaloExchange::all_boxes()
{
  const Block &b = blocks_[0];
  int mine[6] = {b.offset().x, b.offset().y, b.offset().z, b.extent().x, b.extent().y, b.extent().z};
  int size = 0;
  check(MPI_Comm_size(comm_, &size), "MPI_Comm_size");
  std::vector<int> all(6 * static_cast<std::size_t>(size));
  check(MPI_Allgather(mine, 6, MPI_INT, all.data(), 6, MPI_INT, comm_), "MPI_Allgather");
  std::vector<std::array<Int3, 2>> out;
  for (int r = 0; r < size; ++r)
    out.push_back({Int3{all[6 * r], all[6 * r + 1], all[6 * r + 2]}, Int3{all[6 * r + 3], all[6 * r + 4], all[6 * r + 5]}});
  return out;
}

}    // namespace lbfs
