// The real `platoon sweep` binary: dry run, figures on the smoke sweep, a sweep stopped by a real
// signal mid-run then resumed, ending with the same table as an uninterrupted run, and n raised
// or a D0 added computing only the new blocks, byte for byte the table of a fresh run.

#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <cstdlib>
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

//! 6 jobs x 2 D0 values x 3 blocks (1500 samples).
constexpr std::size_t kSlowBlocks = 36;

std::string fmt_reused(std::size_t kept) {
  return ": " + std::to_string(kept) + " reused, 0 to extend, " +
         std::to_string(kSlowBlocks - kept) + " to compute";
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

bool wait_for_block_file(const fs::path& results, pid_t pid, double timeout_s) {
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < timeout_s) {
    if (!block_files(results).empty()) return true;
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
  REQUIRE(wait_for_block_file(cut, pid, 120));
  const auto t_kill = std::chrono::steady_clock::now();
  ::kill(pid, sig);
  const int status = wait_for(pid);
  const double stop_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_kill).count();
  INFO(read_file(log));
  CHECK(status == expected_status);
  CHECK(stop_s < 5.0);
  const std::size_t kept = block_files(cut).size();
  CHECK(kept >= 1);
  CHECK(kept < kSlowBlocks);
  CHECK_FALSE(fs::exists(cut / "slow" / "table.csv"));
  // Every kept block is whole and valid: the resumed run reuses all of them.
  fs::remove(log);
  REQUIRE(run_platoon({"sweep", sweep.string(), "--results", cut.string(), "--no-figures"}, log) ==
          0);
  CHECK_THAT(read_file(log), Catch::Contains(fmt_reused(kept)));
  CHECK(job_files(cut / "slow" / "jobs").size() == 6);
  CHECK(block_files(cut).size() == kSlowBlocks);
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

TEST_CASE("SIGKILL mid-sweep loses at most the blocks in flight", "[sweep][signal]") {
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
  // n and the seed say their real ranges.
  write_file(sweep, R"({"name": "bad", "base": {}, "samples": 16.5})");
  CHECK(run_platoon({"sweep", sweep.string(), "--results", (dir.path() / "r").string()}, log) == 2);
  CHECK_THAT(read_file(log), Catch::Contains("samples = 16.5 is not a whole number: expected an "
                                             "integer in 1..2^40"));
  write_file(sweep, R"({"name": "bad", "base": {}, "seed": 18446744073709551616})");
  CHECK(run_platoon({"sweep", sweep.string(), "--results", (dir.path() / "r").string()}, log) == 2);
  CHECK_THAT(read_file(log), Catch::Contains("0..2^64-1"));
  CHECK_FALSE(fs::exists(dir.path() / "r"));
  // A malformed reference for the Table I comparison fails before any block is computed.
  fs::create_directories(dir.path() / "ref");
  write_file(dir.path() / "ref" / "paper_table1.json", "{\"D0\": [4.75,");
  write_file(sweep, R"({"name": "bad", "base": {"coordination": "none", "T": 5},
                       "outputs": ["table1_comparison"], "samples": 10})");
  ::setenv("PLATOON_REFERENCE_DIR", (dir.path() / "ref").c_str(), 1);
  const int rc =
      run_platoon({"sweep", sweep.string(), "--results", (dir.path() / "r").string()}, log);
  ::unsetenv("PLATOON_REFERENCE_DIR");
  CHECK(rc == 2);
  CHECK_THAT(read_file(log), Catch::Contains("paper_table1.json"));
  CHECK_FALSE(fs::exists(dir.path() / "r"));
  // A bad stability sweep neither: its folder is made only once the file is read and checked.
  write_file(sweep, R"({"name": "bad", "kind": "stability", "r": [1], "ka": 0.2, "hw": 0.86,
                       "tau0": 0.5, "pointt": {"kv": 0.92, "kp": 0.03}})");
  CHECK(run_platoon({"sweep", sweep.string(), "--results", (dir.path() / "r").string()}, log) == 2);
  CHECK_THAT(read_file(log), Catch::Contains("pointt"));
  CHECK_FALSE(fs::exists(dir.path() / "r"));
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

namespace {

//! A cheap sweep of 2 jobs; n and the D0 list as given.
std::string growing_sweep(std::int64_t samples, const std::string& D0) {
  return R"({"name": "grow", "base": {"coordination": "cacc", "followers": 3, "T": 5, "h": 0.02,
             "d": 2}, "axes": [{"field": "r", "values": [1, 2]}, {"field": "D0", "values": [)" +
         D0 + R"(]}], "samples": )" + std::to_string(samples) + R"(, "seed": 3})";
}

//! Runs the sweep text (written to grow.json in `dir`) into `results`; the log's text.
std::string sweep_into(const fs::path& dir, const std::string& text, const fs::path& results) {
  write_file(dir / "grow.json", text);
  const fs::path log = dir / "grow.log";
  fs::remove(log);
  const int rc = run_platoon(
      {"sweep", (dir / "grow.json").string(), "--results", results.string(), "--no-figures"}, log);
  INFO(read_file(log));
  REQUIRE(rc == 0);
  return read_file(log);
}

}  // namespace

TEST_CASE("raising n from 2000 to 9600 computes only the new blocks, byte for byte a fresh run",
          "[sweep][command][blocks]") {
  TempDir dir("grow");
  const fs::path results = dir.path() / "results";
  std::string log = sweep_into(dir.path(), growing_sweep(2000, "6.25, 9.25"), results);
  CHECK_THAT(log, Catch::Contains(": 0 reused, 0 to extend, 16 to compute (8000 samples)"));
  // 9600 = 19 blocks of 500 and one of 100, per job and D0: 4 reused, 16 new.
  log = sweep_into(dir.path(), growing_sweep(9600, "6.25, 9.25"), results);
  CHECK_THAT(log, Catch::Contains(": 16 reused, 0 to extend, 64 to compute (30400 samples)"));
  CHECK_THAT(log, Catch::Contains("64 block(s) computed, 0 extended, 16 reused"));
  const fs::path fresh = dir.path() / "fresh";
  sweep_into(dir.path(), growing_sweep(9600, "6.25, 9.25"), fresh);
  CHECK(read_file(results / "grow" / "table.csv") == read_file(fresh / "grow" / "table.csv"));
  // 9600 -> 9700: only the last block of each (job, D0) grows, from 100 to 200 samples.
  log = sweep_into(dir.path(), growing_sweep(9700, "6.25, 9.25"), results);
  CHECK_THAT(log, Catch::Contains(": 76 reused, 4 to extend, 0 to compute (400 samples)"));
  sweep_into(dir.path(), growing_sweep(9700, "6.25, 9.25"), fresh / "again");
  CHECK(read_file(results / "grow" / "table.csv") ==
        read_file(fresh / "again" / "grow" / "table.csv"));
  // A D0 more: only it is computed.
  log = sweep_into(dir.path(), growing_sweep(9700, "6.25, 7.75, 9.25"), results);
  CHECK_THAT(log, Catch::Contains(": 80 reused, 0 to extend, 40 to compute (19400 samples)"));
  sweep_into(dir.path(), growing_sweep(9700, "6.25, 7.75, 9.25"), fresh / "third");
  CHECK(read_file(results / "grow" / "table.csv") ==
        read_file(fresh / "third" / "grow" / "table.csv"));
  // The job ids did not change, and jobs/ holds the two jobs.
  CHECK(job_files(results / "grow" / "jobs").size() == 2);
}

TEST_CASE("a sweep read from standard input runs once and is read once", "[sweep][command]") {
  TempDir dir("stdin");
  write_file(dir.path() / "in.json", growing_sweep(300, "6.25"));
  const fs::path log = dir.path() / "log.txt";
  REQUIRE(run_platoon({"sweep", "-", "--results", (dir.path() / "r").string(), "--no-figures"}, log,
                      dir.path() / "in.json") == 0);
  CHECK(fs::exists(dir.path() / "r" / "grow" / "table.csv"));
  write_file(dir.path() / "bad.json", "{\"name\": \"x\", \"base\": {\"tauu\": 1}}");
  CHECK(run_platoon({"sweep", "-", "--results", (dir.path() / "r2").string()}, log,
                    dir.path() / "bad.json") == 2);
  CHECK_THAT(read_file(log), Catch::Contains("(standard input)"));
  CHECK_FALSE(fs::exists(dir.path() / "r2"));
}

TEST_CASE("two sweep files with one name cannot overwrite each other's table", "[sweep][command]") {
  TempDir dir("owner");
  const fs::path results = dir.path() / "results";
  fs::create_directories(dir.path() / "a");
  fs::create_directories(dir.path() / "b");
  write_file(dir.path() / "a" / "grow.json", growing_sweep(300, "6.25"));
  write_file(dir.path() / "b" / "grow.json", growing_sweep(300, "9.25"));
  const fs::path log = dir.path() / "log.txt";
  REQUIRE(run_platoon({"sweep", (dir.path() / "a" / "grow.json").string(), "--results",
                       results.string(), "--no-figures"},
                      log) == 0);
  const std::string table = read_file(results / "grow" / "table.csv");
  fs::remove(log);
  CHECK(run_platoon({"sweep", (dir.path() / "b" / "grow.json").string(), "--results",
                     results.string(), "--no-figures"},
                    log) == 2);
  CHECK_THAT(read_file(log), Catch::Contains("a/grow.json"));
  CHECK_THAT(read_file(log), Catch::Contains("b/grow.json"));
  CHECK(read_file(results / "grow" / "table.csv") == table);
  CHECK(block_files(results).size() == 2);  // nothing of b's computed
  REQUIRE(run_platoon({"sweep", (dir.path() / "b" / "grow.json").string(), "--results",
                       results.string(), "--no-figures", "--force"},
                      log) == 0);
  CHECK(read_file(results / "grow" / "table.csv") != table);
}

TEST_CASE("jobs/ follows the plan: a changed value leaves no stale job file", "[sweep][command]") {
  TempDir dir("stale");
  const fs::path results = dir.path() / "results";
  sweep_into(dir.path(), growing_sweep(300, "6.25"), results);
  const auto before = job_files(results / "grow" / "jobs");
  REQUIRE(before.size() == 2);
  std::string changed = growing_sweep(300, "6.25");
  changed.replace(changed.find("[1, 2]"), 6, "[1, 3]");
  sweep_into(dir.path(), changed, results);
  const auto after = job_files(results / "grow" / "jobs");
  REQUIRE(after.size() == 2);
  std::size_t kept = 0;
  for (const auto& f : after) kept += std::count(before.begin(), before.end(), f);
  CHECK(kept == 1);  // r = 1 stays, r = 2 went, r = 3 came
}
