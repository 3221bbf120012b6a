// `platoon run` with a threshold target and with a design search: the search's answer and
// bracket equal those of a full grid of separate threshold runs (each at the probe confidence
// the search states), on the same seed; the result files hold every probe.

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/platoon_process.h"
#include "support/temp_dir.h"

using nlohmann::json;
using platoon::test::run_platoon;
namespace fs = std::filesystem;

namespace {

const char* kBase = "run --coordination cacc --r 2 --followers 4 --T 6 --h 0.02 --seed 3";

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("run --search: the answer and bracket of a full grid of threshold runs",
          "[cli][search]") {
  platoon::test::TempDir dir("search");
  const std::vector<double> grid = {1, 2, 3, 4, 5, 6, 7, 8};
  std::string out, err;
  REQUIRE(run_platoon(dir.path,
                      std::string(kBase) +
                          " --D0 5.75 --at-most 0.05 --search d --search-values 1,2,3,4,5,6,7,8 "
                          "--out s",
                      out, err) == 0);
  const json s = json::parse(slurp(dir.path / "s.json")).at("search");
  CHECK(s.at("max_probes") == 4);  // 1 + ceil(log2 8)
  const double probe_confidence = s.at("probe_confidence");
  CHECK(probe_confidence == Approx(1 - 0.05 / 4));
  const json& point = s.at("points").at(0);
  CHECK(point.at("probes").size() <= 4u);
  // The full grid, each value on its own with the probe's confidence.
  std::vector<bool> met;
  for (const double d : grid) {
    REQUIRE(run_platoon(dir.path,
                        std::string(kBase) + " --D0 5.75 --at-most 0.05 --target-confidence " +
                            std::to_string(probe_confidence) + " --d " + std::to_string(d) +
                            " --out g",
                        out, err) == 0);
    met.push_back(
        json::parse(slurp(dir.path / "g.json")).at("threshold").at("points").at(0).at("met"));
  }
  std::size_t first = grid.size();
  for (std::size_t i = 0; i < grid.size(); ++i)
    if (met[i]) {
      first = i;
      break;
    }
  INFO(out);
  REQUIRE(first < grid.size());
  for (std::size_t i = first; i < grid.size(); ++i) REQUIRE(met[i]);  // monotone in this case
  CHECK(point.at("answer") == grid[first]);
  CHECK(point.at("first_passing") == grid[first]);
  if (first > 0) CHECK(point.at("last_failing") == grid[first - 1]);
  // Every probe agrees with the grid run at its value.
  for (const json& p : point.at("probes")) {
    const double v = p.at("value");
    const std::size_t i = static_cast<std::size_t>(v) - 1;
    CHECK(p.at("met") == met[i]);
  }
  CHECK(slurp(dir.path / "s.csv").rfind("D0,probe,d,verdict,met,n,cs_lo,cs_hi,answer", 0) == 0);
  // The search's figure, where matplotlib is there to draw it.
  if (std::system("/usr/bin/python3 -c 'import matplotlib' 2>/dev/null") == 0) {
    const std::string plot = std::string("/usr/bin/python3 ") + PLATOON_SOURCE_DIR +
                             "/scripts/plot_search.py " + (dir.path / "s").string() +
                             " --formats png";
    CHECK(std::system(plot.c_str()) == 0);
    CHECK(fs::file_size(dir.path / "s_search.png") > 1000);
  }
}

TEST_CASE("run's threshold and search flags are refused when they cannot go together",
          "[cli][search]") {
  platoon::test::TempDir dir("search-bad");
  std::string out, err;
  CHECK(run_platoon(dir.path, std::string(kBase) + " --search d --search-values 1,2", out, err) ==
        2);
  CHECK(err.find("--at-most or --at-least") != std::string::npos);
  CHECK(run_platoon(dir.path, std::string(kBase) + " --at-most 0.05 --search d --search-values 2,1",
                    out, err) == 2);
  CHECK(err.find("increasing") != std::string::npos);
  CHECK(run_platoon(dir.path,
                    std::string(kBase) + " --at-most 0.05 --search nope --search-values 1", out,
                    err) == 2);
  CHECK(run_platoon(dir.path, std::string(kBase) + " --at-most 0.05 --halfwidth 0.01", out, err) ==
        2);
  CHECK(run_platoon(dir.path, std::string(kBase) + " --at-most 0.05 --samples 100", out, err) == 2);
  CHECK(run_platoon(dir.path, std::string(kBase) + " --search-want largest", out, err) == 2);
}
