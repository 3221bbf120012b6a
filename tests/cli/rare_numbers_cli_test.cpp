// Rare events from the command line (issues 34 and 36): exact enumeration as a sampling method,
// P printed in scientific notation below 1e-3, pilot platoons in the cost lines, the numerical
// domains of the targets and proposals (each reproducer a clear error naming its field, or a
// right answer), searches under importance sampling that fall back to crude sampling, an
// indifference zone, and a signal during a cross-entropy pilot answered at once.

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "cli/platoon_process.h"
#include "support/temp_dir.h"

using nlohmann::json;
using platoon::test::run_platoon;
using platoon::test::slurp;
namespace fs = std::filesystem;

namespace {

//! The first result's metrics of a run --out PREFIX.
json metrics_of(const fs::path& dir, const std::string& prefix) {
  return json::parse(slurp(dir / (prefix + ".json"))).at("results").at(0).at("metrics");
}

}  // namespace

TEST_CASE("run --sampling exact: every combination, exact P, se 0, the interval named",
          "[cli][exact]") {
  platoon::test::TempDir dir("exact");
  std::string out, err;
  REQUIRE(run_platoon(dir.path,
                      "run --followers 4 --T 20 --pmf-sigma 0.4 --d 6 --D0 7.25 --sampling exact "
                      "--out ex",
                      out, err) == 0);
  CHECK_THAT(out, Catch::Contains("P [exact enumeration]"));
  CHECK_THAT(out, Catch::Contains("n = 14641"));
  CHECK_THAT(out, Catch::Contains("e-04 (exact)"));  // P ~ 8.06e-4, in scientific notation
  const json m = metrics_of(dir.path, "ex");
  CHECK(m.at("samples") == 14641);
  CHECK(m.at("interval") == "exact");
  CHECK(m.at("p_collision").at("se") == 0.0);
  CHECK(m.at("p_collision").at("lo") == m.at("p_collision").at("mean"));
  CHECK(m.at("p_collision").at("hi") == m.at("p_collision").at("mean"));
  CHECK(m.at("p_collision").at("mean").get<double>() == Approx(8.059219099654e-4).epsilon(1e-9));
  for (const json& l : m.at("importance").at("link_p")) CHECK(l.at("se") == 0.0);
  // The CSV carries the same point, its interval degenerate.
  const std::string csv = slurp(dir.path / "ex.csv");
  CHECK_THAT(csv, Catch::Contains("exact"));
  // The seed draws nothing: another seed gives the same bits.
  std::string again;
  REQUIRE(run_platoon(dir.path,
                      "run --followers 4 --T 20 --pmf-sigma 0.4 --d 6 --D0 7.25 --sampling exact "
                      "--seed 99 --out ex2",
                      again, err) == 0);
  CHECK(metrics_of(dir.path, "ex2").at("p_collision") == m.at("p_collision"));
}

TEST_CASE("run --sampling exact refuses what it cannot enumerate, naming the field",
          "[cli][exact]") {
  platoon::test::TempDir dir("exact_refused");
  std::string out, err;
  const auto refused = [&](const std::string& extra, const std::string& field) {
    INFO(extra);
    CHECK(run_platoon(dir.path, "run --followers 4 --sampling exact --D0 7.25 " + extra, out,
                      err) == 2);
    CHECK_THAT(err, Catch::Contains(field));
  };
  refused("--loss bernoulli --loss-p 0.1", "comms.loss");
  refused("--gap-noise 0.1", "sensors.gap_noise");
  refused("--connected penetration --penetration 0.5", "vehicles.penetration");
  refused("--tau-range 0.4,0.6", "vehicles.tau");
  refused("--at-most 0.1", "sampling.method");
  refused("--halfwidth 0.01", "sampling.method");
  CHECK(run_platoon(dir.path, "run --followers 7 --r 1 --sampling exact --D0 7.25", out, err) == 2);
  CHECK_THAT(err, Catch::Contains("sampling.method"));
  CHECK_THAT(err, Catch::Contains("1.949e+07"));  // the count of platoons it would take
}

TEST_CASE("a P below 1e-3 is printed in scientific notation with its relative se", "[cli][rare]") {
  platoon::test::TempDir dir("sci");
  std::string out, err;
  // Importance sampling of a P ~ 8e-4, and crude sampling of the same.
  REQUIRE(run_platoon(dir.path,
                      "run --followers 3 --r 1 --d 6 --T 6 --pmf-sigma 0.4 --D0 7.25 --sampling "
                      "importance --proposal tilt --tilt 3 --alpha 0.2 --samples 4000",
                      out, err) == 0);
  CHECK_THAT(out, Catch::Contains("e-04 ["));
  CHECK_THAT(out, Catch::Contains("rel. se"));
  CHECK_THAT(out, !Catch::Contains("0.0000 [0.0000"));
  REQUIRE(run_platoon(dir.path,
                      "run --followers 3 --r 1 --d 12 --T 6 --pmf-sigma 0.4 --D0 7.25 --samples "
                      "2000",
                      out, err) == 0);
  CHECK_THAT(out, Catch::Contains("0.0000e+00 [0.000e+00, "));  // crude, no collision: P = 0
  CHECK_THAT(out, Catch::Contains("rel. se -"));
  CHECK_THAT(out, !Catch::Contains("0.0000 [0.0000"));
  // From 1e-3 up the fixed-point form stays.
  REQUIRE(run_platoon(dir.path, "run --followers 3 --D0 9.75 --samples 500", out, err) == 0);
  CHECK_THAT(out, !Catch::Contains("rel. se"));
}

TEST_CASE("pilot platoons are counted in the cost lines", "[cli][rare]") {
  platoon::test::TempDir dir("pilot_cost");
  std::string out, err;
  REQUIRE(run_platoon(dir.path,
                      "run --followers 3 --r 1 --d 6 --T 6 --pmf-sigma 0.4 --D0 7.25 --sampling "
                      "importance --pilot-samples 200 --pilot-rounds 3 --at-most 0.5 "
                      "--max-samples 1000 --out t",
                      out, err) == 0);
  CHECK_THAT(err, Catch::Contains("cross-entropy pilot platoons"));
  const json doc = json::parse(slurp(dir.path / "t.json"));
  CHECK(doc.at("threshold").at("pilot_platoons").get<std::int64_t>() > 0);
  CHECK(doc.at("threshold").at("pilot_platoons").get<std::int64_t>() % 200 == 0);
  REQUIRE(run_platoon(dir.path,
                      "run --followers 3 --r 1 --d 6 --T 6 --pmf-sigma 0.4 --D0 7.25 --sampling "
                      "importance --pilot-samples 200 --pilot-rounds 3 --samples 1000",
                      out, err) == 0);
  CHECK_THAT(out, Catch::Contains("cross-entropy pilot platoons"));
}

TEST_CASE("issue 36's numerical reproducers: clear errors or right answers", "[cli][robust]") {
  platoon::test::TempDir dir("domains");
  std::string out, err;
  // A half-width below what the sequence resolves: refused with the bound named.
  CHECK(run_platoon(dir.path,
                    "run --followers 4 --T 5 --h 0.02 --D0 7.25 --halfwidth 1e-12 "
                    "--max-samples 100000",
                    out, err) == 2);
  CHECK_THAT(err, Catch::Contains("--halfwidth"));
  CHECK_THAT(err, Catch::Contains("4.9e-08"));
  CHECK(run_platoon(dir.path, "run --followers 4 --T 5 --D0 7.25 --halfwidth 1e-200", out, err) ==
        2);
  CHECK_THAT(err, Catch::Contains("--halfwidth"));
  // The same rule in a sweep file, naming precision.halfwidth.
  std::ofstream(dir.path / "tiny.json")
      << R"({"name": "tiny", "base": {"followers": 3, "T": 5, "D0": 7.25},
            "precision": {"halfwidth": 1e-12, "max_samples": 1000}})";
  CHECK(run_platoon(dir.path, "sweep tiny.json --dry-run", out, err) == 2);
  CHECK_THAT(err, Catch::Contains("precision.halfwidth"));
  // Table rows whose sum overflows, and subnormal rows: the pmf they describe.
  const std::string base =
      "run --followers 4 --T 20 --pmf-sigma 1.2 --D0 7.25 --samples 4000 --sampling importance "
      "--proposal table --out ";
  std::string ones, huge, tiny;
  for (int j = 0; j < 11; ++j) {
    ones += std::string(j ? "," : "") + "1";
    huge += std::string(j ? "," : "") + "1e308";
    tiny += std::string(j ? "," : "") + "1e-320";
  }
  REQUIRE(run_platoon(dir.path, base + "ones --proposal-table " + ones, out, err) == 0);
  REQUIRE(run_platoon(dir.path, base + "huge --proposal-table " + huge, out, err) == 0);
  REQUIRE(run_platoon(dir.path, base + "tiny --proposal-table " + tiny, out, err) == 0);
  const double p1 = metrics_of(dir.path, "ones").at("p_collision").at("mean").get<double>();
  for (const char* prefix : {"huge", "tiny"}) {
    const json m = metrics_of(dir.path, prefix);
    INFO(prefix);
    CHECK(m.at("p_collision").at("mean").get<double>() == Approx(p1).epsilon(1e-9));
    CHECK(m.at("p_collision").at("hi").get<double>() <= 1.0);
    CHECK(m.at("expected_collisions").at("mean").get<double>() <= 4.0);
  }
  // A tilt whose exp overflows: a finite proposal, a run that ends.
  REQUIRE(run_platoon(dir.path,
                      "run --followers 4 --T 20 --D0 7.25 --samples 2000 --sampling importance "
                      "--proposal tilt --tilt 1e6 --out tilt",
                      out, err) == 0);
  const double pt = metrics_of(dir.path, "tilt").at("p_collision").at("mean").get<double>();
  CHECK(pt >= 0);
  CHECK(pt <= 1);
  // A proposal whose weights could leave the sums' range is refused before any work.
  CHECK(run_platoon(dir.path,
                    "run --followers 60 --r 1 --T 5 --D0 7.25 --sampling importance --proposal "
                    "tilt --tilt 20 --alpha 0.1",
                    out, err) == 2);
  CHECK_THAT(err, Catch::Contains("sampling.tilt"));
}

TEST_CASE("a search under importance sampling where the event is impossible falls back to crude",
          "[cli][search][importance]") {
  // Issue 36: every probe waited for 30 effective events, so at d = 20, where no collision
  // happens, the search said "none in the grid"; crude sampling answers d = 16 here.
  platoon::test::TempDir dir("fallback");
  std::string out, err;
  REQUIRE(run_platoon(dir.path,
                      "run --followers 4 --D0 7.25 --sampling importance --proposal tilt --tilt 2 "
                      "--search d --search-values 2,4,6,8,10,12,16,20 --at-most 0.05 "
                      "--max-samples 20000 --out s",
                      out, err) == 0);
  CHECK_THAT(out, Catch::Contains("(crude fall-back)"));
  CHECK_THAT(out, !Catch::Contains("none in the grid"));
  const json point = json::parse(slurp(dir.path / "s.json")).at("search").at("points").at(0);
  CHECK(point.at("answer") == 16.0);
  CHECK(point.at("probes").at(0).at("stopped_by") == "no event");
  CHECK(point.at("probes").at(1).at("crude_fallback") == true);
  CHECK(point.at("p_first_passing").get<double>() < 0.05);
  CHECK(point.at("p_last_failing").get<double>() > 0.05);
}

TEST_CASE("a search with an indifference zone answers within it and says so", "[cli][search]") {
  platoon::test::TempDir dir("zone");
  std::string out, err;
  // P(d) at D0 = 7.25: a grid value where P is within 0.01 of p0 = 0.1 stops in the zone.
  REQUIRE(run_platoon(dir.path,
                      "run --followers 4 --D0 7.25 --search d --search-values 2,4,6,8,10,12 "
                      "--at-most 0.1 --zone 0.04 --max-samples 100000 --out z",
                      out, err) == 0);
  const json search = json::parse(slurp(dir.path / "z.json")).at("search");
  CHECK(search.at("threshold").at("zone") == 0.04);
  bool zone_seen = false;
  for (const json& p : search.at("points").at(0).at("probes"))
    if (p.at("verdict") == "within_zone") {
      zone_seen = true;
      CHECK(p.at("cs").at(0).get<double>() >= 0.06);
      CHECK(p.at("cs").at(1).get<double>() <= 0.14);
      CHECK(p.at("stopped_by") == "zone");
    }
  if (search.at("points").at(0).at("result") == "within the zone") {
    CHECK(zone_seen);
    CHECK_THAT(out, Catch::Contains("within the zone at d ="));
  }
  CHECK(run_platoon(dir.path, "run --followers 4 --D0 7.25 --at-most 0.1 --zone 0.2", out, err) ==
        2);
  CHECK_THAT(err, Catch::Contains("zone"));
  CHECK(run_platoon(dir.path, "run --followers 4 --D0 7.25 --zone 0.01", out, err) == 2);
  CHECK_THAT(err, Catch::Contains("--zone"));
}

TEST_CASE("SIGINT during a cross-entropy pilot on a long horizon is answered at once",
          "[cli][interrupt][importance]") {
  // Issue 36: the pilot simulates its platoons on the scalar reference, which saw no signal until
  // the platoon in flight ended (tens of seconds on a long horizon). Here one pilot platoon takes
  // seconds (h = 1e-6, 10 followers: 50 million steps, about 7 s): the run must stop well within
  // that.
  platoon::test::TempDir dir("pilot_signal");
  const std::string err_path = (dir.path / "stderr.txt").string();
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    const int null = open("/dev/null", O_WRONLY);
    const int errf = open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    dup2(null, STDOUT_FILENO);
    dup2(errf, STDERR_FILENO);
    execl(PLATOON_BINARY, "platoon", "run", "--followers", "10", "--h", "0.000001", "--D0", "7.25",
          "--sampling", "importance", "--pilot-samples", "20", "--threads", "1", "--samples",
          "1000", static_cast<char*>(nullptr));
    _exit(127);
  }
  const auto start = std::chrono::steady_clock::now();
  while (!platoon::test::catches_sigint(pid) &&
         std::chrono::steady_clock::now() - start < std::chrono::seconds(20))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // inside the first platoon
  REQUIRE(kill(pid, SIGINT) == 0);
  const auto sent = std::chrono::steady_clock::now();
  int status = 0;
  pid_t done = 0;
  while ((done = waitpid(pid, &status, WNOHANG)) == 0 &&
         std::chrono::steady_clock::now() - sent < std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
  if (done == 0) {
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
    FAIL("platoon run did not stop on SIGINT during its pilot");
  }
  INFO("stopped " << waited << " s after SIGINT");
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 130);
  CHECK(waited < 2.0);  // the requirement is 1 s; a loaded machine gets a margin
}

TEST_CASE("a sweep of exact enumerations writes exact rows like any result", "[cli][exact]") {
  platoon::test::TempDir dir("exact_sweep");
  std::ofstream(dir.path / "exact.json")
      << R"({"name": "exact", "base": {"followers": 3, "T": 20, "D0": [7.25, 9.75],
            "pmf": {"shape": "normal", "lower": 4.75, "upper": 9.75, "count": 11,
                    "mean": 7.25, "sigma": 0.4},
            "sampling": {"method": "exact"}},
            "axes": [{"field": "d", "values": [4, 6]}]})";
  std::string out, err;
  REQUIRE(run_platoon(dir.path, "sweep exact.json --results res --no-figures", out, err) == 0);
  const std::string table = slurp(dir.path / "res" / "exact" / "table.csv");
  // One row per job and D0, each over the 1331 combinations, its se 0.
  std::istringstream in(table);
  std::string header, row;
  std::getline(in, header);
  std::vector<std::string> cols;
  for (std::size_t a = 0, b; a <= header.size(); a = b + 1) {
    b = header.find(',', a);
    if (b == std::string::npos) b = header.size();
    cols.push_back(header.substr(a, b - a));
  }
  const auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(cols.begin(), cols.end(), name) - cols.begin());
  };
  REQUIRE(col("p_collision_se") < cols.size());
  REQUIRE(col("samples") < cols.size());
  int rows = 0;
  while (std::getline(in, row)) {
    std::vector<std::string> cells;
    for (std::size_t a = 0, b; a <= row.size(); a = b + 1) {
      b = row.find(',', a);
      if (b == std::string::npos) b = row.size();
      cells.push_back(row.substr(a, b - a));
    }
    CHECK(cells.at(col("samples")) == "1331");
    CHECK(cells.at(col("p_collision_se")) == "0");
    CHECK(cells.at(col("p_collision_lo")) == cells.at(col("p_collision")));
    CHECK(cells.at(col("p_collision_hi")) == cells.at(col("p_collision")));
    ++rows;
  }
  CHECK(rows == 4);
  // A rerun computes nothing and writes the same table; a target is refused.
  REQUIRE(run_platoon(dir.path, "sweep exact.json --results res --no-figures", out, err) == 0);
  CHECK(slurp(dir.path / "res" / "exact" / "table.csv") == table);
  std::ofstream(dir.path / "target.json")
      << R"({"name": "target", "base": {"followers": 3, "sampling": {"method": "exact"}},
            "threshold": {"at_most": 0.1}})";
  CHECK(run_platoon(dir.path, "sweep target.json --results res --dry-run", out, err) == 2);
  CHECK_THAT(err, Catch::Contains("sampling.method exact"));
}

TEST_CASE("a search sweep under importance sampling falls back to crude and reads its zone",
          "[cli][search][importance]") {
  platoon::test::TempDir dir("fallback_sweep");
  std::ofstream(dir.path / "find.json") << R"({"name": "find", "base": {"followers": 4, "D0": 7.25,
            "sampling": {"method": "importance", "proposal": "tilt", "tilt": 2}},
            "search": {"field": "d", "values": [2, 4, 6, 8, 10, 12, 16, 20],
                       "threshold": {"at_most": 0.05, "max_samples": 20000}}})";
  std::string out, err;
  REQUIRE(run_platoon(dir.path, "sweep find.json --results res --no-figures", out, err) == 0);
  const json doc = json::parse(slurp(dir.path / "res" / "find" / "search.json"));
  const json& c = doc.at("searches").at(0).at("cases").at(0);
  CHECK(c.at("result") == "answer");
  CHECK(c.at("answer") == 16.0);
  CHECK(c.at("probes").at(0).at("stopped_by") == "no event");
  CHECK(c.at("probes").at(1).at("crude_fallback") == true);
  CHECK(c.at("probes").at(1).at("job_id") != c.at("probes").at(0).at("job_id"));
  CHECK(c.at("p_first_passing").get<double>() < 0.05);
  CHECK_THAT(slurp(dir.path / "res" / "find" / "probes.csv"), Catch::Contains("no event"));
  CHECK_THAT(slurp(dir.path / "res" / "find" / "table.csv"), Catch::Contains("p_first_passing"));
  // The same search with a wide zone stops at the first probe within it, and says so.
  std::ofstream(dir.path / "zone.json") << R"({"name": "zone", "base": {"followers": 4, "D0": 7.25},
            "search": {"field": "d", "values": [2, 4, 6, 8, 10, 12, 16, 20],
                       "threshold": {"at_most": 0.1, "zone": 0.05, "max_samples": 20000}}})";
  REQUIRE(run_platoon(dir.path, "sweep zone.json --results res --no-figures", out, err) == 0);
  const json z = json::parse(slurp(dir.path / "res" / "zone" / "search.json"))
                     .at("searches")
                     .at(0)
                     .at("cases")
                     .at(0);
  const json& last = z.at("probes").back();
  if (z.at("result") == "within the zone") {
    CHECK(last.at("verdict") == "within_zone");
    CHECK(last.at("cs").at(0).get<double>() >= 0.05);
    CHECK(last.at("cs").at(1).get<double>() <= 0.15);
    CHECK(z.at("answer") == last.at("value"));
  } else {
    CHECK(z.at("result") == "answer");
  }
}
