#include "sweep/run/block_task.h"

#include <memory>
#include <new>

#include "io/provenance.h"
#include "kernel/cross_entropy.h"
#include "sweep/cache/proposal_store.h"

namespace platoon {

double sample_cost(const Experiment& e) {
  const Scenario& s = e.scenario;
  double terms = 0;
  for (int i = 1; i <= s.followers; ++i) terms += s.terms_for(i) + 1;
  return terms * static_cast<double>(s.steps());
}

std::string task_failure_text(const std::exception& e) {
  if (dynamic_cast<const std::bad_alloc*>(&e))
    return "out of memory (std::bad_alloc) while computing the block: the job needs more memory "
           "than this process may use";
  return e.what();
}

ComputedBlock compute_block_task(const SweepPlan& plan, const BlockTask& task,
                                 const RunControl& control, ProposalStore* proposals) {
  const SweepJob& job = plan.jobs.at(task.job);
  const Experiment& e = job.experiment;
  RunInfo info = start_run(e.seed, 1);
  ComputedBlock out;
  // A cross_entropy proposal is read from the cache or tuned once there; without a store, tuned
  // once per (job, D0) in this process (every process tunes the same one: kernel/cross_entropy.h).
  const double D0 = e.D0_mps2.at(task.point);
  const Scenario s = proposals ? proposals->tuned(job.id, e.scenario, D0, e.seed,
                                                  control.pilot_threads, control.cancel)
                               : tuned_scenario_cached(job.id, e.scenario, D0, e.seed,
                                                       control.cancel);
  if (e.scenario.sampling.tunes_proposal()) out.proposal = proposal_fingerprint(s.sampling.table);
  out.outcome =
      simulate_block(s, D0, e.seed, task.begin(), task.samples(), control, /*keep_samples=*/true);
  finish_run(info);
  out.provenance = provenance_to_json(info);
  out.provenance["samples"] = {task.begin(), task.begin() + task.samples()};
  return out;
}

std::function<ComputedBlock(const SweepPlan&, const BlockTask&, const RunControl&)>
cached_block_compute(const std::filesystem::path& results_dir) {
  return cached_block_compute(
      std::make_shared<ProposalStore>(ProposalStore::of_results(results_dir)));
}

std::function<ComputedBlock(const SweepPlan&, const BlockTask&, const RunControl&)>
cached_block_compute(std::shared_ptr<ProposalStore> store) {
  return [store](const SweepPlan& plan, const BlockTask& task, const RunControl& control) {
    return compute_block_task(plan, task, control, store.get());
  };
}

}  // namespace platoon
