// `platoon run` through the real binary: bad inputs exit 2 with a message naming the field and
// what is allowed, and write nothing; good ones print the defaults or write JSON + CSV.

#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli/platoon_process.h"
#include "io/csv_table.h"
#include "io/experiment_json.h"
#include "io/json_text.h"
#include "io/result_json.h"
#include "support/temp_dir.h"

using namespace platoon;
namespace fs = std::filesystem;

namespace {

using TempDir = platoon::test::TempDir;

using platoon::test::run_platoon;
using platoon::test::slurp;

struct BadInput {
  const char* args;  //!< after "platoon run"; cfg.json / pmf.json in the folder hold `file`
  const char* file;  //!< content of cfg.json (and pmf.json), or nullptr
  std::vector<std::string> words;  //!< all must appear in stderr
};

}  // namespace

TEST_CASE("platoon run: bad inputs exit 2, name the field and the allowed range, write nothing",
          "[cli]") {
  const std::vector<BadInput> cases = {
      {"--followers 0", nullptr, {"followers = 0", "1..100000"}},
      {"--r 0", nullptr, {"r = 0", "1..followers"}},
      {"--r 11", nullptr, {"r = 11", "1..10"}},
      {"--r 3 --followers 2", nullptr, {"r = 3", "1..2"}},
      {"--tau 0", nullptr, {"tau = 0", "> 0", "--tau"}},
      {"--tau=-1", nullptr, {"tau = -1", "> 0"}},
      {"--tau0 0", nullptr, {"tau0 = 0", "> 0"}},
      {"--h 0", nullptr, {"h = 0", "> 0"}},
      {"--h 0.2", nullptr, {"h = 0.2", "tau/5"}},
      {"--T 0", nullptr, {"T = 0", "> 0"}},
      {"--T 50.005", nullptr, {"T", "whole number"}},
      {"--T 1e12", nullptr, {"T", "at most"}},
      {"--v0=-1", nullptr, {"v0 = -1", ">= 0"}},
      {"--d=-1", nullptr, {"d = -1", ">= 0"}},
      {"--hw=-0.5", nullptr, {"hw = -0.5", ">= 0"}},
      {"--D0 0", nullptr, {"D0 = 0", "> 0"}},
      {"--D0 5,-1", nullptr, {"D0[1] = -1", "> 0"}},
      {"--D0 5,0", nullptr, {"D0[1] = 0", "> 0"}},
      {"--samples 0", nullptr, {"samples", "1..2^40"}},
      {"--samples 1e20", nullptr, {"samples", "1..2^40"}},
      {"--samples 2.5", nullptr, {"samples", "1..2^40"}},
      {"--seed=-1", nullptr, {"seed", "0..2^64-1"}},
      {"--threads=-1", nullptr, {"threads", "0..4096"}},
      {"--coordination foo", nullptr, {"coordination", "none | cacc"}},
      {"--integrator rk4", nullptr, {"integrator", "paper | exact"}},
      {"--kv nan", nullptr, {"kv"}},
      {"--pmf-sigma 0", nullptr, {"pmf.sigma = 0", "> 0"}},
      {"--pmf-count 0", nullptr, {"--pmf-count = 0", "1..100000"}},
      {"--pmf-lower 8 --pmf-upper 6", nullptr, {"pmf.upper = 6", ">= pmf.lower"}},
      {"--pmf-values 5,6 --pmf-probabilities 0.5,0.4",
       nullptr,
       {"pmf.probabilities", "sum to 1 within 1e-9"}},
      {"--pmf-values 5,6,7 --pmf-probabilities 0.5,0.5",
       nullptr,
       {"pmf.probabilities", "same length"}},
      {"--pmf-values 5,6 --pmf-probabilities=1.5,-0.5",
       nullptr,
       {"pmf.probabilities[1] = -0.5", ">= 0"}},
      {"--pmf-shape table --pmf-sigma 1",
       nullptr,
       {"--pmf-sigma", "not used by pmf shape \"table\""}},
      {"--pmf-shape gauss", nullptr, {"pmf-shape", "normal | uniform"}},
      {"--tua 1", nullptr, {"--tua"}},
      {"--config cfg.json", "{\"r\": 2,, }", {"cfg.json:1:9", "malformed JSON"}},
      {"--config cfg.json",
       "{\n  \"r\": 2,\n  \"tua\": 0.5\n}",
       {"cfg.json:3", "unknown key \"tua\"", "did you mean \"tau\""}},
      {"--config cfg.json", "{\"tau\": \"0.5\"}", {"cfg.json", "tau", "expected a number"}},
      {"--config cfg.json", "{\"followers\": 2.5}", {"followers", "whole number"}},
      {"--config cfg.json", "{\n  \"d\": -3\n}", {"cfg.json:2", "d = -3", ">= 0"}},
      {"--config cfg.json", "{\"D0\": []}", {"D0", "at least one"}},
      {"--config cfg.json",
       "{\"pmf\": {\"shape\": \"table\", \"values\": [5], \"probabilities\": [0.9]}}",
       {"pmf.probabilities", "sum to 1"}},
      {"--config cfg.json",
       "{\"options\": {\"integrator\": \"euler\"}}",
       {"options.integrator", "\"paper\" | \"exact\""}},
      {"--config cfg.json --tau 0", "{\"r\": 2}", {"command line (--tau)", "tau = 0", "> 0"}},
      {"--config - < cfg.json", "{\"samples\": -5}", {"<stdin>", "samples = -5", "1..2^40"}},
      {"--config missing.json", nullptr, {"missing.json", "cannot open"}},
      {"--pmf cfg.json", "{\n\"sigma\": -1\n}", {"cfg.json:2", "pmf.sigma = -1", "> 0"}},
      {"--pmf cfg.json",
       "{\"shape\": \"table\", \"sigma\": 1}",
       {"pmf.sigma", "not used by pmf shape"}},
  };
  REQUIRE(cases.size() >= 30);
  for (const auto& c : cases) {
    TempDir dir;
    fs::create_directory(dir.path / "out");
    if (c.file) std::ofstream(dir.path / "cfg.json") << c.file;
    INFO("platoon run " << c.args);
    std::string out, err;
    const int rc = run_platoon(dir.path, std::string("run ") + c.args + " --out out/res", out, err);
    INFO("stderr: " << err);
    CHECK(rc == 2);
    for (const auto& w : c.words) CHECK_THAT(err, Catch::Contains(w));
    CHECK(fs::is_empty(dir.path / "out"));
    for (const auto& e : fs::directory_iterator(dir.path))
      CHECK((e.path().filename() == "out" || e.path().filename() == "cfg.json"));
    CHECK(out.empty());
  }
}

TEST_CASE("platoon run: an output folder that cannot be written is exit 2 before any work",
          "[cli]") {
  TempDir dir;
  std::string out, err;
  CHECK(run_platoon(dir.path, "run --samples 10 --out no/such/folder/res", out, err) == 2);
  CHECK_THAT(err, Catch::Contains("output folder no/such/folder"));
  CHECK(out.empty());
  std::ofstream(dir.path / "plainfile") << "x";
  CHECK(run_platoon(dir.path, "run --samples 10 --out plainfile/res", out, err) == 2);
  CHECK_THAT(err, Catch::Contains("not a folder"));
  if (geteuid() != 0) {
    fs::create_directory(dir.path / "ro");
    fs::permissions(dir.path / "ro", fs::perms::owner_read | fs::perms::owner_exec);
    CHECK(run_platoon(dir.path, "run --samples 10 --out ro/res", out, err) == 2);
    CHECK_THAT(err, Catch::Contains("not writable"));
    fs::permissions(dir.path / "ro", fs::perms::owner_all);
    CHECK(fs::is_empty(dir.path / "ro"));
  }
}

TEST_CASE("platoon run --dump-default prints the defaults as JSON that parses back", "[cli]") {
  TempDir dir;
  std::string out, err;
  REQUIRE(run_platoon(dir.path, "run --dump-default", out, err) == 0);
  const Experiment e = parse_experiment_text(out, "dump");
  CHECK(canonical_experiment_text(e) == canonical_experiment_text(Experiment{}));
  // With flags, it prints the experiment they describe, which reads back as a config.
  REQUIRE(run_platoon(dir.path, "run --r 2 --d 4 --D0 5.25 --pmf-sigma 1 --dump-default", out,
                      err) == 0);
  std::ofstream(dir.path / "cfg.json") << out;
  std::string out2;
  REQUIRE(run_platoon(dir.path, "run --config cfg.json --dump-default", out2, err) == 0);
  CHECK(out2 == out);
  const Experiment f = parse_experiment_text(out, "dump");
  CHECK(f.scenario.r == 2);
  CHECK(f.scenario.d_m == 4);
  CHECK(f.D0_mps2 == std::vector<double>{5.25});
  CHECK(f.scenario.decel.sigma_mps2 == 1);
}

TEST_CASE("platoon run with a tiny sample count prints a table and writes JSON + CSV", "[cli]") {
  TempDir dir;
  fs::create_directory(dir.path / "res");
  std::string out, err;
  const int rc = run_platoon(
      dir.path,
      "run --followers 3 --r 2 --samples 20 --D0 5.25,7.25 --T 20 --threads 2 --out res/tiny", out,
      err);
  INFO("stderr: " << err);
  REQUIRE(rc == 0);
  CHECK_THAT(out, Catch::Contains("D0") && Catch::Contains("5.25") && Catch::Contains("7.25") &&
                      Catch::Contains("S|collision"));
  const auto doc = parse_json_text(slurp(dir.path / "res" / "tiny.json"), "tiny.json");
  const RunResult r = result_from_json(doc, "tiny.json");
  CHECK(r.experiment.samples == 20);
  CHECK(r.experiment.scenario.followers == 3);
  REQUIRE(r.tallies.size() == 2);
  CHECK(r.tallies[0].samples == 20);
  CHECK(doc.at("provenance").at("threads") == 2);
  CHECK(doc.at("semantics") == "paper");
  CHECK(doc.contains("string_stable_region"));
  const std::string csv = slurp(dir.path / "res" / "tiny.csv");
  std::stringstream ss(csv);
  std::string header, line;
  std::getline(ss, header);
  std::string expected;
  for (const auto& c : experiment_table_columns(3)) expected += (expected.empty() ? "" : ",") + c;
  CHECK(header == expected);
  int rows = 0;
  while (std::getline(ss, line)) ++rows;
  CHECK(rows == 2);
  // Only the two results are left in the folder: no temporaries.
  int files = 0;
  for (auto it = fs::directory_iterator(dir.path / "res"); it != fs::directory_iterator(); ++it)
    ++files;
  CHECK(files == 2);
  // The same run again gives the same numbers (the files are replaced atomically).
  std::string out2;
  REQUIRE(
      run_platoon(
          dir.path,
          "run --followers 3 --r 2 --samples 20 --D0 5.25,7.25 --T 20 --threads 1 --out res/tiny",
          out2, err) == 0);
  CHECK(out2 == out);
  CHECK(
      result_from_json(parse_json_text(slurp(dir.path / "res" / "tiny.json"), "t"), "t").tallies ==
      r.tallies);
}

TEST_CASE("platoon bench runs and prints the ratios", "[cli]") {
  TempDir dir;
  std::string out, err;
  REQUIRE(run_platoon(dir.path, "bench --samples 64 --reference-samples 2 --repeats 1", out, err) ==
          0);
  CHECK_THAT(out, Catch::Contains("dbl/ref") && Catch::Contains("sgl/ref") &&
                      Catch::Contains("full 1T") && Catch::Contains("ISA"));
  CHECK(run_platoon(dir.path, "bench --repeats 0", out, err) == 2);
  CHECK_THAT(err, Catch::Contains("repeats"));
}

TEST_CASE("platoon bench --informed prints every mode and the noise floor for r = 1..3", "[cli]") {
  TempDir dir;
  std::string out, err;
  REQUIRE(run_platoon(dir.path, "bench --informed --samples 16 --reference-samples 1 --repeats 1",
                      out, err) == 0);
  for (const char* r : {" 1  ", " 2  ", " 3  "})
    for (const char* mode : {"ideal (fast path)", "loss+latency+noise", "floor: philox draws only",
                             "floor: noise draws only"}) {
      INFO("r row '" << r << "' mode " << mode);
      CHECK_THAT(out, Catch::Contains(std::string("\n") + r + mode));
    }
  CHECK_THAT(out, Catch::Contains("of ideal"));
}

TEST_CASE("platoon bench --brakes prints every braking mode against the ideal for r = 1..3",
          "[cli][braking]") {
  TempDir dir;
  std::string out, err;
  REQUIRE(run_platoon(dir.path, "bench --brakes --samples 16 --reference-samples 1 --repeats 1",
                      out, err) == 0);
  for (const char* r : {" 1  ", " 2  ", " 3  "})
    for (const char* mode : {"ideal (fast path)", "ideal, full horizon", "leader jerk 10",
                             "dead time 0.2 s", "AEB 1.5 s", "trucks share 0.3", "all four"}) {
      INFO("r row '" << r << "' mode " << mode);
      CHECK_THAT(out, Catch::Contains(std::string("\n") + r + mode));
    }
  CHECK_THAT(out, Catch::Contains("turn the early exit off"));
  // One table at a time.
  CHECK(run_platoon(dir.path, "bench --brakes --informed --samples 16", out, err) == 2);
  CHECK_THAT(err, Catch::Contains("--informed and --brakes"));
}

TEST_CASE("platoon run --arithmetic is --precision spelled otherwise: the same run and files",
          "[cli]") {
  TempDir dir;
  std::string out_a, out_p, err;
  const std::string args = "run --followers 3 --samples 600 --D0 7.25,9.25 --T 20 --out ";
  REQUIRE(run_platoon(dir.path, args + "a --arithmetic single", out_a, err) == 0);
  REQUIRE(run_platoon(dir.path, args + "p --precision single", out_p, err) == 0);
  CHECK(out_a == out_p);
  CHECK(slurp(dir.path / "a.csv") == slurp(dir.path / "p.csv"));
  const auto doc = parse_json_text(slurp(dir.path / "a.json"), "a.json");
  CHECK(doc.at("experiment").at("precision") == "single");
  CHECK_FALSE(doc.at("experiment").contains("arithmetic"));
  std::string help;
  REQUIRE(run_platoon(dir.path, "run --list-fields", help, err) == 0);
  CHECK_THAT(help,
             Catch::Contains("--arithmetic") && Catch::Contains("another spelling of precision"));
}
