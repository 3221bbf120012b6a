#include "sweep/mpi/mpi_launch.h"

#include <cstdlib>
#include <string>

namespace platoon {

namespace {

std::optional<int> env_int(const char* name) {
  const char* v = std::getenv(name);
  if (!v || !*v) return std::nullopt;
  char* end = nullptr;
  const long x = std::strtol(v, &end, 10);
  if (*end != '\0' || x < 0 || x > (1L << 30)) return std::nullopt;
  return static_cast<int>(x);
}

}  // namespace

MpiLaunch detect_mpi_launch() {
  MpiLaunch m;
  const struct {
    const char *rank, *size;
  } known[] = {{"OMPI_COMM_WORLD_RANK", "OMPI_COMM_WORLD_SIZE"},
               {"PMI_RANK", "PMI_SIZE"},
               {"PMIX_RANK", "SLURM_NTASKS"}};
  for (const auto& k : known) {
    const auto rank = env_int(k.rank);
    if (!rank) continue;
    m.launched = true;
    m.rank = rank;
    m.size = env_int(k.size);
    break;
  }
  return m;
}

bool is_secondary_mpi_rank() {
  const MpiLaunch m = detect_mpi_launch();
  return m.distributed() && m.rank && *m.rank != 0;
}

}  // namespace platoon
