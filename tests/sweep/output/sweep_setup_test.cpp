// summary.json's "setup" (issue 35): every field that differs from its default in some job, from
// the registry, with its unit and column, fixed or varied; the spellings the jobs do not keep
// (comms.mean_loss, comms.burst) as written; n, the seed and D0 left out.

#include "sweep/output/sweep_setup.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "io/field_registry.h"
#include "sweep/plan/sweep_plan.h"
#include "sweep/spec/sweep_spec.h"

using namespace platoon;
using nlohmann::json;

namespace {

json setup_of(const json& sweep) {
  return sweep_setup_json(plan_sweep(sweep_from_json(sweep, "s.json")));
}

const json* entry(const json& setup, const std::string& field) {
  for (const auto& e : setup)
    if (e.at("field") == field) return &e;
  return nullptr;
}

}  // namespace

TEST_CASE("the setup names every field that differs from its default", "[sweep][setup]") {
  const json setup = setup_of(json::parse(R"({"name": "s",
    "base": {"coordination": "cacc", "followers": 4, "T": 50, "hw": 0.86,
             "comms": {"loss": "gilbert_elliott", "mean_loss": 0.1, "burst": 0.5, "beacon": 0.1}},
    "axes": [{"field": "d", "values": [2, 4]}, {"field": "D0", "values": [7.25, 8.25]}],
    "samples": 100, "seed": 9})"));
  const json* d = entry(setup, "d");
  REQUIRE(d);
  CHECK(d->at("varies") == true);
  CHECK(d->at("values") == json::array({2.0, 4.0}));
  CHECK(d->at("unit") == "m");
  CHECK(d->at("column") == "d");
  const json* followers = entry(setup, "followers");
  REQUIRE(followers);
  CHECK(followers->at("value") == 4);
  CHECK(entry(setup, "comms.beacon")->at("value") == 0.1);
  CHECK(entry(setup, "comms.loss")->at("value") == "gilbert_elliott");
  CHECK(entry(setup, "comms.p_gb"));  // what the seconds spelling became
  // The seconds spelling as written (the jobs keep p_gb and p_bg instead).
  for (const char* spelled : {"comms.mean_loss", "comms.burst"}) {
    const json* e = entry(setup, spelled);
    REQUIRE(e);
    CHECK(e->at("written") == true);
  }
  CHECK(entry(setup, "comms.burst")->at("value") == 0.5);
  // Written but at their defaults, or stated elsewhere: not listed.
  for (const char* absent : {"T", "hw", "samples", "seed", "D0", "ka", "r"})
    CHECK_FALSE(entry(setup, absent));
}

TEST_CASE("a sweep at the defaults has an empty setup and the registry decides what is listed",
          "[sweep][setup]") {
  CHECK(setup_of(json::parse(R"({"name": "s", "base": {}, "samples": 10})")).empty());
  // Every input field but n, the seed and D0, set to a value other than its default in one job,
  // is listed: driven by the registry, not by a list of names.
  const json one =
      setup_of(json::parse(R"({"name": "s", "base": {"kv": 0.5, "tau": 0.4}, "samples": 10})"));
  CHECK(entry(one, "kv"));
  CHECK(entry(one, "tau"));
  CHECK(one.size() == 2);
}
