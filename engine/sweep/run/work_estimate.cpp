#include "sweep/run/work_estimate.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>

#include "core/parallel.h"
#include "core/pmf.h"
#include "io/provenance.h"
#include "kernel/simulate.h"
#include "sweep/cache/block_store.h"
#include "sweep/cache/cache_layout.h"
#include "sweep/cache/proposal_store.h"
#include "sweep/run/block_task.h"
#include "sweep/run/precision_target.h"
#include "sweep/run/stopwatch.h"
#include "sweep/run/work_list.h"

namespace platoon {

namespace {

//! Cached blocks read per job for its rate.
constexpr int kRateBlocks = 4;
//! Calibration: samples doubled from this up to one block, the size of a run's tasks (each call
//! pays the kernel's set-up once, as a block does), or until a call takes kCalibrationS; and the
//! budget for the whole sweep (past it, rates are scaled by sample_cost).
constexpr std::int64_t kFirstCalibrationSamples = 16;
constexpr double kCalibrationS = 0.05, kCalibrationBudgetS = 1.0;

//! Samples and wall seconds a block's provenance records (its parts, for an extended block).
void add_provenance(const nlohmann::json& p, std::int64_t& samples, double& seconds) {
  if (!p.is_object()) return;
  if (p.contains("parts") && p["parts"].is_array()) {
    for (const auto& part : p["parts"]) add_provenance(part, samples, seconds);
    return;
  }
  const auto s = p.find("samples");
  const auto w = p.find("wall_s");
  if (s == p.end() || w == p.end() || !s->is_array() || s->size() != 2 || !w->is_number()) return;
  if (!(*s)[0].is_number_integer() || !(*s)[1].is_number_integer()) return;
  samples += (*s)[1].get<std::int64_t>() - (*s)[0].get<std::int64_t>();
  seconds += w->get<double>();
}

//! The one-thread rate of this job's blocks in the cache computed on this host, or 0.
double cached_rate(const BlockStore& store, const SweepJob& job) {
  const std::string host = host_name();
  std::int64_t samples = 0;
  double seconds = 0;
  int read = 0;
  for (const double D0 : job.experiment.D0_mps2) {
    for (const std::int64_t b : store.present(job.id, D0)) {
      if (read >= kRateBlocks) break;
      std::string why;
      const std::optional<Block> block = store.find(job.id, job.unit, D0, b, &why);
      if (!block) continue;
      const auto h = block->provenance.find("host");
      const bool parts = block->provenance.contains("parts");
      if (!parts && (h == block->provenance.end() || *h != host)) continue;
      add_provenance(block->provenance, samples, seconds);
      ++read;
    }
    if (read >= kRateBlocks) break;
  }
  return samples > 0 && seconds > 0 ? static_cast<double>(samples) / seconds : 0;
}

//! The job's one-thread rate from a timed run of its first D0. A cross_entropy proposal is timed
//! with the true pmf instead (the same kernel): every timed run would otherwise tune its pilot
//! again, and the estimate would be the pilots' (2e5 s for rare_events' 35 min).
double calibrated_rate(const SweepJob& job, const std::atomic<bool>* cancel, double& spent_s) {
  Experiment e = job.experiment;
  if (e.scenario.sampling.tunes_proposal()) e.scenario.sampling = SamplingSpec{};
  RunControl control;
  control.threads = 1;
  control.cancel = cancel;
  for (std::int64_t n = kFirstCalibrationSamples;; n = std::min(2 * n, kBlockSamples)) {
    const auto t0 = std::chrono::steady_clock::now();
    simulate_block(e.scenario, e.D0_mps2.at(0), e.seed, 0, n, control, /*keep_samples=*/true);
    const double s = seconds_since(t0);
    spent_s += s;
    if (s >= kCalibrationS || n >= kBlockSamples) return s > 0 ? static_cast<double>(n) / s : 0;
  }
}

//! Jobs of one kind share a kernel path: single precision, or the ideal channel, or informed.
std::string kernel_kind(const Experiment& e) {
  const Scenario& s = e.scenario;
  if (s.precision == Precision::single_precision) return "single";
  const bool ideal =
      s.comms == CommsSpec{} && s.sensors == SensorSpec{} && s.vehicles == VehicleSpec{};
  return ideal ? "ideal" : "informed";
}

}  // namespace

WorkEstimate estimate_work(const SweepPlan& plan, const std::vector<std::size_t>& selected,
                           const std::filesystem::path& results_dir, bool force, int threads,
                           const std::atomic<bool>* cancel) {
  WorkEstimate w;
  w.threads = threads > 0 ? threads : hardware_threads();
  w.precision_target = plan.spec.precision.has_value();
  const BlockStore store = BlockStore::of_results(results_dir);
  const std::unique_ptr<SamplePolicy> policy = sample_policy_for(plan.spec);
  WorkList work(plan, selected, store, *policy, force, nullptr);
  work.set_cancel(cancel);  // a sweep of 100000 jobs lists 100000 cache folders
  const std::size_t tasks = work.plan_round();
  const WorkList::Queued q = work.queued();
  w.blocks_reused = static_cast<std::size_t>(work.counts().reused);
  w.blocks_to_extend = q.extensions;
  w.blocks_to_compute = tasks - q.extensions;
  w.samples_left = q.samples;
  w.samples_cached = work.merged_samples();
  const ProposalStore proposals = ProposalStore::of_results(results_dir);
  // What is left per job, from the queued ranges: taking the tasks one by one cost about 19 s
  // of CPU per (job, D0) at 2^40 samples (2.2e9 tasks), deaf to signals (issue 36).
  std::map<std::size_t, std::int64_t> left;  // plan index -> samples
  const std::vector<WorkList::QueuedPoint> queued_points = work.queued_points();
  for (const WorkList::QueuedPoint& qp : queued_points) {
    if (cancel && cancel->load(std::memory_order_relaxed)) throw Cancelled();
    left[qp.job] += qp.samples;
    const SweepJob& job = plan.jobs.at(qp.job);
    const Scenario& s = job.experiment.scenario;
    if (!s.sampling.tunes_proposal()) continue;
    std::string why;
    const int count = static_cast<int>(Pmf(s.decel).values().size());
    if (proposals.find(job.id, job.experiment.D0_mps2.at(qp.point), s.followers, count, &why))
      continue;
    ++w.proposals_to_tune;
    w.pilot_platoons_at_most += s.sampling.pilot_samples * s.sampling.pilot_rounds;
  }

  // Rates: the cache's, else a calibration within the budget, else scaled by sample_cost.
  std::map<std::string, std::vector<double>> seconds_per_cost;  // kernel kind -> measured
  for (const auto& [index, samples] : left) {
    if (cancel && cancel->load(std::memory_order_relaxed)) throw Cancelled();
    const SweepJob& job = plan.jobs.at(index);
    JobWork jw{index, samples, 0, RateSource::none};
    if (!force) jw.samples_per_s = cached_rate(store, job);
    if (jw.samples_per_s > 0) {
      jw.source = RateSource::cache;
    } else if (w.calibration_s < kCalibrationBudgetS) {
      jw.samples_per_s = calibrated_rate(job, cancel, w.calibration_s);
      if (jw.samples_per_s > 0) jw.source = RateSource::calibration;
    }
    if (jw.samples_per_s > 0)
      seconds_per_cost[kernel_kind(job.experiment)].push_back(
          1 / (jw.samples_per_s * sample_cost(job.experiment)));
    w.jobs.push_back(jw);
  }
  for (JobWork& jw : w.jobs) {
    if (jw.samples_per_s > 0) continue;
    const Experiment& e = plan.jobs.at(jw.job).experiment;
    auto it = seconds_per_cost.find(kernel_kind(e));
    if (it == seconds_per_cost.end()) it = seconds_per_cost.begin();
    if (it == seconds_per_cost.end()) continue;
    std::vector<double> v = it->second;
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    jw.samples_per_s = 1 / (v[v.size() / 2] * sample_cost(e));
    jw.source = RateSource::scaled;
  }

  // Seconds on one thread, then over the threads a run would use.
  double one_thread = 0, one_thread_at_most = 0;
  std::int64_t points = 0;
  for (const std::size_t i : selected) points += plan.jobs.at(i).experiment.D0_mps2.size();
  const std::int64_t cap = w.precision_target ? plan.spec.precision->max_samples : 0;
  w.samples_at_most = w.precision_target ? cap * points - w.samples_cached : w.samples_left;
  for (const JobWork& jw : w.jobs) {
    if (!(jw.samples_per_s > 0)) continue;
    one_thread += static_cast<double>(jw.samples_left) / jw.samples_per_s;
  }
  if (w.precision_target) {
    // Every point to the cap, at each job's rate (jobs without work now cannot grow later).
    for (const JobWork& jw : w.jobs) {
      if (!(jw.samples_per_s > 0)) continue;
      const SweepJob& job = plan.jobs.at(jw.job);
      one_thread_at_most +=
          static_cast<double>(cap * static_cast<std::int64_t>(job.experiment.D0_mps2.size())) /
          jw.samples_per_s;
    }
  } else {
    one_thread_at_most = one_thread;
  }
  const double parallel = static_cast<double>(
      std::max<std::size_t>(1, std::min<std::size_t>(static_cast<std::size_t>(w.threads), tasks)));
  w.seconds_left = one_thread / parallel;
  w.seconds_at_most = one_thread_at_most / static_cast<double>(std::max(1, w.threads));
  return w;
}

std::string describe_work(const WorkEstimate& w) {
  std::string out = fmt::format(
      "after the cache: {} block(s) reused ({} samples), {} to compute, {} to extend: {} samples "
      "left{}\n",
      w.blocks_reused, w.samples_cached, w.blocks_to_compute, w.blocks_to_extend, w.samples_left,
      w.precision_target ? " in the first round (one block per open point)" : "");
  if (w.precision_target)
    out += fmt::format(
        "a precision target: later rounds add blocks until each point is precise enough, at most "
        "{} samples in all (every point at max_samples){}\n",
        w.samples_at_most,
        w.pilot_platoons_at_most > 0
            ? fmt::format(", + at most {} cross-entropy pilot platoons", w.pilot_platoons_at_most)
            : std::string());
  if (w.samples_left == 0) return out + "estimated time: nothing to compute\n";
  std::size_t from[4] = {};
  for (const JobWork& jw : w.jobs) ++from[static_cast<int>(jw.source)];
  std::string sources;
  const auto add = [&](std::size_t n, const std::string& what) {
    if (n) sources += fmt::format("{}{} job(s) {}", sources.empty() ? "" : ", ", n, what);
  };
  add(from[static_cast<int>(RateSource::cache)], "from their blocks in the cache");
  add(from[static_cast<int>(RateSource::calibration)],
      fmt::format("from a timed calibration ({:.2f} s)", w.calibration_s));
  add(from[static_cast<int>(RateSource::scaled)],
      "scaled from a calibrated job by their cost per sample");
  add(from[static_cast<int>(RateSource::none)], "without a rate (not counted)");
  const std::string seconds = fmt::format("{:.3g} s", w.seconds_left);
  if (w.precision_target)
    out += fmt::format(
        "estimated time: at least {} (the first round), at most {:.3g} s, at {} "
        "thread(s); kernel rates: {}\n",
        seconds, w.seconds_at_most, w.threads, sources);
  else
    out += fmt::format("estimated time: {} at {} thread(s); kernel rates: {}\n", seconds, w.threads,
                       sources);
  if (w.proposals_to_tune > 0)
    out += fmt::format(
        "not in that time: {} cross-entropy proposal(s) to tune first, at most {} pilot platoons "
        "on the scalar reference (each tuning is logged as it ends)\n",
        w.proposals_to_tune, w.pilot_platoons_at_most);
  return out;
}

}  // namespace platoon
