#pragma once
//! Where a result came from: the build (tool version, git commit, compiler, schema and model
//! versions) and the run (seed, threads, kernel ISA, times, host). Every result file starts with
//! it.

#include <chrono>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

namespace platoon {

//! One run's facts, filled by start_run / finish_run.
struct RunInfo {
  std::uint64_t seed = 0;
  int threads = 0;  //!< threads actually used (0 if unknown)
  std::string isa;  //!< kernel_isa() of the run
  std::chrono::system_clock::time_point started{}, finished{};
  double wall_s = 0;  //!< wall-clock seconds from start to finish (steady clock)
  std::string host;

  std::chrono::steady_clock::time_point steady_start_{};  //!< for wall_s
};

//! A RunInfo stamped now, with the host name and the kernel's ISA; threads = 0 asks for all cores.
RunInfo start_run(std::uint64_t seed, int threads);
//! Stamps the end time and the wall-clock seconds.
void finish_run(RunInfo& info);

//! A time as UTC ISO 8601 with seconds, e.g. "2024-05-01T12:34:56Z".
std::string iso8601_utc(std::chrono::system_clock::time_point t);
//! This machine's host name ("unknown" if it has none).
std::string host_name();

//! {"schema_version", "model_version", "tool_version", "git_commit", "compiler", "kernel_isa",
//!  "date" (the finish time), "started", "finished", "wall_s", "seed", "threads", "host"}.
nlohmann::json provenance_to_json(const RunInfo& info);

}  // namespace platoon
