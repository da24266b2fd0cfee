// LBFS: halo exchange of lbm_core blocks over LAMMPS's processor grid (see the header).

#include "lbfs_halo_exchange.h"

#include <string>

namespace lbfs {

LammpsGridHaloExchange::LammpsGridHaloExchange(const DomainSpec &domain, Int3 offset, Int3 extent,
                                               MPI_Comm world, const int neighbours[3][2],
                                               const bool at_edge[3][2])
    : world_(world)
{
  MPI_Comm_rank(world_, &me_);
  for (int d = 0; d < 3; ++d)
    for (int side = 0; side < 2; ++side)
      nb_[d][side] =
          (at_edge[d][side] && !domain.periodic(d)) ? MPI_PROC_NULL : neighbours[d][side];
  blocks_.emplace_back(domain, offset, extent);

  // Neighbours must share their faces cell for cell: the neighbour across face (d, side) has
  // the same offset and extent on the two other axes and abuts this box along d.
  int bad = 0;
  for (int d = 0; d < 3; ++d)
    for (int side = 0; side < 2; ++side) {
      int mine[6] = {offset.x, offset.y, offset.z, extent.x, extent.y, extent.z};
      int theirs[6] = {0, 0, 0, 0, 0, 0};
      const int to = nb_[d][side], from = nb_[d][1 - side];
      MPI_Sendrecv(mine, 6, MPI_INT, to, 100 + 2 * d + side, theirs, 6, MPI_INT, from,
                   100 + 2 * d + side, world_, MPI_STATUS_IGNORE);
      if (from == MPI_PROC_NULL) continue;
      // `theirs` is the box on my side (1 - side).
      for (int a = 0; a < 3; ++a) {
        if (a == d) continue;
        if (theirs[a] != mine[a] || theirs[3 + a] != mine[3 + a]) bad = 1;
      }
      const int n = domain.size[d];
      if (side == 0) { // from my +d neighbour: it starts where I end
        if ((offset[d] + extent[d]) % n != theirs[d]) bad = 1;
      } else { // from my -d neighbour: it ends where I start
        if ((theirs[d] + theirs[3 + d]) % n != offset[d]) bad = 1;
      }
    }
  int any = 0;
  MPI_Allreduce(&bad, &any, 1, MPI_INT, MPI_MAX, world_);
  if (any)
    throw Error("the LAMMPS sub-domains do not form a regular grid of lattice boxes "
                "(neighbouring sub-domains must share whole faces)");
}

void LammpsGridHaloExchange::exchange(Field f)
{
  Block &b = blocks_[0];
  for (int d = 0; d < 3; ++d)
    for (int side = 0; side < 2; ++side) {
      const int to = partner(d, side), from = partner(d, 1 - side);
      if (to != MPI_PROC_NULL)
        pack(b, f, send_region(b, d, side), send_[0]);
      else
        send_[0].clear();
      const Region g = ghost_region(b, d, 1 - side);
      const Block::FieldView v = b.view(f);
      recv_[0].resize(from != MPI_PROC_NULL ? g.count() * v.ncomp * v.elem_size : 0);
      MPI_Sendrecv(send_[0].data(), static_cast<int>(send_[0].size()), MPI_BYTE, to, 2 * d + side,
                   recv_[0].data(), static_cast<int>(recv_[0].size()), MPI_BYTE, from, 2 * d + side,
                   world_, MPI_STATUS_IGNORE);
      if (from != MPI_PROC_NULL) unpack(b, f, g, recv_[0], false);
    }
}

void LammpsGridHaloExchange::reverse_add(Field f)
{
  Block &b = blocks_[0];
  for (int d = 2; d >= 0; --d) {
    // Pack both ghost slabs before zeroing: with one rank along d both go to this rank itself.
    for (int side = 0; side < 2; ++side) {
      const Region g = ghost_region(b, d, side);
      if (partner(d, side) != MPI_PROC_NULL)
        pack(b, f, g, send_[side]);
      else
        send_[side].clear();
      zero(b, f, g);
    }
    for (int side = 0; side < 2; ++side) {
      const int to = partner(d, side), from = partner(d, 1 - side);
      const Region r = send_region(b, d, 1 - side);
      const Block::FieldView v = b.view(f);
      recv_[side].resize(from != MPI_PROC_NULL ? r.count() * v.ncomp * v.elem_size : 0);
      MPI_Sendrecv(send_[side].data(), static_cast<int>(send_[side].size()), MPI_BYTE, to,
                   50 + 2 * d + side, recv_[side].data(), static_cast<int>(recv_[side].size()),
                   MPI_BYTE, from, 50 + 2 * d + side, world_, MPI_STATUS_IGNORE);
      if (from != MPI_PROC_NULL) unpack(b, f, r, recv_[side], true);
    }
  }
}

double LammpsGridHaloExchange::sum(double local)
{
  double out = 0.0;
  MPI_Allreduce(&local, &out, 1, MPI_DOUBLE, MPI_SUM, world_);
  return out;
}

double LammpsGridHaloExchange::max(double local)
{
  double out = 0.0;
  MPI_Allreduce(&local, &out, 1, MPI_DOUBLE, MPI_MAX, world_);
  return out;
}

long long LammpsGridHaloExchange::sum(long long local)
{
  long long out = 0;
  MPI_Allreduce(&local, &out, 1, MPI_LONG_LONG, MPI_SUM, world_);
  return out;
}

std::vector<std::array<Int3, 2>> LammpsGridHaloExchange::all_boxes()
{
  int nprocs = 1;
  MPI_Comm_size(world_, &nprocs);
  const Block &b = blocks_[0];
  int mine[6] = {b.offset().x, b.offset().y, b.offset().z,
                 b.extent().x, b.extent().y, b.extent().z};
  std::vector<int> all(6 * static_cast<std::size_t>(nprocs));
  MPI_Allgather(mine, 6, MPI_INT, all.data(), 6, MPI_INT, world_);
  std::vector<std::array<Int3, 2>> out(nprocs);
  for (int p = 0; p < nprocs; ++p)
    out[p] = {Int3{all[6 * p], all[6 * p + 1], all[6 * p + 2]},
              Int3{all[6 * p + 3], all[6 * p + 4], all[6 * p + 5]}};
  return out;
}

} // namespace lbfs
