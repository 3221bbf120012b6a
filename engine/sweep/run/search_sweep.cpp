#include "sweep/run/search_sweep.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <set>
#include <stdexcept>

#include "io/experiment_json.h"
#include "model/burst_spelling.h"
#include "model/enumeration.h"
#include "model/validate.h"
#include "sweep/plan/job_id.h"
#include "sweep/run/threshold_target.h"
#include "sweep/spec/json_path.h"
#include "sweep/sweep_log.h"

namespace platoon {

namespace {

//! Per probe job and point, the targets that read it: the point runs until each is closed.
class ProbePolicy final : public SamplePolicy {
 public:
  explicit ProbePolicy(std::vector<std::vector<std::vector<ThresholdSpec>>> targets)
      : targets_(std::move(targets)) {}
  std::int64_t samples_wanted(const SweepJob& job, std::size_t point,
                              const PointAssembly& so_far) const override {
    std::int64_t want = so_far.done();
    const std::vector<BlockSums> blocks = so_far.blocks();
    for (const ThresholdSpec& t : targets_.at(job.index).at(point))
      want = std::max(want, threshold_samples_wanted(t, so_far.done(), blocks));
    return want;
  }

 private:
  std::vector<std::vector<std::vector<ThresholdSpec>>> targets_;  //!< [job][point]
};

//! A probe wanted in a round: which case, and its target.
struct Request {
  std::size_t case_index = 0;
  ThresholdSpec target;
};

}  // namespace

SweepJob search_probe_job(const SweepSpec& spec, const SearchSpec& search, const SweepJob& combo,
                          double value, const std::vector<double>& D0, std::int64_t samples,
                          bool crude) {
  nlohmann::json doc = combo.canonical;
  set_path(doc, search.field, value);
  if (crude) doc["sampling"] = {{"method", "crude"}};
  doc["D0"] = D0;
  doc["samples"] = samples;
  SweepJob job;
  try {
    job.experiment = experiment_from_json(doc, spec.where);
    resolve_burst_spelling(job.experiment, spec.where);
    resolve_enumeration(job.experiment);
    validate(job.experiment, spec.where);
  } catch (const FieldError& e) {
    throw FieldError(search.origin + ".values", spec.where,
                     fmt::format("{}: {} = {:g} in job {} ({}): {}", search.origin, search.field,
                                 value, combo.index, combo.label(), e.detail()));
  }
  job.canonical = experiment_to_json(job.experiment);
  job.unit = without_negative_zeros(unit_identity_json(job.experiment));
  job.id = unit_id(job.experiment);
  job.varying = combo.varying;
  job.varying[search.field] = value;
  return job;
}

std::vector<SearchCase> plan_search_cases(const SweepPlan& plan) {
  std::vector<SearchCase> out;
  for (std::size_t s = 0; s < plan.spec.searches.size(); ++s) {
    const SearchSpec& search = plan.spec.searches[s];
    for (const SweepJob& combo : plan.jobs) {
      const std::vector<double>& D0 = combo.experiment.D0_mps2;
      std::map<std::string, double> seen;  // probe id -> grid value
      for (const double v : search.grid) {
        const SweepJob probe =
            search_probe_job(plan.spec, search, combo, v, D0, search.threshold.max_samples);
        const auto [it, fresh] = seen.emplace(probe.id, v);
        if (!fresh)
          throw FieldError(
              search.origin + ".values", plan.spec.where,
              fmt::format("{}: {} = {:g} and {:g} are the same experiment in job {} ({}): the "
                          "field is not used there (vehicles.penetration, say, needs "
                          "vehicles.connected = \"penetration\"), so the search has nothing "
                          "to find",
                          search.origin, search.field, it->second, v, combo.index, combo.label()));
      }
      for (std::size_t d = 0; d < D0.size(); ++d) {
        SearchCase c;
        c.search = s;
        c.job = combo.index;
        c.D0_index = d;
        c.D0 = D0[d];
        out.push_back(std::move(c));
      }
    }
  }
  return out;
}

SearchSweepRun run_search_sweep(const SweepPlan& plan, std::vector<SearchCase> cases,
                                const SweepRunOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const SweepSpec& spec = plan.spec;
  SearchSweepRun run;
  std::set<std::pair<std::string, double>> piloted;  // (probe id, D0) whose pilot is counted
  std::vector<GridBisection> bisections;
  for (const SearchCase& c : cases) {
    const SearchSpec& s = spec.searches.at(c.search);
    bisections.emplace_back(s.grid, s.want, s.threshold);
  }
  for (;;) {
    // This round's probes, one job per experiment (by id) over the D0 values asked of it, in
    // the order of the cases: (search, combination, D0).
    SweepPlan round;
    round.spec = spec;
    std::map<std::string, std::size_t> job_of;                // id -> index in round
    std::vector<std::vector<std::vector<Request>>> requests;  // [job][point]
    for (std::size_t k = 0; k < cases.size(); ++k) {
      if (bisections[k].done()) continue;
      const SearchCase& c = cases[k];
      const SearchSpec& s = spec.searches[c.search];
      const double value = s.grid[bisections[k].next()];
      SweepJob job = search_probe_job(spec, s, plan.jobs.at(c.job), value, {c.D0},
                                      s.threshold.max_samples, bisections[k].next_crude());
      auto [it, fresh] = job_of.emplace(job.id, round.jobs.size());
      if (fresh) {
        job.index = round.jobs.size();
        job.experiment.D0_mps2.clear();
        round.jobs.push_back(std::move(job));
        requests.emplace_back();
      }
      SweepJob& j = round.jobs[it->second];
      auto& D0 = j.experiment.D0_mps2;
      std::size_t p = std::find(D0.begin(), D0.end(), c.D0) - D0.begin();
      if (p == D0.size()) {
        D0.push_back(c.D0);
        requests[it->second].emplace_back();
      }
      j.experiment.samples = std::max(j.experiment.samples, s.threshold.max_samples);
      requests[it->second][p].push_back({k, bisections[k].probe()});
    }
    if (round.jobs.empty()) break;
    std::vector<std::vector<std::vector<ThresholdSpec>>> targets(round.jobs.size());
    for (std::size_t j = 0; j < round.jobs.size(); ++j) {
      SweepJob& job = round.jobs[j];
      job.canonical = experiment_to_json(job.experiment);
      for (const auto& point : requests[j]) {
        targets[j].emplace_back();
        for (const Request& r : point) targets[j].back().push_back(r.target);
      }
    }
    ++run.rounds;
    run.probe_jobs += round.jobs.size();
    sweep_log().info("search round {}: {} probe job(s), {} probe(s)", run.rounds, round.jobs.size(),
                     std::count_if(bisections.begin(), bisections.end(),
                                   [](const GridBisection& b) { return !b.done(); }));
    const ProbePolicy policy(std::move(targets));
    SweepRunOptions o = options;
    o.policy = &policy;
    o.only.clear();
    const SweepRunSummary summary = run_sweep(round, o);
    if (!summary.failures.empty()) {
      const JobFailure& f = summary.failures.front();
      const SweepJob& job = round.jobs.at(f.index);
      throw std::runtime_error(
          fmt::format("search probe {} ({}) failed: {}", job.id, job.label(), f.message));
    }
    run.blocks += summary.blocks;
    std::vector<const JobRecord*> record_of(round.jobs.size(), nullptr);
    for (const JobRecord& r : summary.records) record_of.at(r.index) = &r;
    // Each probe experiment's pilot, once per (id, D0) over the rounds (a rerun reads it back).
    for (std::size_t j = 0; j < round.jobs.size(); ++j)
      for (std::size_t p = 0; p < record_of.at(j)->tallies.size(); ++p) {
        const Tally& t = record_of.at(j)->tallies[p];
        if (t.weighted.on &&
            piloted.insert({round.jobs[j].id, round.jobs[j].experiment.D0_mps2.at(p)}).second)
          run.pilot_platoons += t.weighted.pilot_samples;
      }
    for (std::size_t j = 0; j < round.jobs.size(); ++j)
      for (std::size_t p = 0; p < requests[j].size(); ++p)
        for (const Request& r : requests[j][p]) {
          const ThresholdPoint point = threshold_stop(r.target, record_of.at(j)->block_sums.at(p));
          run.samples_used += point.samples;
          cases[r.case_index].probe_ids.push_back(round.jobs[j].id);
          bisections[r.case_index].record(point);
        }
  }
  for (std::size_t k = 0; k < cases.size(); ++k) cases[k].result = bisections[k].result();
  run.cases = std::move(cases);
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return run;
}

}  // namespace platoon
