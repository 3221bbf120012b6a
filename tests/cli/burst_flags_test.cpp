// The Gilbert-Elliott channel in seconds through the real binary: `run --mean-loss L --burst B`
// is the experiment of `--p-gb --p-bg` (the same numbers, the same JSON), a sweep over the beacon
// period with the burst in seconds has the job ids and table of its per-message spelling, and
// inputs that cannot be mapped exit 2 naming the flag or the sweep's key.
#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>

#include "cli/platoon_process.h"
#include "support/temp_dir.h"

namespace fs = std::filesystem;
using nlohmann::json;
using platoon::test::run_platoon;
using platoon::test::slurp;

namespace {

const std::string kRun =
    "run --coordination cacc --followers 4 --T 6 --h 0.02 --d 2 --D0 7.25,9.25 --samples 300 "
    "--seed 4 ";

json burst_sweep() {
  return json::parse(R"({"name": "bursts",
    "base": {"coordination": "cacc", "followers": 4, "T": 6, "h": 0.02, "d": 2,
             "comms": {"loss": "gilbert_elliott", "mean_loss": 0.2, "burst": 1}},
    "axes": [{"field": "comms.beacon", "values": [0.1, 0.2, 0.5]},
             {"field": "D0", "values": [7.25, 9.25]}],
    "samples": 300, "seed": 4})");
}

}  // namespace

TEST_CASE("run: --mean-loss --burst is the experiment of its p_gb, p_bg", "[cli][burst]") {
  platoon::test::TempDir dir("burst-run");
  std::string out1, out2, err;
  REQUIRE(run_platoon(dir.path, kRun + "--beacon 0.1 --mean-loss 0.2 --burst 1 --out a", out1,
                      err) == 0);
  REQUIRE(run_platoon(dir.path,
                      kRun + "--beacon 0.1 --loss gilbert_elliott --p-gb 0.025 --p-bg 0.1 --out b",
                      out2, err) == 0);
  CHECK(slurp(dir.path / "a.csv") == slurp(dir.path / "b.csv"));
  CHECK(out1 == out2);
  const json a = json::parse(slurp(dir.path / "a.json")),
             b = json::parse(slurp(dir.path / "b.json"));
  CHECK(a.at("experiment") == b.at("experiment"));
  CHECK(a.at("experiment").at("comms").at("p_gb") == 0.025);
  CHECK_FALSE(a.at("experiment").at("comms").contains("burst"));  // one canonical form
  // The channel loses messages: not the lossless result.
  REQUIRE(run_platoon(dir.path, kRun + "--beacon 0.1 --out c", out1, err) == 0);
  CHECK(slurp(dir.path / "a.csv") != slurp(dir.path / "c.csv"));
}

TEST_CASE("run: a channel in seconds that cannot be mapped exits 2 naming the flag",
          "[cli][burst]") {
  platoon::test::TempDir dir("burst-bad");
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
      {"--beacon 0.1 --mean-loss 0.2 --burst 0.05", {"--burst", "at least one message"}},
      {"--mean-loss 0.2 --burst 0.01", {"--burst", "at least one message"}},  // beacon 0: h
      {"--beacon 0.1 --mean-loss 1 --burst 1", {"--mean-loss", "[0, 1)"}},
      {"--beacon 0.1 --mean-loss=-0.2 --burst 1", {"--mean-loss", "[0, 1)"}},
      {"--beacon 0.1 --mean-loss 0.9 --burst 0.1", {"--mean-loss", "> 1"}},
      {"--beacon 0.1 --mean-loss 0.2", {"--mean-loss", "without comms.burst"}},
      {"--beacon 0.1 --burst 1", {"--burst", "without comms.mean_loss"}},
      {"--beacon 0.1 --mean-loss 0.2 --burst 1 --p-bg 0.5", {"--p-bg", "given twice"}},
      {"--beacon 0.1 --mean-loss 0.2 --burst 1 --loss bernoulli", {"comms.loss is bernoulli"}},
  };
  for (const auto& [flags, words] : cases) {
    std::string out, err;
    INFO(flags);
    CHECK(run_platoon(dir.path, kRun + flags + " --out o", out, err) == 2);
    for (const auto& w : words) CHECK_THAT(err, Catch::Contains(w));
    CHECK_FALSE(fs::exists(dir.path / "o.csv"));
  }
}

TEST_CASE("sweep: bursts in seconds over the beacon period are the per-message jobs",
          "[cli][burst]") {
  platoon::test::TempDir dir("burst-sweep");
  std::ofstream(dir.path / "bursts.json") << burst_sweep().dump();
  // The same jobs spelt per message: p_bg = beacon / 1 s, p_gb = p_bg 0.2 / 0.8.
  json per_message = burst_sweep();
  per_message["name"] = "per_message";
  per_message["base"]["comms"].erase("mean_loss");
  per_message["base"]["comms"].erase("burst");
  per_message["axes"][0] = {{"fields", {"comms.beacon", "comms.p_gb", "comms.p_bg"}},
                            {"values", {{0.1, 0.025, 0.1}, {0.2, 0.05, 0.2}, {0.5, 0.125, 0.5}}}};
  per_message["groups"] = {per_message["axes"][0]};
  per_message["axes"].erase(0);
  std::ofstream(dir.path / "per_message.json") << per_message.dump();
  std::string out, err;
  REQUIRE(run_platoon(dir.path, "sweep bursts.json --results r1 --no-figures", out, err) == 0);
  INFO(err);
  REQUIRE(run_platoon(dir.path, "sweep per_message.json --results r2 --no-figures", out, err) == 0);
  const std::string t1 = slurp(dir.path / "r1" / "bursts" / "table.csv");
  const std::string t2 = slurp(dir.path / "r2" / "per_message" / "table.csv");
  REQUIRE(!t1.empty());
  CHECK(t1 == t2);  // the same job ids, parameters and numbers, row for row
  CHECK_THAT(t1, Catch::Contains("0.125"));
  // The second sweep on the first's results computes nothing: the same cache units.
  REQUIRE(run_platoon(dir.path, "sweep per_message.json --results r1 --no-figures", out, err) == 0);
  CHECK_THAT(err, Catch::Contains("nothing to compute"));
}

TEST_CASE("sweep: an axis value in seconds that cannot be mapped names the axis", "[cli][burst]") {
  platoon::test::TempDir dir("burst-sweep-bad");
  json j = burst_sweep();
  j["axes"][0] = {{"field", "comms.burst"}, {"values", {1, 0.05}}};
  j["base"]["comms"]["beacon"] = 0.1;
  std::ofstream(dir.path / "bursts.json") << j.dump();
  std::string out, err;
  CHECK(run_platoon(dir.path, "sweep bursts.json --results r --no-figures", out, err) == 2);
  CHECK_THAT(err, Catch::Contains("axes[0].values[1]") && Catch::Contains("comms.burst") &&
                      Catch::Contains("at least one message"));
  CHECK_FALSE(fs::exists(dir.path / "r"));
  // Swept in seconds, the burst is a job's label; its id is the per-message channel's.
  j["axes"][0]["values"] = {0.5, 1};
  std::ofstream(dir.path / "bursts.json") << j.dump();
  REQUIRE(run_platoon(dir.path, "sweep bursts.json --dry-run --results r", out, err) == 0);
  CHECK_THAT(out, Catch::Contains("comms.burst=0.5") && Catch::Contains("comms.burst=1"));
}
