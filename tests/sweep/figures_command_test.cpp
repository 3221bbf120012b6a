// The sweep's "figures" through the real binary: a line figure and a map drawn by
// scripts/plot_figures.py beside the built-in ones, and a bad figure refused with exit 2 before
// anything is written.

#include <catch2/catch.hpp>
#include <cstdlib>

#include "sweep_test_util.h"

using namespace sweep_test;

namespace {

//! 8 jobs (kv x kp x r) of 3 followers over 2 D0 values, 20 samples each: a second's work.
const char* kFigureSweep = R"({
  "name": "figs", "base": {"coordination": "cacc", "followers": 3, "T": 10},
  "axes": [{"field": "kv", "values": [0.5, 0.92]}, {"field": "kp", "values": [0.02, 0.03]},
           {"field": "r", "values": [1, 2]}, {"field": "D0", "values": [6.25, 8.25]}],
  "outputs": ["metrics_vs_D0"],
  "figures": [
    {"name": "P_by_kv", "x": "D0", "y": ["p_collision", "severity_given_collision"],
     "color": "kv", "facet": "r", "where": {"kp": 0.03}},
    {"name": "gain_map", "kind": "map", "x": "kv", "y": "kp", "z": "p_collision", "facet": "r",
     "where": {"D0": 8.25}, "regions": "string_stability"}],
  "samples": 20, "seed": 3})";

bool have_matplotlib() {
  return std::system("/usr/bin/python3 -c 'import matplotlib, numpy' >/dev/null 2>&1") == 0;
}

}  // namespace

TEST_CASE("a sweep's figures: a line figure and a map are drawn beside the built-in figures",
          "[sweep][figures]") {
  if (!have_matplotlib()) {
    WARN("/usr/bin/python3 has no matplotlib: the figures are not drawn, nothing to check");
    return;
  }
  TempDir dir("figs");
  const fs::path sweep = dir.path() / "figs.json";
  write_file(sweep, kFigureSweep);
  const fs::path results = dir.path() / "results";
  const fs::path log = dir.path() / "log.txt";
  ::setenv("PLATOON_SOURCE_DIR", PLATOON_SOURCE_DIR, 1);
  const int rc = run_platoon({"sweep", sweep.string(), "--results", results.string()}, log);
  INFO(read_file(log));
  REQUIRE(rc == 0);
  const fs::path out = results / "figs";
  for (const char* f : {"table.csv", "table.columns.json", "table.provenance.json"})
    CHECK(fs::exists(out / f));
  // 8 jobs: the distributions take two pages of six.
  for (const char* stem : {"P_by_kv", "gain_map", "metrics_P", "metrics_N", "metrics_S",
                           "metrics_S_given_collision", "distributions_1", "distributions_2"})
    for (const char* ext : {".png", ".svg"}) {
      INFO(stem << ext);
      CHECK(fs::exists(out / "figures" / (std::string(stem) + ext)));
      if (fs::exists(out / "figures" / (std::string(stem) + ext)))
        CHECK(fs::file_size(out / "figures" / (std::string(stem) + ext)) > 1000);
    }
  CHECK_FALSE(fs::exists(out / "figures" / "distributions_3.png"));
  CHECK_THAT(read_file(out / "figures" / "gain_map.svg"), Catch::Contains("kv"));
}

TEST_CASE("a bad figure exits 2 naming figures[i] and writes nothing", "[sweep][figures]") {
  TempDir dir("badfig");
  const fs::path sweep = dir.path() / "figs.json";
  std::string text = kFigureSweep;
  text.replace(text.find(R"("x": "kv", "y": "kp")"), 20, R"("x": "kv", "y": "kpp")");
  write_file(sweep, text);
  const fs::path log = dir.path() / "log.txt";
  CHECK(run_platoon({"sweep", sweep.string(), "--results", (dir.path() / "r").string()}, log) == 2);
  CHECK_THAT(read_file(log), Catch::Contains("figs.json") && Catch::Contains("figures[1].y") &&
                                 Catch::Contains("did you mean \"kp\""));
  CHECK_FALSE(fs::exists(dir.path() / "r"));
  // A map over a field that varies in its cells (r, neither facet nor fixed) is not a grid.
  text = kFigureSweep;
  text.replace(text.find(R"(, "facet": "r",
     "where": {"D0": 8.25})"),
               std::string(R"(, "facet": "r",
     "where": {"D0": 8.25})")
                   .size(),
               R"(, "where": {"D0": 8.25})");
  write_file(sweep, text);
  CHECK(run_platoon({"sweep", sweep.string(), "--results", (dir.path() / "r").string()}, log) == 2);
  CHECK_THAT(read_file(log), Catch::Contains("figures[1]") && Catch::Contains("r varies"));
  CHECK_FALSE(fs::exists(dir.path() / "r"));
}
