#include "sweep/run/block_task.h"

#include <new>

#include "io/provenance.h"
#include "kernel/cross_entropy.h"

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
                                 const RunControl& control) {
  const SweepJob& job = plan.jobs.at(task.job);
  const Experiment& e = job.experiment;
  RunInfo info = start_run(e.seed, 1);
  ComputedBlock out;
  // A cross_entropy proposal is tuned once per (job, D0) in this process (every process tunes
  // the same one: kernel/cross_entropy.h).
  const double D0 = e.D0_mps2.at(task.point);
  const Scenario s = tuned_scenario_cached(job.id, e.scenario, D0, e.seed);
  out.outcome = simulate_block(s, D0, e.seed, task.begin(),
                               task.samples(), control, /*keep_samples=*/true);
  finish_run(info);
  out.provenance = provenance_to_json(info);
  out.provenance["samples"] = {task.begin(), task.begin() + task.samples()};
  return out;
}

}  // namespace platoon
