// `sweep --seed N --set key=value` (issue 35): the overrides change the sweep file's JSON before
// it is read, so the changed sweep is the sweep a file saying so would be (the same jobs and job
// ids); a key that names nothing, a field an axis varies and a value outside its field's rule
// are refused, naming the override.

#include "sweep/spec/sweep_overrides.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "model/validate.h"
#include "sweep/plan/sweep_plan.h"
#include "sweep/spec/sweep_spec.h"

using namespace platoon;
using nlohmann::json;

namespace {

json small_sweep() {
  return json::parse(R"({"name": "s", "base": {"coordination": "cacc", "followers": 3, "T": 10},
    "axes": [{"field": "r", "values": [1, 2]}, {"field": "D0", "values": [7.25]}],
    "groups": [{"fields": ["kv", "kp"], "values": [[0.5, 0.02], [0.9, 0.03]]}],
    "samples": 100, "seed": 1})");
}

std::vector<std::string> job_ids(const json& sweep) {
  std::vector<std::string> ids;
  for (const SweepJob& j : plan_sweep(sweep_from_json(sweep, "s.json")).jobs) ids.push_back(j.id);
  return ids;
}

//! The message of the FieldError applying `overrides` throws ("" when none is thrown).
std::string refusal(const std::vector<SweepOverride>& overrides) {
  try {
    apply_sweep_overrides(small_sweep(), overrides, "s.json");
  } catch (const FieldError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("sweep overrides: --seed and --set give the jobs of a file saying so",
          "[sweep][overrides]") {
  json edited = small_sweep();
  edited["seed"] = 7;
  edited["base"]["d"] = 4;
  edited["base"]["pmf"] = {{"sigma", 0.9}};
  edited["base"]["comms"] = {{"loss", "bernoulli"}, {"loss_p", 0.1}, {"beacon", 0.1}};
  const json changed = apply_sweep_overrides(
      small_sweep(),
      {seed_override("7"), parse_set_override("d=4"), parse_set_override("pmf.sigma=0.9"),
       parse_set_override("comms.loss=bernoulli"), parse_set_override("comms.loss_p=0.1"),
       parse_set_override("comms.beacon=0.1")},
      "s.json");
  CHECK(changed == edited);
  CHECK(job_ids(changed) == job_ids(edited));
  CHECK(job_ids(changed) != job_ids(small_sweep()));  // the seed is part of each job's id
}

TEST_CASE("sweep overrides: samples and a target's key set the sweep's own keys",
          "[sweep][overrides]") {
  const json j = apply_sweep_overrides(
      small_sweep(), {parse_set_override("samples=500"), parse_set_override("seed=3")}, "s.json");
  CHECK(j["samples"] == 500);
  CHECK(j["seed"] == 3);
  CHECK_FALSE(j["base"].contains("samples"));
  json t = small_sweep();
  t.erase("samples");
  t["threshold"] = {{"at_most", 0.1}, {"max_samples", 1000}};
  const json u = apply_sweep_overrides(t, {parse_set_override("threshold.at_most=0.2")}, "s.json");
  CHECK(u["threshold"]["at_most"] == 0.2);
  CHECK(u["threshold"]["max_samples"] == 1000);
}

TEST_CASE("sweep overrides: a value that is not JSON is a name and the last override wins",
          "[sweep][overrides]") {
  CHECK(parse_set_override("comms.loss=bernoulli").value == "bernoulli");
  CHECK(parse_set_override("D0=[7,8]").value == json::array({7, 8}));
  CHECK(parse_set_override("options.leader_lag=true").value == true);
  const json j = apply_sweep_overrides(
      small_sweep(), {parse_set_override("d=2"), parse_set_override("d=5")}, "s.json");
  CHECK(j["base"]["d"] == 5.0);
}

TEST_CASE("sweep overrides: unknown names and axis fields and bad values are refused",
          "[sweep][overrides]") {
  CHECK_THAT(refusal({parse_set_override("sigma=1")}),
             Catch::Contains("did you mean \"pmf.sigma\""));
  CHECK_THAT(refusal({parse_set_override("mean_loss=0.1")}),
             Catch::Contains("did you mean \"comms.mean_loss\""));
  CHECK_THAT(refusal({parse_set_override("r=3")}), Catch::Contains("axes[0]"));
  CHECK_THAT(refusal({parse_set_override("kp=0.1")}), Catch::Contains("groups[0]"));
  // A value of the wrong kind is refused here, naming the override; a rule across fields is
  // checked when the sweep is read (platoon sweep names the --set then too).
  CHECK_THAT(refusal({parse_set_override("followers=1.5")}),
             Catch::Contains("--set followers=1.5") && Catch::Contains("followers"));
  CHECK_THAT(refusal({parse_set_override("d=[1,2]")}), Catch::Contains("--set d=[1,2]"));
  CHECK_THAT(refusal({parse_set_override("comms.loss=lossy")}), Catch::Contains("bernoulli"));
  for (const char* bad : {"d", "=4", ""}) CHECK_THROWS_AS(parse_set_override(bad), FieldError);
  for (const char* bad : {"-1", "1.5", "x", "1e30", "18446744073709551616"})
    CHECK_THROWS_AS(seed_override(bad), FieldError);
  CHECK(seed_override("18446744073709551615").value == json(18446744073709551615ull));
  CHECK(seed_override("0").value == 0);
}
