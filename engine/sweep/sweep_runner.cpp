#include "sweep/sweep_runner.h"

#include <fmt/format.h>

#include <chrono>
#include <map>
#include <numeric>

#include "io/provenance.h"
#include "model/validate.h"
#include "sweep/sweep_log.h"

namespace platoon {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::int64_t job_samples(const SweepJob& job) {
  return job.experiment.samples * static_cast<std::int64_t>(job.experiment.D0_mps2.size());
}

bool cancelled(const SweepRunOptions& o) {
  return o.cancel && o.cancel->load();
}

//! One warning per distinct sentence of validate.h's warnings(), with the number of jobs it
//! concerns.
void log_experiment_warnings(const SweepPlan& plan, const std::vector<std::size_t>& selected) {
  std::map<std::string, std::size_t> counts;
  std::vector<std::string> order;
  for (const std::size_t i : selected)
    for (const auto& w : warnings(plan.jobs[i].experiment))
      if (counts[w]++ == 0) order.push_back(w);
  for (const auto& w : order) sweep_log().warn("{} ({} job(s))", w, counts[w]);
}

void log_stability(const SweepPlan& plan, const std::vector<std::size_t>& selected) {
  for (const std::size_t i : selected) {
    const SweepJob& job = plan.jobs[i];
    const JobStability st = job_stability(job.experiment);
    if (!st.applicable || st.inside) continue;
    const Scenario& s = job.experiment.scenario;
    sweep_log().warn(
        "job {} ({}, {}): gains (ka, kv, kp) = ({}, {}, {}) lie outside the string-stability "
        "region for r = "
        "{} (hw = {} s, tau0 = {} s; {:.4f} <= 1 and {:.4f} >= 1 needed{}); running anyway: the "
        "region is "
        "a sufficient condition",
        job.index, job.label(), job.id, s.ka, s.kv, s.kp, s.r, s.hw_s, s.tau0_s, st.lhs1, st.lhs2,
        st.region_nonempty ? "" : ", and the region is empty");
  }
}

}  // namespace

void log_sweep_warnings(const SweepPlan& plan, const std::vector<std::size_t>& selected) {
  log_experiment_warnings(plan, selected);
  log_stability(plan, selected);
}

std::vector<Tally> run_job_range(const SweepJob& job, std::int64_t first, std::int64_t count,
                                 const RunControl& control) {
  return simulate_range(job.experiment, first, count, control);
}

SweepRunSummary run_sweep(const SweepPlan& plan, const SweepRunOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::size_t> selected = options.only;
  if (selected.empty()) {
    selected.resize(plan.jobs.size());
    std::iota(selected.begin(), selected.end(), std::size_t{0});
  }
  const ResultLayout layout{options.results_dir, plan.spec.name};
  layout.prepare();
  log_sweep_warnings(plan, selected);

  // Look up every selected job first, so progress knows the work left.
  SweepRunSummary summary;
  std::vector<std::optional<JobRecord>> found(selected.size());
  std::vector<std::size_t> to_run;
  std::int64_t samples_to_run = 0;
  for (std::size_t k = 0; k < selected.size(); ++k) {
    const SweepJob& job = plan.jobs.at(selected[k]);
    if (!options.force) found[k] = find_job_result(layout, job);
    if (!found[k]) {
      to_run.push_back(k);
      samples_to_run += job_samples(job);
    }
  }
  const std::size_t reused = selected.size() - to_run.size();
  sweep_log().info("sweep {}: {} job(s), {} to run, {} already done{}", plan.spec.name,
                   selected.size(), to_run.size(), reused,
                   options.force ? " (--force: all rerun)" : "");

  if (options.progress) options.progress->begin(to_run.size(), samples_to_run);
  RunControl control;
  control.threads = options.threads;
  control.cancel = options.cancel;
  if (options.progress)
    control.on_samples_done = [p = options.progress](std::int64_t n) { p->samples_done(n); };
  for (std::size_t r = 0; r < to_run.size(); ++r) {
    if (cancelled(options)) throw Cancelled();
    const std::size_t k = to_run[r];
    const SweepJob& job = plan.jobs[selected[k]];
    if (options.progress) options.progress->job_begin(job, r, to_run.size());
    const auto tj = std::chrono::steady_clock::now();
    RunInfo info = start_run(job.experiment.seed, options.threads);
    std::vector<Tally> tallies = simulate(job.experiment, control);
    finish_run(info);
    const nlohmann::json doc = job_document(job, tallies, info);
    store_job_result(layout, job, doc);
    JobRecord rec;
    rec.index = job.index;
    rec.tallies = std::move(tallies);
    rec.stability = job_stability(job.experiment);
    rec.provenance = doc.at("provenance");
    found[k] = std::move(rec);
    summary.samples_computed += job_samples(job);
    if (options.progress) options.progress->job_end(job, r, to_run.size(), seconds_since(tj));
  }
  if (options.progress) options.progress->end();
  for (auto& f : found) summary.records.push_back(std::move(*f));
  summary.computed = to_run.size();
  summary.reused = reused;
  summary.wall_s = seconds_since(t0);
  return summary;
}

}  // namespace platoon
