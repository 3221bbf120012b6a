// Issue 21 through the real binary: every echoed value cut to an excerpt, errors of a sweep
// pointed at the axis value (and line) that caused them, one rule for fields a mode does not use,
// one canonical form per experiment, strict --shard and a shard's own dry run.

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli/platoon_process.h"
#include "support/temp_dir.h"

using namespace platoon;
namespace fs = std::filesystem;
using platoon::test::run_platoon;
using platoon::test::TempDir;

namespace {

void write(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

//! The canonical experiment `run --dump-default` prints for these flags (without "_doc").
nlohmann::json dumped(const fs::path& dir, const std::string& flags) {
  std::string out, err;
  const int rc = run_platoon(dir, "--log-level off run --dump-default " + flags, out, err);
  INFO(flags << "\n" << err);
  REQUIRE(rc == 0);
  nlohmann::json j = nlohmann::json::parse(out);
  j.erase("_doc");
  return j;
}

//! A sweep over one axis of `field`, for the duplicate-job check (two spellings of one experiment
//! are one job: the planner refuses them as duplicates).
std::string axis_sweep(const std::string& base, const std::string& field,
                       const std::string& values) {
  return R"({"name": "s", "base": {"followers": 3, "T": 2, "h": 0.01, "D0": [6.25])" + base +
         R"(}, "axes": [{"field": ")" + field + R"(", "values": )" + values +
         R"(}], "samples": 10, "seed": 1})";
}

}  // namespace

TEST_CASE("every value echoed in an error is cut to an excerpt", "[cli][robust]") {
  TempDir dir("robust-excerpt");
  const std::string huge(100000, 'x');
  const std::string digits = "1" + std::string(100000, '0');
  struct Case {
    std::string name, args;
  };
  write(dir.path / "long_string.json", R"({"comms": {"loss": ")" + huge + R"("}})");
  write(dir.path / "long_key.json", "{\"" + huge + "\": 1}");
  write(dir.path / "long_name.json", R"({"name": ")" + huge + R"(", "base": {}, "samples": 1})");
  write(dir.path / "long_axis.json", R"({"name": "a", "base": {}, "axes": [{"field": ")" + huge +
                                         R"(", "values": [1]}], "samples": 1})");
  write(dir.path / "long_figure.json",
        R"({"name": "f", "base": {}, "samples": 1, "figures": [{"name": ")" + huge +
            R"(", "x": "D0", "y": "p_collision"}]})");
  write(dir.path / "long_contrast.json",
        R"({"name": "c", "base": {}, "samples": 1, "contrasts": [{"name": ")" + huge +
            R"(", "a": {}, "b": {}}]})");
  write(dir.path / "ok.json", R"({"name": "ok", "base": {"followers": 2, "T": 1}, "samples": 1})");
  const std::vector<Case> cases = {
      {"a long number flag", "run --d " + digits},
      {"a long text in a number flag", "run --d " + huge},
      {"a long choice flag", "run --loss " + huge},
      {"a long integer flag", "run --samples " + digits},
      {"a long list flag", "run --D0 " + huge + ",5"},
      {"a long unknown flag", "run --" + huge + " 1"},
      {"a long unknown subcommand", huge},
      {"a long JSON string", "run --config long_string.json"},
      {"a long JSON key", "run --config long_key.json"},
      {"a long sweep name", "sweep long_name.json --dry-run"},
      {"a long axis field", "sweep long_axis.json --dry-run"},
      {"a long --shard", "sweep long_axis.json --dry-run --shard " + huge},
      {"a long figure name", "sweep long_figure.json --dry-run"},
      {"a long contrast name", "sweep long_contrast.json --dry-run"},
      {"a long --out", "run --out " + huge + "/x"},
      {"a long --config path", "run --config " + huge + ".json"},
      {"a long sweep path", "sweep " + huge + ".json"},
      {"a long --results", "sweep ok.json --no-figures --results " + huge + "/r"},
      {"a long merge folder", "merge " + huge + " --into r/ok --sweep ok.json"},
  };
  for (const Case& c : cases) {
    SECTION(c.name) {
      std::string out, err;
      const int rc = run_platoon(dir.path, c.args, out, err);
      INFO(err.substr(0, 2000));
      CHECK(rc == 2);
      CHECK(err.size() < 2000);  // the value is 100,000 characters
      CHECK(err.find(std::string(200, 'x')) == std::string::npos);
      CHECK(err.find(std::string(200, '0')) == std::string::npos);
    }
  }
}

TEST_CASE("an error caused by an axis value names the value and its line", "[cli][robust]") {
  TempDir dir("robust-origin");
  SECTION("a rule between a base field and an axis field") {
    write(dir.path / "s.json", R"({"name": "s",
  "base": {"comms": {"e_bad": 0.5}},
  "axes": [
    {"field": "r", "values": [1]},
    {"field": "comms.loss",
     "values": ["gilbert_elliott", "bernoulli"]}
  ],
  "samples": 1})");
    std::string out, err;
    CHECK(run_platoon(dir.path, "sweep s.json --dry-run", out, err) == 2);
    INFO(err);
    CHECK_THAT(err, Catch::Contains("s.json:6: axes[1].values[1] sets comms.loss = \"bernoulli\""));
    CHECK_THAT(err, Catch::Contains("comms.e_bad"));
    CHECK_THAT(err, !Catch::Contains("base:"));
  }
  SECTION("a lock-step group's value") {
    write(dir.path / "s.json", R"({"name": "s", "base": {},
  "groups": [{"fields": ["d", "hw"],
              "values": [[2, 0.5],
                         [-1, 0.5]]}],
  "samples": 1})");
    std::string out, err;
    CHECK(run_platoon(dir.path, "sweep s.json --dry-run", out, err) == 2);
    INFO(err);
    CHECK_THAT(err, Catch::Contains("s.json:4: groups[0].values[1][0] sets d"));
  }
  SECTION("a base value alone is the base's, with its line") {
    write(dir.path / "s.json", R"({"name": "s",
  "base": {
    "d": -1},
  "axes": [{"field": "r", "values": [1, 2]}],
  "samples": 1})");
    std::string out, err;
    CHECK(run_platoon(dir.path, "sweep s.json --dry-run", out, err) == 2);
    INFO(err);
    CHECK_THAT(err, Catch::Contains("s.json:3: base: d = -1"));
  }
}

TEST_CASE("a field the chosen mode does not use is accepted and changes nothing", "[cli][robust]") {
  TempDir dir("robust-unused");
  const std::string uniform = "--tau-range 0.05,0.5";
  SECTION("tau with uniform lags: any value, one experiment") {
    CHECK(dumped(dir.path, uniform + " --tau 0.3") == dumped(dir.path, uniform + " --tau 0.5"));
    // Refused before by h <= tau/5 although unused.
    CHECK(dumped(dir.path, uniform + " --tau 0.04") == dumped(dir.path, uniform));
  }
  SECTION("tau with uniform lags and the leader's lag is used: refused by the h rule") {
    std::string out, err;
    CHECK(run_platoon(dir.path, "run --dump-default --leader-lag " + uniform + " --tau 0.04", out,
                      err) == 2);
    CHECK_THAT(err, Catch::Contains("h must be small against tau"));
    CHECK(dumped(dir.path, "--leader-lag " + uniform + " --tau 0.3") !=
          dumped(dir.path, "--leader-lag " + uniform + " --tau 0.5"));
  }
  SECTION("tau with fixed lags is used") {
    CHECK(dumped(dir.path, "--tau 0.3") != dumped(dir.path, "--tau 0.5"));
  }
  SECTION("coordination none leaves the law, tau and the channel unused") {
    const std::string none = "--coordination none";
    CHECK(dumped(dir.path, none + " --ka 0.5 --kv 1 --kp 0.1 --r 2") == dumped(dir.path, none));
    CHECK(dumped(dir.path, none + " --tau 0.04") == dumped(dir.path, none));
    CHECK(dumped(dir.path, none + " --loss bernoulli --loss-p 0.3 --gap-noise 0.2") ==
          dumped(dir.path, none));
  }
  SECTION("a direct channel leaves the handling of old messages unused") {
    CHECK(dumped(dir.path, "--compensation kinematic") == dumped(dir.path, ""));
    CHECK(dumped(dir.path, "--on-loss degrade --max-age 0.2") == dumped(dir.path, ""));
    CHECK(dumped(dir.path, "--beacon 0.1 --compensation kinematic") !=
          dumped(dir.path, "--beacon 0.1"));
  }
  SECTION("two spellings in one sweep are one job") {
    write(dir.path / "s.json", axis_sweep(R"(, "vehicles": {"tau": "uniform", "tau_min": 0.05,
      "tau_max": 0.5})",
                                          "tau", "[0.3, 0.5]"));
    std::string out, err;
    CHECK(run_platoon(dir.path, "sweep s.json --dry-run", out, err) == 2);
    CHECK_THAT(err, Catch::Contains("duplicate jobs"));
  }
}

TEST_CASE("a beacon of one step is every step: one canonical form", "[cli][robust]") {
  TempDir dir("robust-beacon");
  CHECK(dumped(dir.path, "--beacon 0.01") == dumped(dir.path, "--beacon 0"));
  CHECK(dumped(dir.path, "--h 0.02 --tau 0.5 --beacon 0.02") == dumped(dir.path, "--h 0.02"));
  CHECK(dumped(dir.path, "--beacon 0.02") != dumped(dir.path, "--beacon 0"));
  write(dir.path / "s.json", axis_sweep("", "comms.beacon", "[0, 0.01]"));
  std::string out, err;
  CHECK(run_platoon(dir.path, "sweep s.json --dry-run", out, err) == 2);
  CHECK_THAT(err, Catch::Contains("duplicate jobs"));
}

TEST_CASE("samples beside a precision target: one rule, base or top level", "[cli][robust]") {
  TempDir dir("robust-samples");
  const std::string precision =
      R"("precision": {"metric": "p_collision", "halfwidth": 0.05, "max_samples": 1000})";
  for (const std::string& where : {std::string("base"), std::string("top")}) {
    SECTION(where) {
      const std::string base = where == "base" ? R"({"samples": 500})" : "{}";
      const std::string top = where == "top" ? R"(, "samples": 500)" : "";
      write(dir.path / "s.json", R"({"name": "s", "base": )" + base + ", " + precision + top + "}");
      std::string out, err;
      CHECK(run_platoon(dir.path, "sweep s.json --dry-run", out, err) == 2);
      CHECK_THAT(err, Catch::Contains("precision are both given"));
    }
  }
}

TEST_CASE("shards: --shard is read strictly, and its dry run lists its own jobs", "[cli][robust]") {
  TempDir dir("robust-shard");
  write(dir.path / "s.json", axis_sweep("", "d", "[2, 3, 4, 5, 6, 7]"));
  for (const std::string& bad :
       {std::string("'+0/3'"), std::string("' 0/3'"), std::string("'0/3 '"), std::string("'0/ 3'"),
        std::string("0x0/3"), std::string("-1/3"), std::string("3/3"), std::string("1/0"),
        std::string("0//3"), std::string("0/3/4"), std::string("0.5/3"), std::string("''"),
        std::string("0/+3"), std::string("0/3e0")}) {
    SECTION("refused: " + bad) {
      std::string out, err;
      CHECK(run_platoon(dir.path, "sweep s.json --dry-run --shard " + bad, out, err) == 2);
      CHECK_THAT(err, Catch::Contains("--shard"));
      CHECK(out.empty());
    }
  }
  SECTION("a shard's dry run") {
    std::string out, err;
    REQUIRE(run_platoon(dir.path, "sweep s.json --dry-run --shard 1/3", out, err) == 0);
    CHECK_THAT(out, Catch::Contains("shard 1/3: 2 of its 6 job(s)"));
    CHECK_THAT(out, Catch::Contains("d=3"));
    CHECK_THAT(out, Catch::Contains("d=6"));
    CHECK_THAT(out, !Catch::Contains("d=2"));
    CHECK_THAT(out, !Catch::Contains("d=4"));
  }
  SECTION("--shard given twice") {
    std::string out, err;
    CHECK(run_platoon(dir.path, "sweep s.json --dry-run --shard 0/3 --shard 1/3", out, err) == 2);
  }
}
