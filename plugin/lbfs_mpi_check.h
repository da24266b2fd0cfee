#pragma once
// LBFS: MPI return codes in plugin/. LBFS_MPI(MPI_Allreduce, args...) calls the function and,
// if it does not return MPI_SUCCESS, stops the run with error->one naming the call and MPI's
// error text. error->one, not error->all: the failure is this rank's, and the other ranks may
// already be waiting inside the collective. (LAMMPS leaves `world` with MPI's default handler,
// MPI_ERRORS_ARE_FATAL, which aborts before returning; the check matters where a user or an
// MPI library installs MPI_ERRORS_RETURN.) Needs `error` in scope (any LAMMPS Pointers class).

#include "error.h"

#include <mpi.h>

#include <string>

namespace LAMMPS_NS {
namespace lbfs_mpi {

// "MPI_Allreduce failed (MPI error 2): <MPI's text for code 2>"
inline std::string failure(int rc, const char *call)
{
  char text[MPI_MAX_ERROR_STRING];
  int len = 0;
  if (MPI_Error_string(rc, text, &len) != MPI_SUCCESS) len = 0;
  return std::string(call) + " failed (MPI error " + std::to_string(rc) + "): " + std::string(text, len);
}

inline void check(Error *error, int rc, const char *call, const char *file, int line)
{
  if (rc != MPI_SUCCESS) error->one(file, line, "LBFS: {}", failure(rc, call));
}

} // namespace lbfs_mpi
} // namespace LAMMPS_NS

#define LBFS_MPI(fn, ...) LAMMPS_NS::lbfs_mpi::check(error, fn(__VA_ARGS__), #fn, __FILE__, __LINE__)
