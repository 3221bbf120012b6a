#pragma once
//! Whether this process was started by an MPI launcher (mpirun, mpiexec, srun), read from the
//! environment the launchers set, before and without initialising MPI: a plain `platoon sweep`
//! never touches MPI, and a build without MPI can still say that it was launched under one.

#include <optional>

namespace platoon {

struct MpiLaunch {
  bool launched = false;    //!< a launcher's variables are present
  std::optional<int> rank;  //!< this process's rank, when the launcher says
  std::optional<int> size;  //!< the number of processes, when the launcher says
  //! More than one process (or a launcher that does not say how many: only MPI can tell).
  bool distributed() const { return launched && (!size || *size > 1); }
};

//! Reads OMPI_COMM_WORLD_{RANK,SIZE} (Open MPI), PMI_{RANK,SIZE} (MPICH, Intel MPI, Slurm PMI-2)
//! and PMIX_RANK (PMIx, e.g. `srun --mpi=pmix`, with SLURM_NTASKS as the size).
MpiLaunch detect_mpi_launch();

//! True for ranks other than 0 of a distributed launch: such a process should print nothing of
//! its own (a dry run, a stability sweep) and leave the results to rank 0.
bool is_secondary_mpi_rank();

}  // namespace platoon
