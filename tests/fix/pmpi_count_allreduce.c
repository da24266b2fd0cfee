/* PMPI wrapper for tests/fix/run_count_allreduce.py: counts this rank's MPI_Allreduce calls and
   prints the count at MPI_Finalize. Loaded with LD_PRELOAD; the program itself is unchanged. */
#include <mpi.h>
#include <stdio.h>

static long long n_allreduce = 0;

int MPI_Allreduce(const void *send, void *recv, int count, MPI_Datatype type, MPI_Op op, MPI_Comm comm)
{
  ++n_allreduce;
  return PMPI_Allreduce(send, recv, count, type, op, comm);
}

int MPI_Finalize(void)
{
  int me = 0;
  PMPI_Comm_rank(MPI_COMM_WORLD, &me);
  fprintf(stderr, "PMPI_COUNT rank %d MPI_Allreduce %lld\n", me, n_allreduce);
  return PMPI_Finalize();
}
