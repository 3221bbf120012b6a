// Paired contrasts and precision targets through the real binary: a contrast that selects no job
// (or two) and precision flags out of place exit 2 naming the field or flag, with nothing written;
// `platoon run --halfwidth` stops each D0 at the same n whatever --threads; a sweep with contrasts
// writes contrasts.csv, echoes them in summary.json and draws their figure.

#include <stdlib.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli/platoon_process.h"
#include "support/temp_dir.h"

namespace fs = std::filesystem;
using nlohmann::json;
using platoon::test::run_platoon;
using platoon::test::slurp;

namespace {

json small_sweep() {
  return json::parse(R"({"name": "pairs",
    "base": {"coordination": "cacc", "followers": 4, "T": 6, "h": 0.02, "d": 2},
    "axes": [{"field": "r", "values": [1, 2]}, {"field": "D0", "values": [6.25, 9.25]}],
    "contrasts": [{"name": "r2_vs_r1", "a": {"r": 2}, "b": {"r": 1},
                   "margin": {"p_collision": 0.1}}],
    "samples": 600, "seed": 3})");
}

void write(const fs::path& p, const json& j) {
  std::ofstream(p) << j.dump(1);
}

}  // namespace

TEST_CASE("sweep: a contrast that selects no job or several exits 2 naming it, writing nothing",
          "[cli][contrast]") {
  platoon::test::TempDir dir("answers-bad");
  std::string out, err;
  json none = small_sweep();
  none["contrasts"][0]["a"] = {{"r", 3}};
  write(dir.path / "pairs.json", none);
  CHECK(run_platoon(dir.path, "sweep pairs.json --results res", out, err) == 2);
  CHECK_THAT(err, Catch::Contains("contrasts[0].a"));
  CHECK_THAT(err, Catch::Contains("r2_vs_r1"));
  CHECK_THAT(err, Catch::Contains("matches none"));
  CHECK(!fs::exists(dir.path / "res"));
  json two = small_sweep();
  two["contrasts"][0]["b"] = {{"d", 2}};
  write(dir.path / "pairs.json", two);
  CHECK(run_platoon(dir.path, "sweep pairs.json --results res", out, err) == 2);
  CHECK_THAT(err, Catch::Contains("contrasts[0].b"));
  CHECK_THAT(err, Catch::Contains("matches 2 jobs"));
  CHECK(!fs::exists(dir.path / "res"));
}

TEST_CASE("sweep: contrasts.csv, the summary's echo and the contrast figure", "[cli][contrast]") {
  platoon::test::TempDir dir("answers-good");
  write(dir.path / "pairs.json", small_sweep());
  // The sweep file lies outside the repository: the figure scripts are found through this.
  ::setenv("PLATOON_SOURCE_DIR", PLATOON_SOURCE_DIR, 1);
  std::string out, err;
  REQUIRE(run_platoon(dir.path, "sweep pairs.json --results res", out, err) == 0);
  const fs::path s = dir.path / "res" / "pairs";
  const std::string csv = slurp(s / "contrasts.csv");
  CHECK(csv.rfind("contrast,a_label,b_label,a_job_id,b_job_id,D0,n,n11,n10,n01,n00,mcnemar_p,p_a",
                  0) == 0);
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 3);  // header + 2 D0
  const json summary = json::parse(slurp(s / "summary.json"));
  CHECK(summary.at("contrasts").at(0).at("name") == "r2_vs_r1");
  CHECK(summary.at("contrasts").at(0).at("a_job").at("label") == "r=2");
  if (fs::exists("/usr/bin/python3") &&
      std::system("/usr/bin/python3 -c 'import matplotlib' 2>/dev/null") == 0)
    CHECK(fs::exists(s / "figures" / "contrast_r2_vs_r1.png"));
  // Contrasts read the cache only: a second run computes nothing and writes the same rows.
  REQUIRE(run_platoon(dir.path, "sweep pairs.json --results res --no-figures", out, err) == 0);
  CHECK_THAT(err, Catch::Contains("nothing to compute"));
  CHECK(slurp(s / "contrasts.csv") == csv);
}

TEST_CASE("run --halfwidth: flags out of place exit 2 naming the flag", "[cli][precision]") {
  platoon::test::TempDir dir("answers-flags");
  std::string out, err;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"run --max-samples 1000", "--max-samples"},
      {"run --precision-metric severity", "--precision-metric"},
      {"run --halfwidth 0.01 --precision-metric speed", "--precision-metric"},
      {"run --halfwidth 0.6", "--halfwidth"},
      {"run --halfwidth 0", "--halfwidth"},
      {"run --halfwidth x", "--halfwidth"},
      {"run --halfwidth 0.01 --samples 100", "--samples"},
      {"run --halfwidth 0.01 --max-samples 0", "--max-samples"},
      {"run --halfwidth 0.01 --target-confidence 1", "--target-confidence"},
  };
  for (const auto& [args, flag] : cases) {
    INFO(args);
    CHECK(run_platoon(dir.path, args + " --out o", out, err) == 2);
    CHECK_THAT(err, Catch::Contains(flag));
    CHECK(!fs::exists(dir.path / "o.json"));
  }
}

TEST_CASE("run --halfwidth: the n each D0 stops at does not depend on --threads",
          "[cli][precision]") {
  platoon::test::TempDir dir("answers-run");
  std::string out1, out2, err;
  const std::string args =
      "run --coordination cacc --followers 4 --T 6 --h 0.02 --d 2 --D0 4.75,6.25,9.25 "
      "--halfwidth 0.03 --max-samples 20000";
  REQUIRE(run_platoon(dir.path, args + " --threads 1 --out a", out1, err) == 0);
  REQUIRE(run_platoon(dir.path, args + " --threads 2 --out b", out2, err) == 0);
  CHECK(slurp(dir.path / "a.csv") == slurp(dir.path / "b.csv"));
  CHECK_THAT(out1, Catch::Contains("# D0 = 4.75: n = "));
  // The header does not give the cap as if it were n.
  CHECK_THAT(out1, Catch::Contains("n = chosen per D0 (at most 20000"));
  CHECK_THAT(out1, !Catch::Contains("n = 20000,"));
  const json doc = json::parse(slurp(dir.path / "a.json"));
  for (const auto& p : doc.at("precision").at("points")) {
    CHECK(p.at("cs_halfwidth").get<double>() <= 0.03);
    CHECK(p.at("stopped_by") == "halfwidth");
    CHECK(p.at("n_used").get<std::int64_t>() % 500 == 0);
  }
}
