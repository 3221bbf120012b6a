// The planner: sweep files read strictly, expanded into jobs with stable ids.

#include "sweep/plan/sweep_plan.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <set>

#include "core/version.h"
#include "io/experiment_json.h"
#include "model/validate.h"
#include "sweep/plan/job_id.h"
#include "sweep/spec/sweep_spec.h"
#include "sweep/sweep_test_util.h"

using namespace platoon;
using nlohmann::json;

namespace {

json small_sweep() {
  return json::parse(R"({
    "name": "t", "description": "test",
    "base": {"coordination": "cacc", "followers": 4, "T": 10},
    "axes": [{"field": "d", "values": [2, 4, 6]},
             {"field": "D0", "values": [5.25, 7.25]},
             {"field": "options.integrator", "values": ["paper", "exact"]}],
    "groups": [{"fields": ["r", "kv", "kp"], "values": [[1, 0.92, 0.03], [2, 0.5, 0.02]]}],
    "outputs": ["metrics_vs_D0"], "samples": 100, "seed": 3})");
}

//! The message of the ValidationError the sweep throws (planning included), or "" if none.
std::string error_of(const json& j, const std::string& where = "sweeps/bad.json") {
  try {
    plan_sweep(sweep_from_json(j, where));
  } catch (const ValidationError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("fnv1a_64 matches the published test vectors", "[sweep][plan]") {
  CHECK(hex64(fnv1a_64("")) == "cbf29ce484222325");
  CHECK(hex64(fnv1a_64("a")) == "af63dc4c8601ec8c");
  CHECK(hex64(fnv1a_64("foobar")) == "85944171f73967e8");
}

TEST_CASE("a sweep expands into the cartesian product of its axes and groups", "[sweep][plan]") {
  const SweepPlan plan = plan_sweep(sweep_from_json(small_sweep(), "t.json"));
  // 3 d x 2 integrators x 2 gain sets; D0 stays inside each job.
  REQUIRE(plan.jobs.size() == 12);
  for (const auto& job : plan.jobs) {
    CHECK(job.experiment.D0_mps2 == std::vector<double>{5.25, 7.25});
    CHECK(job.experiment.samples == 100);
    CHECK(job.experiment.seed == 3);
    CHECK(job.experiment.scenario.followers == 4);
    CHECK(job.varying.size() == 5);  // d, options.integrator, r, kv, kp
  }
  CHECK(plan.total_samples() == 12 * 2 * 100);
  // First axis slowest, groups last (fastest).
  CHECK(plan.jobs[0].experiment.scenario.d_m == 2);
  CHECK(plan.jobs[4].experiment.scenario.d_m == 4);
  CHECK(plan.jobs[1].experiment.scenario.r == 2);
  CHECK(plan.jobs[2].experiment.scenario.options.integrator == Integrator::exact);
  // Lock-step: r and its gains move together, never crossed.
  for (const auto& job : plan.jobs) {
    const auto& s = job.experiment.scenario;
    if (s.r == 1) CHECK((s.kv == 0.92 && s.kp == 0.03));
    if (s.r == 2) CHECK((s.kv == 0.5 && s.kp == 0.02));
  }
  std::set<std::string> ids;
  for (const auto& job : plan.jobs) ids.insert(job.id);
  CHECK(ids.size() == 12);
}

TEST_CASE("job ids are stable and cover everything that changes the numbers", "[sweep][plan]") {
  const SweepPlan a = plan_sweep(sweep_from_json(small_sweep(), "a.json"));
  json reordered = small_sweep();
  std::swap(reordered["axes"][0], reordered["axes"][2]);
  reordered["name"] = "other";
  reordered["description"] = "another text";
  const SweepPlan b = plan_sweep(sweep_from_json(reordered, "b.json"));
  std::set<std::string> ia, ib;
  for (const auto& j : a.jobs) ia.insert(j.id);
  for (const auto& j : b.jobs) ib.insert(j.id);
  CHECK(ia == ib);  // the same experiments, whatever the file's order, name or description

  // The id is the hash of the layout and model versions and the unit's identity.
  const SweepJob& j0 = a.jobs[0];
  CHECK(j0.id == unit_id(j0.experiment));
  CHECK(unit_identity_text(j0.experiment).find(j0.unit.dump()) != std::string::npos);
  CHECK(unit_identity_text(j0.experiment).find("model_version=" + std::to_string(kModelVersion)) !=
        std::string::npos);
  Experiment e = j0.experiment;
  e.seed += 1;
  CHECK(unit_id(e) != j0.id);
  e = j0.experiment;
  e.scenario.options.leader_lag = true;
  CHECK(unit_id(e) != j0.id);
  e = j0.experiment;
  e.scenario.decel.sigma_mps2 = 1.3;
  CHECK(unit_id(e) != j0.id);
  // ... but not n nor the D0 list: those only say how many blocks of the unit a job uses.
  e = j0.experiment;
  e.D0_mps2.push_back(9.25);
  e.samples *= 3;
  CHECK(unit_id(e) == j0.id);
}

TEST_CASE("the paper's Figs. 14-15 jobs are Figs. 5-13 jobs, with the same ids", "[sweep][plan]") {
  const std::string dir = std::string(PLATOON_SOURCE_DIR) + "/sweeps/";
  const SweepPlan all = plan_sweep(load_sweep_file(dir + "paper_fig5-13.json"));
  const SweepPlan benefit = plan_sweep(load_sweep_file(dir + "paper_fig14-15.json"));
  REQUIRE(all.jobs.size() == 9);
  REQUIRE(benefit.jobs.size() == 4);
  std::set<std::string> ids;
  for (const auto& j : all.jobs) ids.insert(j.id);
  for (const auto& j : benefit.jobs) CHECK(ids.count(j.id) == 1);
  const SweepPlan t1 = plan_sweep(load_sweep_file(dir + "paper_table1.json"));
  REQUIRE(t1.jobs.size() == 1);
  CHECK(t1.jobs[0].experiment.scenario.coordination == Coordination::none);
  CHECK(t1.jobs[0].experiment.D0_mps2.size() == 11);
  CHECK(t1.jobs[0].experiment.samples == 2000);
  const SweepPlan smoke = plan_sweep(load_sweep_file(dir + "smoke.json"));
  CHECK(smoke.jobs.size() == 9);
}

TEST_CASE("duplicate jobs are an error naming both", "[sweep][plan]") {
  json j = small_sweep();
  j["axes"][0]["values"] = {2, 4, 2.0};
  const std::string msg = error_of(j);
  CHECK_THAT(msg, Catch::Contains("sweeps/bad.json"));
  CHECK_THAT(msg, Catch::Contains("duplicate jobs"));
  CHECK_THAT(msg, Catch::Contains("d=2"));
}

TEST_CASE("a sweep's seed takes all of 0..2^64 - 1, its samples all of 1..2^40", "[sweep][plan]") {
  json j = small_sweep();
  j["seed"] = 18446744073709551615ULL;
  j["samples"] = 1e3;  // a whole number written as a float
  const SweepPlan plan = plan_sweep(sweep_from_json(j, "t.json"));
  CHECK(plan.jobs[0].experiment.seed == 18446744073709551615ULL);
  CHECK(plan.jobs[0].experiment.samples == 1000);
  j["seed"] = 0;
  j["samples"] = 1099511627776LL;
  CHECK(error_of(j).empty());
}

TEST_CASE("0 and -0.0 on one axis are one experiment: a duplicate", "[sweep][plan]") {
  json j = small_sweep();
  j["axes"][0] = {{"field", "ka"}, {"values", {0.0, -0.0}}};
  const std::string msg = error_of(j);
  CHECK_THAT(msg, Catch::Contains("duplicate jobs"));
  CHECK_THAT(msg, Catch::Contains("ka=0"));
  j["axes"][0] = {{"field", "ka"}, {"values", {-0.0, 0.1}}};
  CHECK(error_of(j).empty());
}

TEST_CASE("bad sweep files are errors naming the field and the file", "[sweep][plan]") {
  struct Case {
    const char* what;
    std::function<void(json&)> edit;
    std::vector<std::string> words;
  };
  const std::vector<Case> cases = {
      {"unknown top-level key", [](json& j) { j["sampels"] = 10; }, {"sampels", "samples"}},
      {"missing name", [](json& j) { j.erase("name"); }, {"name is missing"}},
      {"bad name", [](json& j) { j["name"] = "../x"; }, {"name", "../x"}},
      {"missing base", [](json& j) { j.erase("base"); }, {"base is missing"}},
      {"unknown base field", [](json& j) { j["base"]["tua"] = 1; }, {"base.", "tua", "tau"}},
      {"wrong base type", [](json& j) { j["base"]["d"] = "six"; }, {"base.", "d", "number"}},
      {"unknown axis field",
       [](json& j) { j["axes"][0]["field"] = "pmf.sigmaa"; },
       {"axes[0].field", "pmf.sigma"}},
      {"axis not a list", [](json& j) { j["axes"] = json::object(); }, {"axes", "list"}},
      {"axis key typo", [](json& j) { j["axes"][0]["value"] = {1}; }, {"axes[0]", "value"}},
      {"empty axis",
       [](json& j) { j["axes"][0]["values"] = json::array(); },
       {"axes[0].values", "empty"}},
      {"impossible axis value",
       [](json& j) {
         j["axes"][0] = {{"field", "tau"}, {"values", {0.5, -1}}};
       },
       {"axes[0].values[1]", "tau"}},
      {"wrong axis value type",
       [](json& j) {
         j["axes"][0]["values"] = {2, "four"};
       },
       {"axes[0].values[1]", "d"}},
      {"bad D0 value",
       [](json& j) {
         j["axes"][1]["values"] = {5.25, "x"};
       },
       {"axes[1].values[1]"}},
      {"D0 in a group",
       [](json& j) {
         j["groups"][0]["fields"] = {"r", "D0", "kp"};
       },
       {"groups[0].fields[1]", "D0"}},
      {"group row length",
       [](json& j) {
         j["groups"][0]["values"][1] = {2, 0.5};
       },
       {"groups[0].values[1]", "3"}},
      {"field twice",
       [](json& j) {
         j["groups"][0]["fields"] = {"r", "d", "kp"};
       },
       {"groups[0]", "d", "axes[0]"}},
      {"nested overlap",
       [](json& j) {
         j["axes"][2]["field"] = "options";
         j["axes"][2]["values"] = {json::object()};
         j["axes"].push_back({{"field", "options.leader_lag"}, {"values", {true}}});
       },
       {"options.leader_lag", "options"}},
      {"unknown output",
       [](json& j) { j["outputs"] = {"paper_figs_5_31"}; },
       {"outputs[0]", "paper_figs_5_13"}},
      {"samples type", [](json& j) { j["samples"] = "many"; }, {"samples"}},
      {"samples zero", [](json& j) { j["samples"] = 0; }, {"samples", "1..2^40"}},
      {"samples not whole",
       [](json& j) { j["samples"] = 16.5; },
       {"samples = 16.5", "whole", "1..2^40"}},
      {"samples too large", [](json& j) { j["samples"] = 1099511627777; }, {"samples", "1..2^40"}},
      {"seed negative", [](json& j) { j["seed"] = -1; }, {"seed", "0..2^64-1"}},
      {"seed not whole", [](json& j) { j["seed"] = 1.5; }, {"seed", "0..2^64-1"}},
      {"seed too large", [](json& j) { j["seed"] = 2e19; }, {"seed", "0..2^64-1"}},
      {"samples along an axis",
       [](json& j) {
         j["axes"][0] = {{"field", "samples"}, {"values", {100, 200}}};
       },
       {"axes[0].field", "samples", "cannot vary"}},
      {"samples in a group",
       [](json& j) {
         j["groups"][0]["fields"] = {"r", "samples", "kp"};
       },
       {"groups[0].fields[1]", "cannot vary"}},
      {"bad group r",
       [](json& j) { j["groups"][0]["values"][1][0] = 9; },
       {"groups[0].values[1][0]", "r"}},
      {"not an object", [](json& j) { j = json::array(); }, {"sweeps/bad.json"}},
  };
  for (const auto& c : cases) {
    INFO(c.what);
    json j = small_sweep();
    c.edit(j);
    const std::string msg = error_of(j);
    INFO(msg);
    REQUIRE(!msg.empty());
    CHECK_THAT(msg, Catch::Contains("sweeps/bad.json"));
    for (const auto& w : c.words) CHECK_THAT(msg, Catch::Contains(w));
  }
}

TEST_CASE("a sweep file with malformed JSON is reported with line and column", "[sweep][plan]") {
  sweep_test::TempDir dir("plan");
  const auto file = dir.path() / "broken.json";
  sweep_test::write_file(file, "{\n  \"name\": \"broken\",\n  \"base\": {\"d\": 6,}\n}\n");
  try {
    load_sweep_file(file);
    FAIL("no error");
  } catch (const ValidationError& e) {
    CHECK_THAT(e.what(), Catch::Contains("broken.json:3:"));
  }
  sweep_test::write_file(file,
                         "{\n  \"name\": \"broken\",\n  \"base\": {},\n  \"axes\": [{\"field\": "
                         "\"tau\", \"values\": [-1]}]\n}\n");
  try {
    load_sweep_file(file);
    plan_sweep(load_sweep_file(file));
    FAIL("no error");
  } catch (const ValidationError& e) {
    CHECK_THAT(e.what(), Catch::Contains("broken.json"));
    CHECK_THAT(e.what(), Catch::Contains("tau"));
  }
}

TEST_CASE("shards partition the jobs", "[sweep][plan]") {
  const SweepPlan plan = plan_sweep(sweep_from_json(small_sweep(), "t.json"));
  std::vector<int> seen(plan.jobs.size(), 0);
  for (int i = 0; i < 5; ++i)
    for (auto k : shard_jobs(plan, i, 5)) seen[k] += 1;
  for (int s : seen) CHECK(s == 1);
}

TEST_CASE("dry-run lists the jobs and their varying fields", "[sweep][plan]") {
  const SweepPlan plan = plan_sweep(sweep_from_json(small_sweep(), "t.json"));
  const std::string text = describe_plan(plan);
  CHECK_THAT(text, Catch::Contains("12 job(s)"));
  CHECK_THAT(text, Catch::Contains(plan.jobs[5].id));
  CHECK_THAT(text, Catch::Contains("options.integrator=exact"));
}
