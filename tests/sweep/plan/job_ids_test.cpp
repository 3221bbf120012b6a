// The job ids of the paper's sweeps, pinned. A job id is the id of its cache unit
// (sweep/plan/job_id.h): it keys every block of the results computed so far, in every results
// folder that exists.
//
// THESE IDS MUST NEVER CHANGE. A field added later to the experiment (a new option, a new model
// part) must take a default that leaves experiment_identity_json, and so these ids, as they are:
// the identity leaves out every key equal to its default. Only a change of what the numbers are
// may change them, and then through kModelVersion (model/...), kNoiseModelVersion (the jobs with
// noise only) or kCacheLayoutVersion (sweep/cache/cache_layout.h), on purpose, with this list
// recomputed in the same commit.

#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "core/version.h"
#include "sweep/cache/cache_layout.h"
#include "sweep/plan/job_id.h"
#include "sweep/plan/sweep_plan.h"
#include "sweep/spec/sweep_spec.h"

using namespace platoon;

namespace {

// Computed once, at model version 2 and cache layout version 1, with `platoon sweep FILE
// --dry-run`; in plan order.
const std::map<std::string, std::vector<std::string>> kPinned = {
    {"paper_table1", {"972755b569ac9ce0"}},
    {"paper_fig5-13",
     {"cfe417e9d792c30f", "7033b32ccc0d4f85", "7036af2ccc0f7e90", "7df59bf90f7aeb5d",
      "0ddd690c3b07b15f", "0de16d0c3b0ba102", "a6c08eaeb8aeed1d", "45e1ae9b71de9517",
      "45e5b29b71e284ba"}},
    {"paper_fig14-15",
     {"7df59bf90f7aeb5d", "a6c08eaeb8aeed1d", "7033b32ccc0d4f85", "0ddd690c3b07b15f"}},
    {"smoke",
     {"0b012fe5e3d83f79", "e78111e1fb282b7b", "f90c01101589e2c0", "6beb097eba64fc47",
      "9cfebbd46e2bb095", "e60c64a33b8f5eba", "1222ed841d0411b7", "dde30ff487b09525",
      "0569c625f31e7c8a"}},
};

}  // namespace

TEST_CASE("the job ids of the paper's sweeps are pinned", "[sweep][ids]") {
  REQUIRE(kModelVersion == 2);
  REQUIRE(kCacheLayoutVersion == 1);
  for (const auto& [name, ids] : kPinned) {
    INFO(name);
    const SweepPlan plan =
        plan_sweep(load_sweep_file(std::string(PLATOON_SOURCE_DIR) + "/sweeps/" + name + ".json"));
    REQUIRE(plan.jobs.size() == ids.size());
    for (std::size_t k = 0; k < ids.size(); ++k) {
      INFO("job " << k << ": " << unit_identity_text(plan.jobs[k].experiment));
      CHECK(plan.jobs[k].id == ids[k]);
    }
  }
}

TEST_CASE("a job id does not change with n, the D0 list or a default written out", "[sweep][ids]") {
  const SweepPlan plan =
      plan_sweep(load_sweep_file(std::string(PLATOON_SOURCE_DIR) + "/sweeps/paper_fig5-13.json"));
  const SweepJob& job = plan.jobs[3];
  Experiment e = job.experiment;
  e.samples = 9600;
  CHECK(unit_id(e) == job.id);
  e.D0_mps2 = {6.25};
  CHECK(unit_id(e) == job.id);
  // The base experiment's own defaults (tau0 = 0.5 written or not) are the same unit.
  e.scenario.tau0_s = Experiment{}.scenario.tau0_s;
  CHECK(unit_id(e) == job.id);
  // Everything that changes the numbers changes it.
  e.seed += 1;
  CHECK(unit_id(e) != job.id);
  e = job.experiment;
  e.scenario.kp += 1e-9;
  CHECK(unit_id(e) != job.id);
}

TEST_CASE("the noise model's version is in the identity of the jobs with noise only",
          "[sweep][ids]") {
  // Changing the radar noise's draws (kNoiseModelVersion) moves the ids of the jobs that draw
  // noise, and no other: future_noise's noise-free jobs keep the paper's ids.
  REQUIRE(kNoiseModelVersion == 2);
  const SweepPlan plan =
      plan_sweep(load_sweep_file(std::string(PLATOON_SOURCE_DIR) + "/sweeps/future_noise.json"));
  const std::vector<std::string>& paper = kPinned.at("paper_fig5-13");
  const std::string line = "\nnoise_model_version=" + std::to_string(kNoiseModelVersion) + "\n";
  int noisy = 0, quiet = 0;
  for (const auto& job : plan.jobs) {
    const std::string text = unit_identity_text(job.experiment);
    INFO(text);
    const bool has_noise = job.experiment.scenario.sensors.noisy();
    CHECK((text.find(line) != std::string::npos) == has_noise);
    CHECK((text.find("noise_model_version") != std::string::npos) == has_noise);
    if (has_noise) {
      ++noisy;
    } else {
      ++quiet;
      CHECK(std::find(paper.begin(), paper.end(), job.id) != paper.end());
    }
  }
  CHECK(quiet == 3);  // r = 1, 2, 3 without noise
  CHECK(noisy == 69);
}

TEST_CASE("a field's second spelling gives the same job ids, in the base and on an axis",
          "[sweep][ids]") {
  const auto ids = [](const std::string& key, bool axis) {
    nlohmann::json j = {{"name", "spell"},
                        {"base", {{"coordination", "cacc"}, {"followers", 3}, {"T", 5}}},
                        {"samples", 100}};
    if (axis)
      j["axes"] = {{{"field", key}, {"values", {"double", "single"}}}};
    else if (!key.empty())
      j["base"][key] = "single";
    std::vector<std::string> out;
    for (const SweepJob& job : plan_sweep(sweep_from_json(j, "spell.json")).jobs)
      out.push_back(job.id);
    return out;
  };
  CHECK(ids("arithmetic", false) == ids("precision", false));
  const std::vector<std::string> on_axis = ids("arithmetic", true);
  CHECK(on_axis == ids("precision", true));
  REQUIRE(on_axis.size() == 2);
  CHECK(on_axis[1] == ids("precision", false)[0]);
  // double, the default, stays out of the id: the base experiment's own id.
  CHECK(on_axis[0] == ids("", false)[0]);
}

TEST_CASE("every published table's job ids are the ids its sweep file plans", "[sweep][ids]") {
  // results/published/<name>/table.csv against sweeps/<name>.json: a field added since (its
  // default written or not, in whatever mode) must leave them all as published. The class of
  // the pinned list above, over every published study (a search's table names combinations, not
  // jobs, and a stability sweep has no job ids: those are skipped by their missing column).
  namespace fs = std::filesystem;
  int tables = 0;
  for (const auto& entry :
       fs::directory_iterator(std::string(PLATOON_SOURCE_DIR) + "/results/published")) {
    const std::string name = entry.path().filename().string();
    const fs::path sweep = fs::path(PLATOON_SOURCE_DIR) / "sweeps" / (name + ".json");
    std::ifstream table(entry.path() / "table.csv");
    if (!table || !fs::exists(sweep)) continue;
    std::string header, line;
    std::getline(table, header);
    if (header.rfind("job_id,", 0) != 0) continue;
    std::set<std::string> published;
    while (std::getline(table, line)) published.insert(line.substr(0, line.find(',')));
    const SweepPlan plan = plan_sweep(load_sweep_file(sweep.string()));
    std::set<std::string> planned;
    for (const auto& job : plan.jobs) planned.insert(job.id);
    INFO(name << ": " << published.size() << " published ids, " << planned.size() << " planned");
    CHECK(planned == published);
    ++tables;
  }
  CHECK(tables >= 12);
}
