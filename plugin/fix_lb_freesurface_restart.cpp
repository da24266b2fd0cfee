/* ----------------------------------------------------------------------
   LBFS: fix lb/freesurface, restart. The small global state goes into the fix's record in the
   LAMMPS restart file; the lattice goes into a side file "<restart file>.lbfs" that all ranks
   write and read together with MPI-IO, each only its own sub-box (lbfs_fluid_restart.h).
   Nothing is gathered on one rank, and a run written on P ranks continues on any Q ranks.

   LAMMPS (29Sep2021) calls write_restart(fp) on every rank while it writes the fix records,
   before it knows the fix wants a file of its own, and write_restart_file(name) on every rank
   after the restart file is closed. So write_restart() writes the record with an empty name
   field and remembers where it is; write_restart_file() writes the side file and then rank 0
   fills in its name. Reading: restart(record) on every rank at the `fix` command (the side
   file is checked there), restore_state() once the lattice exists.
------------------------------------------------------------------------- */

#include "fix_lb_freesurface_impl.h"
#include "lbfs_mpi_check.h"

#include "lbfs_fluid_restart.h"

#include "lbm_core/fluid.h"

#include "comm.h"
#include "error.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>

using namespace LAMMPS_NS;

namespace {

// The fix's record, in doubles: magic, version, nx, ny, nz, values per cell, pool, LB steps,
// tau, header length, lattice checksum (its 64 bits), side file bytes, then the output vector
// of the last step (so thermo after a restart continues seamlessly); then kNameBytes chars:
// the side file's name as written (NUL-terminated); then (version 4) the number B of
// bounce-back bodies and their load not yet released (bounceback_release), 6 doubles per body
// in tag order (force, torque; lattice units, summed over ranks); then (version 5) the number
// of bodies and the half of their last LB step's load not yet given under md_substeps
// (mean_of_two_lb_steps), 6 doubles per body in the same order and units (0 bodies: none).
constexpr double kRestartMagic = 20211205.0;
// 2: the whole lattice inside the record (LBFS before the side file); refused with a message.
// 3: no held load (before bounceback_release); read with held = 0, which is what such a run
//    had (its load was released at once).
// 4: no pending half (before the two-step mean of md_substeps); read with none, which is what
//    such a run had (it gave each LB step's load at once).
constexpr double kRestartVersion = 5.0;
constexpr int kHeader = 12 + FixLBFSFreeSurface::kNumOutputs;
constexpr int kNameBytes = 4096;

lbfs::Int3 size_of(const int n[3])
{
  return {n[0], n[1], n[2]};
}

// The header file LAMMPS wrote for `file` (a '%' in the name: multiprocessor files).
std::string header_file(const std::string &file)
{
  std::string h = file;
  const auto pct = h.find('%');
  if (pct != std::string::npos) h.replace(pct, 1, "base");
  return h;
}

} // namespace

// One log line per side file: what, how big, how fast (the slowest rank's time).
void FixLBFSFreeSurface::report_lattice_io(const char *what, const std::string &file,
                                           double seconds)
{
  double t = 0.0;
  LBFS_MPI(MPI_Allreduce, &seconds, &t, 1, MPI_DOUBLE, MPI_MAX, world);
  if (comm->me != 0) return;
  const double mb = lbfs::lattice_file_bytes(size_of(nglobal_)) / 1e6;
  utils::logmesg(lmp, "Fix lb/freesurface: {} the lattice {} ({:.1f} MB) in {:.3f} s\n", what, file,
                 mb, t);
}

// The bounce-back bodies' held load, summed over ranks (each holds the part of its links).
std::vector<double> FixLBFSFreeSurface::held_load()
{
  std::vector<double> mine, all;
  if (!built_ || !impl_->impactor) return all;
  for (const lbfs::SphereLoad &h : impl_->impactor->held())
    for (const double *v : {h.force.data(), h.torque.data()}) mine.insert(mine.end(), v, v + 3);
  all.assign(mine.size(), 0.0);
  LBFS_MPI(MPI_Allreduce, mine.data(), all.data(), static_cast<int>(mine.size()), MPI_DOUBLE,
           MPI_SUM, world);
  return all;
}

void FixLBFSFreeSurface::write_restart(FILE *fp)
{
  double hdr[kHeader] = {kRestartMagic, kRestartVersion};
  hdr[9] = kHeader;
  const std::vector<double> held = held_load(); // collective
  if (built_) { // else: no fluid yet, a record of zero cells
    lbfs::Fluid &fl = fluid();
    const lbfs::Int3 n = size_of(nglobal_);
    hdr[2] = n.x;
    hdr[3] = n.y;
    hdr[4] = n.z;
    hdr[5] = lbfs::kCellValues;
    hdr[6] = fl.halo().sum(fl.excess_pool());
    hdr[7] = static_cast<double>(lb_steps_);
    hdr[8] = tau_;
    lattice_checksum_ = lbfs::lattice_checksum(fl.blocks()[0], n, world);
    std::memcpy(&hdr[10], &lattice_checksum_, sizeof(double));
    hdr[11] = static_cast<double>(lbfs::lattice_file_bytes(n));
    for (int q = 0; q < kNumOutputs; ++q) hdr[12 + q] = outputs_[q];
  }
  if (comm->me != 0) return;
  const char name[kNameBytes] = {0}; // filled in by write_restart_file()
  const double nheld = static_cast<double>(held.size() / 6);
  const double npending = static_cast<double>(bb_pending_.size() / 6);
  const int size =
      static_cast<int>((kHeader + 2 + held.size() + bb_pending_.size()) * sizeof(double)) +
      kNameBytes;
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(hdr, sizeof(double), kHeader, fp);
  lattice_name_at_ = built_ ? ftell(fp) : -1;
  fwrite(name, 1, kNameBytes, fp);
  fwrite(&nheld, sizeof(double), 1, fp);
  if (!held.empty()) fwrite(held.data(), sizeof(double), held.size(), fp);
  fwrite(&npending, sizeof(double), 1, fp);
  if (!bb_pending_.empty()) fwrite(bb_pending_.data(), sizeof(double), bb_pending_.size(), fp);
}

void FixLBFSFreeSurface::write_restart_file(const char *file)
{
  if (!built_) return;
  const std::string head = header_file(file), side = head + ".lbfs";
  if (side.size() >= static_cast<std::size_t>(kNameBytes))
    error->all(FLERR, "Fix lb/freesurface: restart file name '{}' is longer than {} characters",
               side, kNameBytes - 1);
  const double t0 = MPI_Wtime();
  try {
    lbfs::write_lattice_file(side, fluid().blocks()[0], size_of(nglobal_), lattice_checksum_,
                             world);
  } catch (lbfs::Error &e) {
    error->all(FLERR, "Fix lb/freesurface: {}", e.what());
  }
  report_lattice_io("wrote", side, MPI_Wtime() - t0);
  // Rank 0 names the side file in the record it wrote (the restart file is closed by now).
  std::string problem;
  if (comm->me == 0) {
    FILE *fp = fopen(head.c_str(), "r+b");
    if (!fp) {
      problem = fmt::format("cannot reopen '{}': {}", head, strerror(errno));
    } else {
      char name[kNameBytes] = {0};
      std::memcpy(name, side.c_str(), side.size());
      if (lattice_name_at_ < 0 || fseek(fp, lattice_name_at_, SEEK_SET) != 0 ||
          fwrite(name, 1, kNameBytes, fp) != static_cast<std::size_t>(kNameBytes))
        problem = fmt::format("cannot write the lattice file's name into '{}'", head);
      if (fclose(fp) != 0 && problem.empty())
        problem = fmt::format("cannot close '{}': {}", head, strerror(errno));
    }
  }
  int len = static_cast<int>(problem.size());
  LBFS_MPI(MPI_Bcast, &len, 1, MPI_INT, 0, world);
  if (len) {
    problem.resize(len);
    LBFS_MPI(MPI_Bcast, &problem[0], len, MPI_CHAR, 0, world);
    error->all(FLERR, "Fix lb/freesurface: {}", problem);
  }
  lattice_name_at_ = -1;
}

void FixLBFSFreeSurface::restart(char *buf)
{
  const double *d = reinterpret_cast<const double *>(buf);
  if (d[0] != kRestartMagic)
    error->all(FLERR, "Fix lb/freesurface: the restart record is not an lb/freesurface state");
  if (d[1] == 2.0)
    error->all(FLERR, "Fix lb/freesurface: the restart file was written by an earlier LBFS "
                      "(record version 2, the lattice inside the LAMMPS restart file); this "
                      "version reads only versions 3 to 5 (lattice in a side file): continue the "
                      "run with the LBFS that wrote it");
  if (d[1] != kRestartVersion && d[1] != 3.0 && d[1] != 4.0)
    error->all(FLERR, "Fix lb/freesurface: restart record of version {}, expected 3 to {}", d[1],
               kRestartVersion);
  if (static_cast<int>(d[9]) != kHeader)
    error->all(FLERR, "Fix lb/freesurface: restart record header of {} values, expected {}", d[9],
               kHeader);
  const int n[3] = {static_cast<int>(d[2]), static_cast<int>(d[3]), static_cast<int>(d[4])};
  if (static_cast<long long>(n[0]) * n[1] * n[2] == 0) return; // written before the first run
  if (static_cast<int>(d[5]) != lbfs::kCellValues)
    error->all(FLERR, "Fix lb/freesurface: restart record has {} values per cell, expected {}",
               d[5], lbfs::kCellValues);
  const char *name = buf + kHeader * sizeof(double);
  lattice_file_.assign(name, strnlen(name, kNameBytes));
  if (lattice_file_.empty())
    error->all(FLERR, "Fix lb/freesurface: the restart record names no lattice file (was "
                      "write_restart interrupted?)");
  std::uint64_t sum;
  std::memcpy(&sum, &d[10], sizeof sum);
  // Fail at the fix command already if the side file is missing or belongs elsewhere.
  try {
    lbfs::check_lattice_file(lattice_file_, size_of(n), sum, world);
  } catch (lbfs::Error &e) {
    error->all(FLERR, "Fix lb/freesurface: {}", e.what());
  }
  restart_state_.assign(d, d + kHeader);
  restart_held_.clear();
  restart_pending_.clear();
  const char *at = name + kNameBytes;
  // n bodies' 6 values each at `at` into v (memcpy: the record need not be aligned)
  auto read_bodies = [&at](std::vector<double> &v) {
    double nb;
    std::memcpy(&nb, at, sizeof nb);
    at += sizeof nb;
    v.resize(6 * static_cast<std::size_t>(nb));
    if (!v.empty()) // memcpy of a null data() is undefined even for 0 bytes
      std::memcpy(v.data(), at, v.size() * sizeof(double));
    at += v.size() * sizeof(double);
  };
  if (d[1] >= 4.0) read_bodies(restart_held_);    // the held load (none in version 3)
  if (d[1] >= 5.0) read_bodies(restart_pending_); // the pending half (none before 5)
}

void FixLBFSFreeSurface::restore_state()
{
  const double *d = restart_state_.data();
  for (int a = 0; a < 3; ++a)
    if (static_cast<int>(d[2 + a]) != nglobal_[a])
      error->all(FLERR,
                 "Fix lb/freesurface: the restart file holds a {} x {} x {} lattice, "
                 "this box and dx give {} x {} x {}",
                 d[2], d[3], d[4], nglobal_[0], nglobal_[1], nglobal_[2]);
  if (std::fabs(d[8] - tau_) > 1e-12 * tau_ && comm->me == 0)
    error->warning(FLERR, "Fix lb/freesurface: tau changed from {} (restart file) to {}", d[8],
                   tau_);
  std::uint64_t sum;
  std::memcpy(&sum, &d[10], sizeof sum);
  lbfs::Fluid &fl = fluid();
  const double t0 = MPI_Wtime();
  try {
    lbfs::read_lattice_file(lattice_file_, fl.blocks()[0], size_of(nglobal_), sum, world);
  } catch (lbfs::Error &e) {
    error->all(FLERR, "Fix lb/freesurface: {}", e.what());
  }
  report_lattice_io("read", lattice_file_, MPI_Wtime() - t0);
  fl.pool_ref() = comm->me == 0 ? d[6] : 0.0; // the pool is a sum over ranks
  lb_steps_ = static_cast<long long>(d[7]);
  for (int k = 0; k < kNumOutputs; ++k) outputs_[k] = d[12 + k];
  for (lbfs::Field f : {lbfs::Field::kFlags, lbfs::Field::kPdf, lbfs::Field::kFill,
                        lbfs::Field::kMass, lbfs::Field::kMacro, lbfs::Field::kExcess})
    fl.halo().exchange(f);
  restart_state_.clear();
  restart_state_.shrink_to_fit();
}

// The held load goes to rank 0 (the release is linear in it, so where it sits changes the
// released load by round-off only); a version 3 record holds none.
void FixLBFSFreeSurface::restore_held()
{
  lbfs::MovingSpheres &bb = *impl_->impactor;
  // The pending half of the two-step mean (every rank holds it whole).
  if (!restart_pending_.empty() && restart_pending_.size() != 6 * bb.size())
    error->all(FLERR,
               "Fix lb/freesurface: the restart file holds the pending md_substeps load of {} "
               "bounce-back bodies, bounceback_group {} has {}",
               restart_pending_.size() / 6, bb_group_, bb.size());
  bb_pending_ = restart_pending_;
  restart_pending_.clear();
  if (restart_held_.empty()) return;
  if (restart_held_.size() != 6 * bb.size())
    error->all(FLERR,
               "Fix lb/freesurface: the restart file holds the unreleased load of {} bounce-back "
               "bodies (bounceback_release), bounceback_group {} has {}",
               restart_held_.size() / 6, bb_group_, bb.size());
  std::vector<lbfs::SphereLoad> held(bb.size());
  double biggest = 0.0;
  for (std::size_t b = 0; b < held.size(); ++b)
    for (int k = 0; k < 3; ++k) {
      held[b].force[k] = comm->me == 0 ? restart_held_[6 * b + k] : 0.0;
      held[b].torque[k] = comm->me == 0 ? restart_held_[6 * b + 3 + k] : 0.0;
      biggest = std::max(biggest, std::fabs(restart_held_[6 * b + k]));
    }
  if (bb_release_ == 1.0) { // no release filter: nothing would ever release it
    if (biggest > 0.0 && comm->me == 0)
      error->warning(FLERR,
                     "Fix lb/freesurface: the restart file holds bounce-back load not yet "
                     "released (up to {} in lattice units) and bounceback_release is 1: it is "
                     "dropped; continue with the run's bounceback_release to keep it",
                     biggest);
    restart_held_.clear();
    return;
  }
  try {
    bb.set_held(held);
  } catch (lbfs::Error &e) {
    error->all(FLERR, "Fix lb/freesurface: {}", e.what());
  }
  restart_held_.clear();
}
