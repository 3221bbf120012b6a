// The real `platoon sweep` binary: dry run, figures on the smoke sweep, and a sweep stopped by a
// real signal mid-run then resumed, ending with the same table as an uninterrupted run.

#include <catch2/catch.hpp>
#include <chrono>
#include <thread>

#include "sweep_test_util.h"

using namespace sweep_test;

namespace {

const std::string kSource = PLATOON_SOURCE_DIR;

//! Several jobs of a fraction of a second each, so a signal lands between or inside them.
const char* kSlowSweep = R"({
  "name": "slow", "description": "interrupt test",
  "base": {"coordination": "cacc", "followers": 10, "T": 30},
  "axes": [{"field": "r", "values": [1, 2, 3]}, {"field": "d", "values": [2, 4]},
           {"field": "D0", "values": [6.25, 8.25]}],
  "samples": 1500, "seed": 11})";

std::string fmt_reused(std::size_t kept) {
  return std::to_string(6 - kept) + " to run, " + std::to_string(kept) + " already done";
}

//! table.csv without provenance or time columns: it has none, so the whole text is compared.
std::string table_of(const fs::path& results) {
  return read_file(results / "slow" / "table.csv");
}

//! The table of the slow sweep run without interruption (computed once per test process).
const std::string& uninterrupted_table() {
  static TempDir dir("whole");
  static const std::string table = [] {
    const fs::path sweep = dir.path() / "slow.json";
    write_file(sweep, kSlowSweep);
    const fs::path results = dir.path() / "results";
    if (run_platoon({"sweep", sweep.string(), "--results", results.string(), "--no-figures"},
                    dir.path() / "log.txt") != 0)
      return std::string();
    return table_of(results);
  }();
  return table;
}

bool wait_for_job_file(const fs::path& jobs, pid_t pid, double timeout_s) {
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < timeout_s) {
    if (!job_files(jobs).empty()) return true;
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) return false;  // it ended before we could stop it
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

void interrupted_run_matches(int sig, int expected_status) {
  TempDir dir("signal");
  const fs::path sweep = dir.path() / "slow.json";
  write_file(sweep, kSlowSweep);
  const fs::path cut = dir.path() / "cut";
  const fs::path log = dir.path() / "log.txt";
  const std::string& expected = uninterrupted_table();
  REQUIRE(!expected.empty());

  const pid_t pid =
      spawn_platoon({"sweep", sweep.string(), "--results", cut.string(), "--no-figures"}, log);
  REQUIRE(pid > 0);
  REQUIRE(wait_for_job_file(cut / "slow" / "jobs", pid, 120));
  const auto t_kill = std::chrono::steady_clock::now();
  ::kill(pid, sig);
  const int status = wait_for(pid);
  const double stop_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_kill).count();
  INFO(read_file(log));
  CHECK(status == expected_status);
  CHECK(stop_s < 5.0);
  const std::size_t kept = job_files(cut / "slow" / "jobs").size();
  CHECK(kept >= 1);
  CHECK(kept < 6);
  if (sig != SIGKILL) CHECK_FALSE(fs::exists(cut / "slow" / "table.csv"));
  // Every kept file is a whole, valid result: the resumed run reuses all of them.
  REQUIRE(run_platoon({"sweep", sweep.string(), "--results", cut.string(), "--no-figures"}, log) ==
          0);
  CHECK_THAT(read_file(log), Catch::Contains(fmt_reused(kept)));
  CHECK(job_files(cut / "slow" / "jobs").size() == 6);
  CHECK(table_of(cut) == expected);
}

}  // namespace

TEST_CASE(
    "SIGINT mid-sweep exits 130 with finished jobs kept and the resumed sweep gives the same table",
    "[sweep][signal]") {
  interrupted_run_matches(SIGINT, 130);
}

TEST_CASE("SIGTERM mid-sweep exits 143 with finished jobs kept", "[sweep][signal]") {
  interrupted_run_matches(SIGTERM, 143);
}

TEST_CASE("SIGKILL mid-sweep loses at most the job in flight", "[sweep][signal]") {
  interrupted_run_matches(SIGKILL, 128 + SIGKILL);
}

TEST_CASE("dry-run of the command lists jobs and writes nothing", "[sweep][command]") {
  TempDir dir("dry");
  const fs::path log = dir.path() / "log.txt";
  REQUIRE(run_platoon({"sweep", kSource + "/sweeps/paper_fig5-13.json", "--dry-run", "--results",
                       (dir.path() / "r").string()},
                      log) == 0);
  const std::string out = read_file(log);
  CHECK_THAT(out, Catch::Contains("9 job(s)"));
  CHECK_THAT(out, Catch::Contains("d=4 r=2"));
  CHECK_FALSE(fs::exists(dir.path() / "r"));
}

TEST_CASE("a bad sweep file exits 2 and writes nothing", "[sweep][command]") {
  TempDir dir("bad");
  const fs::path sweep = dir.path() / "bad.json";
  write_file(sweep, R"({"name": "bad", "base": {}, "axes": [{"field": "tauu", "values": [1]}]})");
  const fs::path log = dir.path() / "log.txt";
  CHECK(run_platoon({"sweep", sweep.string(), "--results", (dir.path() / "r").string()}, log) == 2);
  CHECK_THAT(read_file(log), Catch::Contains("bad.json"));
  CHECK_THAT(read_file(log), Catch::Contains("did you mean \"tau\""));
  CHECK_FALSE(fs::exists(dir.path() / "r"));
  CHECK(run_platoon({"sweep", sweep.string(), "--threads", "0"}, log) == 2);
  CHECK(run_platoon({"sweep", sweep.string(), "--shard", "3/3"}, log) == 2);
}

TEST_CASE("the smoke sweep writes its table, summary and figures and a rerun computes nothing",
          "[sweep][figures]") {
  TempDir dir("smoke");
  const fs::path results = dir.path() / "results";
  const fs::path log = dir.path() / "log.txt";
  REQUIRE(run_platoon({"sweep", kSource + "/sweeps/smoke.json", "--results", results.string()},
                      log) == 0);
  INFO(read_file(log));
  const fs::path out = results / "smoke";
  CHECK(fs::exists(out / "table.csv"));
  CHECK(fs::exists(out / "summary.json"));
  for (const char* stem :
       {"fig05_P_d2", "fig06_N_d2", "fig07_S_d2", "fig08_P_d4", "fig09_N_d4", "fig10_S_d4",
        "fig11_P_d6", "fig12_N_d6", "fig13_S_d6", "fig14_P_benefit", "fig15_N_benefit", "metrics_P",
        "metrics_N", "metrics_S"})
    for (const char* ext : {".png", ".svg"}) {
      INFO(stem << ext);
      CHECK(fs::file_size(out / "figures" / (std::string(stem) + ext)) > 1000);
    }
  // The script alone, as `make figures` runs it.
  fs::remove_all(out / "figures");
  const std::string cmd =
      "/usr/bin/python3 " + kSource + "/scripts/plot_figures.py " + out.string() + " 2>/dev/null";
  CHECK(std::system(cmd.c_str()) == 0);
  CHECK(fs::exists(out / "figures" / "fig14_P_benefit.png"));

  fs::remove(log);
  REQUIRE(run_platoon({"sweep", kSource + "/sweeps/smoke.json", "--results", results.string(),
                       "--no-figures"},
                      log) == 0);
  CHECK_THAT(read_file(log), Catch::Contains("nothing to compute"));
}
