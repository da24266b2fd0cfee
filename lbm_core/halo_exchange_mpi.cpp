#include "halo_exchange_mpi.h"

#include <climits>
#include <cmath>

namespace lbfs {

namespace {

void check(int rc, const char *what)
{
  if (rc == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int len = 0;
  MPI_Error_string(rc, text, &len);
  throw Error(std::string("lbfs::MpiHaloExchange: ") + what + " failed: " + std::string(text, len));
}

int count_of(std::size_t bytes)
{
  if (bytes > static_cast<std::size_t>(INT_MAX)) throw Error("lbfs::MpiHaloExchange: message too large");
  return static_cast<int>(bytes);
}

// The process grid of a 3-d Cartesian communicator; neighbours wrap around at the box faces.
ProcessGrid cart_grid(MPI_Comm cart)
{
  int topo = MPI_UNDEFINED;
  check(MPI_Topo_test(cart, &topo), "MPI_Topo_test");
  if (topo != MPI_CART) throw Error("lbfs::MpiHaloExchange: the communicator has no Cartesian topology");
  int ndims = 0;
  check(MPI_Cartdim_get(cart, &ndims), "MPI_Cartdim_get");
  if (ndims != 3) throw Error("lbfs::MpiHaloExchange: the Cartesian communicator must have 3 dimensions");
  int dims[3], periods[3], coords[3];
  check(MPI_Cart_get(cart, 3, dims, periods, coords), "MPI_Cart_get");
  ProcessGrid g;
  for (int d = 0; d < 3; ++d) {
    g.dims[d] = dims[d];
    g.coords[d] = coords[d];
    for (int side = 0; side < 2; ++side) {
      int nc[3] = {coords[0], coords[1], coords[2]};
      nc[d] = (nc[d] + (side == 0 ? -1 : 1) + dims[d]) % dims[d];
      check(MPI_Cart_rank(cart, nc, &g.neighbours[d][side]), "MPI_Cart_rank");
    }
  }
  return g;
}

std::array<std::vector<int>, 3> even_cuts(const DomainSpec &domain, const ProcessGrid &g)
{
  std::array<std::vector<int>, 3> cuts;
  for (int d = 0; d < 3; ++d) cuts[d] = split_evenly(domain.size[d], g.dims[d]);
  return cuts;
}

// This rank's sub-box from the cuts of every axis.
std::array<Int3, 2> box_of(const DomainSpec &domain, const ProcessGrid &g, const std::array<std::vector<int>, 3> &cuts)
{
  Int3 off, ext;
  for (int d = 0; d < 3; ++d) {
    const std::vector<int> &c = cuts[d];
    if (static_cast<int>(c.size()) != g.dims[d] + 1 || c.front() != 0 || c.back() != domain.size[d])
      throw Error("lbfs::MpiHaloExchange: cuts of axis " + std::to_string(d) +
                  " must run from 0 to the box size in dims+1 steps");
    for (int k = 0; k < g.dims[d]; ++k)
      if (c[k + 1] <= c[k]) throw Error("lbfs::MpiHaloExchange: every sub-box needs >= 1 cell per axis");
    off[d] = c[g.coords[d]];
    ext[d] = c[g.coords[d] + 1] - c[g.coords[d]];
  }
  return {off, ext};
}

// MPI user op of reduce(): each element of the datatype is [nsum, sums..., maxes...].
// Commutative, element-wise, so every rank gets the same bits; NaN propagates through max.
void sum_then_max(void *in, void *inout, int *len, MPI_Datatype *type)
{
  int bytes = 0;
  MPI_Type_size(*type, &bytes);
  const int n = bytes / static_cast<int>(sizeof(double));
  const double *a = static_cast<const double *>(in);
  double *b = static_cast<double *>(inout);
  for (int e = 0; e < *len; ++e, a += n, b += n) {
    const int nsum = static_cast<int>(b[0]);
    for (int k = 1; k <= nsum; ++k) b[k] = a[k] + b[k];
    for (int k = 1 + nsum; k < n; ++k)
      if (a[k] > b[k] || std::isnan(a[k])) b[k] = a[k];
  }
}

}    // namespace

MpiHaloExchange::MpiHaloExchange(const DomainSpec &domain, MPI_Comm cart) : comm_(cart)
{
  const ProcessGrid g = cart_grid(cart);
  const auto box = box_of(domain, g, even_cuts(domain, g));
  init(domain, g, box[0], box[1]);
}

MpiHaloExchange::MpiHaloExchange(const DomainSpec &domain, MPI_Comm cart, const std::array<std::vector<int>, 3> &cuts)
    : comm_(cart)
{
  const ProcessGrid g = cart_grid(cart);
  const auto box = box_of(domain, g, cuts);
  init(domain, g, box[0], box[1]);
}

MpiHaloExchange::MpiHaloExchange(const DomainSpec &domain, MPI_Comm comm, const ProcessGrid &grid, Int3 offset,
                                 Int3 extent)
    : comm_(comm)
{
  init(domain, grid, offset, extent);
}

MpiHaloExchange::~MpiHaloExchange()
{
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (finalized) return;
  for (auto &kv : red_types_) MPI_Type_free(&kv.second);
  if (sum_max_op_ != MPI_OP_NULL) MPI_Op_free(&sum_max_op_);
}

void MpiHaloExchange::init(const DomainSpec &domain, const ProcessGrid &grid, Int3 offset, Int3 extent)
{
  check(MPI_Comm_rank(comm_, &rank_), "MPI_Comm_rank");
  // Local checks first; every rank then learns whether any rank failed, so all throw together.
  int bad = 0;
  for (int d = 0; d < 3; ++d) {
    const int n = domain.size[d];
    if (grid.dims[d] < 1 || grid.coords[d] < 0 || grid.coords[d] >= grid.dims[d] || extent[d] < 1 || offset[d] < 0 ||
        offset[d] + extent[d] > n)
      bad = 1;
    // The grid's first and last sub-boxes touch the box faces, the others do not.
    if ((grid.coords[d] == 0) != (offset[d] == 0) ||
        (grid.coords[d] == grid.dims[d] - 1) != (offset[d] + extent[d] == n))
      bad = 1;
    for (int side = 0; side < 2; ++side) {
      const bool at_face = grid.coords[d] == (side == 0 ? 0 : grid.dims[d] - 1);
      nb_[d][side] = at_face && !domain.periodic(d) ? MPI_PROC_NULL : grid.neighbours[d][side];
    }
  }
  // Neighbours share their faces cell for cell: the neighbour across face (d, side) has the
  // same offset and extent on the two other axes and abuts this box along d.
  for (int d = 0; d < 3; ++d)
    for (int side = 0; side < 2; ++side) {
      int mine[6] = {offset.x, offset.y, offset.z, extent.x, extent.y, extent.z};
      int theirs[6] = {0, 0, 0, 0, 0, 0};
      const int to = nb_[d][side], from = nb_[d][1 - side];
      check(MPI_Sendrecv(mine, 6, MPI_INT, to, 300 + 2 * d + side, theirs, 6, MPI_INT, from, 300 + 2 * d + side,
                         comm_, MPI_STATUS_IGNORE),
            "MPI_Sendrecv");
      if (from == MPI_PROC_NULL) continue;
      for (int a = 0; a < 3; ++a)    // `theirs` is the box on my side 1 - side
        if (a != d && (theirs[a] != mine[a] || theirs[3 + a] != mine[3 + a])) bad = 1;
      const int n = domain.size[d];
      if (side == 0 ? (offset[d] + extent[d]) % n != theirs[d] : (theirs[d] + theirs[3 + d]) % n != offset[d]) bad = 1;
    }
  int any = 0;
  check(MPI_Allreduce(&bad, &any, 1, MPI_INT, MPI_MAX, comm_), "MPI_Allreduce");
  if (any)
    throw Error("lbfs::MpiHaloExchange: the sub-boxes do not form a regular grid of lattice boxes "
                "(neighbouring sub-boxes must share whole faces, the outer ones touch the box faces)");
  check(MPI_Op_create(&sum_then_max, 1, &sum_max_op_), "MPI_Op_create");
  blocks_.emplace_back(domain, offset, extent);
}

void MpiHaloExchange::exchange(Field f)
{
  Block &b = blocks_[0];
  for (int d = 0; d < 3; ++d)
    for (int side = 0; side < 2; ++side) {
      // Our slab next to face `side` goes to that neighbour; the opposite neighbour's slab
      // fills our ghosts on the other side.
      const int to = nb_[d][side], from = nb_[d][1 - side];
      const Region rs = send_region(b, d, side), rg = ghost_region(b, d, 1 - side);
      const Block::FieldView v = b.view(f);
      if (to != MPI_PROC_NULL) pack(b, f, rs, send_);
      recv_.resize(rg.count() * v.ncomp * v.elem_size);
      sendrecv(to, from, 100 + 2 * d + side);
      if (from != MPI_PROC_NULL) unpack(b, f, rg, recv_, false);
    }
}

void MpiHaloExchange::reverse_add(Field f)
{
  Block &b = blocks_[0];
  for (int d = 2; d >= 0; --d)
    for (int side = 0; side < 2; ++side) {
      // Ghost and owned slabs are disjoint, so with one rank along d (a message to itself) the
      // ghosts of side 1 are still intact when side 0 has been added.
      const int to = nb_[d][side], from = nb_[d][1 - side];
      const Region rg = ghost_region(b, d, side), rs = send_region(b, d, 1 - side);
      const Block::FieldView v = b.view(f);
      if (to != MPI_PROC_NULL) pack(b, f, rg, send_);
      zero(b, f, rg);
      recv_.resize(rs.count() * v.ncomp * v.elem_size);
      sendrecv(to, from, 200 + 2 * d + side);
      if (from != MPI_PROC_NULL) unpack(b, f, rs, recv_, true);
    }
}

// send_ to `to`, recv_ (already sized) from `from`; MPI_PROC_NULL sides move nothing.
void MpiHaloExchange::sendrecv(int to, int from, int tag)
{
  if (to != MPI_PROC_NULL && to != rank_) {
    ++messages_;
    bytes_ += static_cast<long long>(send_.size());
  }
  check(MPI_Sendrecv(send_.data(), to == MPI_PROC_NULL ? 0 : count_of(send_.size()), MPI_BYTE, to, tag, recv_.data(),
                     from == MPI_PROC_NULL ? 0 : count_of(recv_.size()), MPI_BYTE, from, tag, comm_,
                     MPI_STATUS_IGNORE),
        "MPI_Sendrecv");
}

void MpiHaloExchange::reduce(double *sums, int nsum, double *maxes, int nmax)
{
  if (nsum + nmax == 0) return;
  ++collectives_;
  // One kind only: the built-in ops on the values themselves.
  if (nmax == 0) {
    check(MPI_Allreduce(MPI_IN_PLACE, sums, nsum, MPI_DOUBLE, MPI_SUM, comm_), "MPI_Allreduce");
    return;
  }
  if (nsum == 0) {
    check(MPI_Allreduce(MPI_IN_PLACE, maxes, nmax, MPI_DOUBLE, MPI_MAX, comm_), "MPI_Allreduce");
    return;
  }
  // Both: one element of 1 + nsum + nmax doubles (one element cannot be split into segments,
  // so the op always sees the header).
  const int n = 1 + nsum + nmax;
  auto it = red_types_.find(n);
  if (it == red_types_.end()) {
    MPI_Datatype t;
    check(MPI_Type_contiguous(n, MPI_DOUBLE, &t), "MPI_Type_contiguous");
    check(MPI_Type_commit(&t), "MPI_Type_commit");
    it = red_types_.emplace(n, t).first;
  }
  red_.resize(static_cast<std::size_t>(n));
  red_[0] = nsum;
  for (int k = 0; k < nsum; ++k) red_[1 + k] = sums[k];
  for (int k = 0; k < nmax; ++k) red_[1 + nsum + k] = maxes[k];
  check(MPI_Allreduce(MPI_IN_PLACE, red_.data(), 1, it->second, sum_max_op_, comm_), "MPI_Allreduce");
  for (int k = 0; k < nsum; ++k) sums[k] = red_[1 + k];
  for (int k = 0; k < nmax; ++k) maxes[k] = red_[1 + nsum + k];
}

long long MpiHaloExchange::sum(long long local)
{
  ++collectives_;
  long long g = 0;
  check(MPI_Allreduce(&local, &g, 1, MPI_LONG_LONG, MPI_SUM, comm_), "MPI_Allreduce");
  return g;
}

std::vector<std::array<Int3, 2>> MpiHaloExchange::all_boxes()
{
  ++collectives_;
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
