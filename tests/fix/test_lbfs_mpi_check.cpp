// plugin/lbfs_mpi_check.h: a failing MPI call is reported by name with MPI's own text. A real
// failure is provoked on a communicator with MPI_ERRORS_RETURN (LAMMPS's default handler would
// abort first); error->one itself, which ends the process, is LAMMPS's and not exercised here.
#include "lbfs_mpi_check.h"

#include <gtest/gtest.h>
#include <mpi.h>

TEST(LbfsMpiCheck, FailureNamesTheCallAndMpisReason)
{
  MPI_Comm comm;
  MPI_Comm_dup(MPI_COMM_SELF, &comm);
  MPI_Comm_set_errhandler(comm, MPI_ERRORS_RETURN);
  double v = 1.0;
  const int rc = MPI_Allreduce(MPI_IN_PLACE, &v, -1, MPI_DOUBLE, MPI_SUM, comm);    // bad count
  ASSERT_NE(rc, MPI_SUCCESS);
  char text[MPI_MAX_ERROR_STRING];
  int len = 0;
  MPI_Error_string(rc, text, &len);
  const std::string msg = LAMMPS_NS::lbfs_mpi::failure(rc, "MPI_Allreduce");
  EXPECT_EQ(msg.rfind("MPI_Allreduce failed (MPI error " + std::to_string(rc) + "): ", 0), 0u) << msg;
  EXPECT_NE(msg.find(std::string(text, len)), std::string::npos) << msg;
  EXPECT_GT(len, 0);
  MPI_Comm_free(&comm);
}
