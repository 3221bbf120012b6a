// Launcher detection reads only the environment, so a plain run never initialises MPI.
#include "sweep/mpi/mpi_launch.h"

#include <catch2/catch.hpp>
#include <cstdlib>

using namespace platoon;

namespace {

void clear_launcher_env() {
  for (const char* v : {"OMPI_COMM_WORLD_RANK", "OMPI_COMM_WORLD_SIZE", "PMI_RANK", "PMI_SIZE",
                        "PMIX_RANK", "SLURM_NTASKS"})
    ::unsetenv(v);
}

}  // namespace

TEST_CASE("detect_mpi_launch reads Open MPI, PMI and PMIx variables") {
  clear_launcher_env();
  CHECK_FALSE(detect_mpi_launch().launched);
  CHECK_FALSE(detect_mpi_launch().distributed());
  CHECK_FALSE(is_secondary_mpi_rank());

  ::setenv("OMPI_COMM_WORLD_RANK", "0", 1);
  ::setenv("OMPI_COMM_WORLD_SIZE", "1", 1);
  CHECK(detect_mpi_launch().launched);
  CHECK_FALSE(detect_mpi_launch().distributed());  // mpirun -np 1: a plain run
  ::setenv("OMPI_COMM_WORLD_RANK", "2", 1);
  ::setenv("OMPI_COMM_WORLD_SIZE", "3", 1);
  CHECK(detect_mpi_launch().distributed());
  CHECK(*detect_mpi_launch().rank == 2);
  CHECK(is_secondary_mpi_rank());
  clear_launcher_env();

  ::setenv("PMI_RANK", "0", 1);
  ::setenv("PMI_SIZE", "4", 1);
  CHECK(detect_mpi_launch().distributed());
  CHECK_FALSE(is_secondary_mpi_rank());
  clear_launcher_env();

  ::setenv("PMIX_RANK", "1", 1);  // srun --mpi=pmix without SLURM_NTASKS: only MPI knows the size
  CHECK(detect_mpi_launch().distributed());
  CHECK_FALSE(detect_mpi_launch().size.has_value());
  ::setenv("PMIX_RANK", "garbage", 1);
  CHECK_FALSE(detect_mpi_launch().launched);
  clear_launcher_env();
}
