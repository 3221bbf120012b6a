// Lists on `platoon run`'s numeric flags (issue 35): a row per combination and D0, each row the
// row of the run with those values alone; bad items named by their flag; lists where one
// experiment is wanted refused.

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/platoon_process.h"
#include "support/temp_dir.h"

using platoon::test::run_platoon;
using platoon::test::slurp;

namespace {

using TempDir = platoon::test::TempDir;

//! The CSV's rows without the header, keyed by their first cells (through `key_cells`).
std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

//! The cell of `column` in each data row.
std::vector<std::string> column(const std::string& csv, const std::string& name) {
  const auto rows = lines(csv);
  std::vector<std::string> header;
  std::istringstream h(rows.at(0));
  for (std::string c; std::getline(h, c, ',');) header.push_back(c);
  const auto at = std::find(header.begin(), header.end(), name) - header.begin();
  std::vector<std::string> out;
  for (std::size_t k = 1; k < rows.size(); ++k) {
    std::istringstream r(rows[k]);
    std::string c;
    for (long j = 0; j <= at; ++j) std::getline(r, c, ',');
    out.push_back(c);
  }
  return out;
}

const char* kSmall = "--T 10 --D0 7.25,8.25 --samples 200 --seed 3";

}  // namespace

TEST_CASE("run: lists on numeric flags run every combination", "[cli][lists]") {
  TempDir dir("lists");
  std::string out, err;
  REQUIRE(run_platoon(dir.path, std::string("run ") + kSmall + " --d 3,5 --followers 2,3 --out all",
                      out, err) == 0);
  const std::string all = slurp(dir.path / "all.csv");
  CHECK(lines(all).size() == 1 + 2 * 2 * 2);
  CHECK(column(all, "d") == std::vector<std::string>{"3", "3", "3", "3", "5", "5", "5", "5"});
  CHECK(column(all, "followers") ==
        std::vector<std::string>{"2", "2", "3", "3", "2", "2", "3", "3"});
  CHECK_THAT(
      out, Catch::Contains("# d = 3, followers = 2") && Catch::Contains("# d = 5, followers = 3"));
  const auto doc = nlohmann::json::parse(slurp(dir.path / "all.json"));
  CHECK(doc.at("lists") == nlohmann::json::array({"d", "followers"}));
  CHECK(doc.at("runs").size() == 4);
  // Each combination's rows are those of the run with its values alone.
  REQUIRE(run_platoon(dir.path, std::string("run ") + kSmall + " --d 5 --followers 2 --out one",
                      out, err) == 0);
  const std::string one = slurp(dir.path / "one.csv");
  for (const char* c : {"p_collision", "p_collision_lo", "expected_collisions", "severity"}) {
    const auto a = column(all, c), b = column(one, c);
    CHECK(std::vector<std::string>(a.begin() + 4, a.begin() + 6) == b);
  }
  // A target's number takes a list too.
  REQUIRE(run_platoon(dir.path,
                      "run --T 10 --followers 2 --D0 8.25 --at-most 0.3,0.6 --max-samples 1000 "
                      "--out th",
                      out, err) == 0);
  CHECK(lines(slurp(dir.path / "th.csv")).size() == 3);
}

TEST_CASE("run: a bad item or too many combinations or a list where one value is wanted",
          "[cli][lists]") {
  TempDir dir("lists-bad");
  std::string out, err;
  CHECK(run_platoon(dir.path, "run --d 3,-1 --samples 10", out, err) == 2);
  CHECK_THAT(err, Catch::Contains("d = -1") || Catch::Contains("--d"));
  CHECK(run_platoon(dir.path, "run --d 3,,4 --samples 10", out, err) == 2);
  CHECK_THAT(err, Catch::Contains("--d") && Catch::Contains("empty"));
  CHECK(run_platoon(dir.path, "run --followers 2,x --samples 10", out, err) == 2);
  CHECK_THAT(err, Catch::Contains("--followers = x"));
  CHECK(run_platoon(dir.path,
                    "run --d 1,2,3,4,5,6,7,8,9,10 --kv 1,2,3,4,5,6,7,8,9,10 --kp "
                    "1,2,3,4,5,6,7,8,9,10 --hw 1,2,3,4,5,6,7,8,9,10,11 --samples 10",
                    out, err) == 2);
  CHECK_THAT(err, Catch::Contains("10000 combinations"));
  CHECK(run_platoon(dir.path, "run --d 3,4 --dump-default", out, err) == 2);
  CHECK_THAT(err, Catch::Contains("--dump-default prints one experiment"));
  CHECK(run_platoon(dir.path, "run --followers 2,3 --at-most 0.1 --search d --search-values 1,2,4",
                    out, err) == 2);
  CHECK_THAT(err, Catch::Contains("--search"));
  CHECK_FALSE(std::filesystem::exists(dir.path / "all.csv"));
}
