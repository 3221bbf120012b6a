#include "sweep/run/stopwatch.h"
#include "sweep/run/sweep_runner.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <map>

#include "core/parallel.h"
#include "model/validate.h"
#include "sweep/cache/block_store.h"
#include "sweep/cache/cache_layout.h"
#include "sweep/cache/proposal_store.h"
#include "sweep/plan/job_stability.h"
#include "sweep/run/precision_target.h"
#include "sweep/sweep_log.h"

namespace platoon {

namespace {

bool cancelled(const std::atomic<bool>* cancel) {
  return cancel && cancel->load();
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
        "region for r = {} (hw = {} s, tau0 = {} s; {:.4f} <= 1 and {:.4f} >= 1 needed{}); running "
        "anyway: the region is a sufficient condition",
        job.index, job.label(), job.id, s.ka, s.kv, s.kp, s.r, s.hw_s, s.tau0_s, st.lhs1, st.lhs2,
        st.region_nonempty ? "" : ", and the region is empty");
  }
}

//! Reads or tunes every cross_entropy proposal the round's queued blocks need, one (job, D0) at a
//! time with its pilot on every thread. Left to the blocks, one thread would run each pilot while
//! the others waited for it (ProposalStore::tuned's call_once). The same proposals either way.
void tune_round_proposals(const SweepPlan& plan, const WorkList& work, ProposalStore& proposals,
                          int threads, const std::atomic<bool>* cancel) {
  for (const WorkList::QueuedPoint& q : work.queued_points()) {
    const SweepJob& job = plan.jobs.at(q.job);
    const Experiment& e = job.experiment;
    try {
      proposals.tuned(job.id, e.scenario, e.D0_mps2.at(q.point), e.seed, threads, cancel);
    } catch (const Cancelled&) {
      throw;
    } catch (const std::exception&) {
      // Left to the job's blocks: they tune again, and a failure there fails this job only,
      // with its message, as it did before this phase.
    }
  }
}

//! One round: workers pull tasks until none is left, each computed on its thread.
void compute_round(const SweepPlan& plan, WorkList& work, const SweepRunOptions& options,
                   std::size_t tasks) {
  RunControl control;
  control.threads = 1;
  control.cancel = options.cancel;
  const int threads = options.threads > 0 ? options.threads : hardware_threads();
  BlockCompute compute = options.compute;
  if (!compute) {
    auto proposals =
        std::make_shared<ProposalStore>(ProposalStore::of_results(options.results_dir));
    tune_round_proposals(plan, work, *proposals, threads, options.cancel);
    compute = cached_block_compute(proposals);
  }
  const auto workers = std::min<std::int64_t>(threads, static_cast<std::int64_t>(tasks));
  parallel_for(
      workers, threads,
      [&](std::int64_t) {
        while (const std::optional<BlockTask> task = work.take()) {
          if (cancelled(options.cancel)) return;
          ComputedBlock block;
          try {
            block = compute(plan, *task, control);
          } catch (const Cancelled&) {
            return;
          } catch (const std::exception& e) {
            work.fail(*task, task_failure_text(e));  // this job only: the others go on
            continue;
          }
          try {
            work.complete(*task, std::move(block));
          } catch (...) {
            work.abort();  // a block that cannot be stored stops the run
            throw;
          }
        }
      },
      options.cancel);
  if (cancelled(options.cancel)) throw Cancelled();
}

}  // namespace

void log_sweep_warnings(const SweepPlan& plan, const std::vector<std::size_t>& selected) {
  log_experiment_warnings(plan, selected);
  log_stability(plan, selected);
}

void log_work_plan(const SweepPlan& plan, std::size_t jobs, const WorkList& work, bool force,
                   const std::string& suffix) {
  const WorkList::Queued q = work.queued();
  const std::size_t D0 = plan.jobs.empty() ? 0 : plan.jobs[0].experiment.D0_mps2.size();
  sweep_log().info(
      "sweep {}: {} job(s) x {} D0 value(s), blocks of {} samples: {} reused, {} to extend, {} to "
      "compute ({} samples){}{}",
      plan.spec.name, jobs, D0, kBlockSamples, work.counts().reused, q.extensions,
      q.tasks - q.extensions, q.samples, force ? " (--force: the cache is not read)" : "", suffix);
}

void stamp_records(SweepRunSummary& summary, const RunInfo& info, const nlohmann::json& extra) {
  nlohmann::json base = provenance_to_json(info);
  for (auto it = extra.begin(); it != extra.end(); ++it) base[it.key()] = *it;
  for (JobRecord& rec : summary.records) rec.provenance = base;
}

SweepRunSummary run_sweep(const SweepPlan& plan, const SweepRunOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<std::size_t> selected = selected_jobs(plan, options.only);
  log_sweep_warnings(plan, selected);
  const BlockStore store = BlockStore::of_results(options.results_dir);
  const std::unique_ptr<SamplePolicy> own = sample_policy_for(plan.spec);
  const SamplePolicy& policy = options.policy ? *options.policy : *own;
  RunInfo info = start_run(plan.spec.base.value("seed", std::uint64_t{0}), options.threads);
  WorkList work(plan, selected, store, policy, options.force, options.progress);
  work.set_cancel(options.cancel);
  for (bool first = true;; first = false) {
    const std::size_t tasks = work.plan_round();
    if (first) {
      log_work_plan(plan, selected.size(), work, options.force,
                    plan.spec.precision   ? "; a precision target: the first block of each point, "
                                            "more follow until each is precise enough"
                    : plan.spec.threshold ? "; a threshold target: the first block of each point, "
                                            "more follow until each is decided"
                                          : "");
      if (options.progress) options.progress->begin(tasks, work.queued().samples);
    } else if (tasks > 0 && options.progress) {
      options.progress->more(tasks, work.queued().samples);
    }
    if (tasks == 0) break;
    compute_round(plan, work, options, tasks);
  }
  if (options.progress) options.progress->end();
  finish_run(info);
  SweepRunSummary summary = work.summary();
  stamp_records(summary, info);
  summary.wall_s = seconds_since(t0);
  return summary;
}

}  // namespace platoon
