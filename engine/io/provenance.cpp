#include "io/provenance.h"

#include <unistd.h>

#include <ctime>

#include "core/parallel.h"
#include "core/version.h"
#include "kernel/simulate.h"

namespace platoon {

RunInfo start_run(std::uint64_t seed, int threads) {
  RunInfo r;
  r.seed = seed;
  r.threads = threads > 0 ? threads : hardware_threads();
  r.isa = kernel_isa();
  r.host = host_name();
  r.started = std::chrono::system_clock::now();
  r.steady_start_ = std::chrono::steady_clock::now();
  return r;
}

void finish_run(RunInfo& info) {
  info.finished = std::chrono::system_clock::now();
  info.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - info.steady_start_).count();
}

std::string iso8601_utc(std::chrono::system_clock::time_point t) {
  const std::time_t tt = std::chrono::system_clock::to_time_t(t);
  std::tm tm{};
  gmtime_r(&tt, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string host_name() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0 || buf[0] == '\0') return "unknown";
  return buf;
}

nlohmann::json provenance_to_json(const RunInfo& info) {
  return {{"schema_version", kSchemaVersion},
          {"model_version", kModelVersion},
          {"tool_version", tool_version()},
          {"git_commit", git_commit()},
          {"compiler", compiler_id()},
          {"kernel_isa", info.isa},
          {"date", iso8601_utc(info.finished)},
          {"started", iso8601_utc(info.started)},
          {"finished", iso8601_utc(info.finished)},
          {"wall_s", info.wall_s},
          {"seed", info.seed},
          {"threads", info.threads},
          {"host", info.host}};
}

}  // namespace platoon
