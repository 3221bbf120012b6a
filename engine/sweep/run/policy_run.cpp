#include "sweep/run/policy_run.h"

#include <algorithm>
#include <mutex>

#include "core/parallel.h"
#include "kernel/cross_entropy.h"
#include "sweep/cache/cache_layout.h"
#include "sweep/plan/sweep_plan.h"

namespace platoon {

namespace {

//! The samples [begin, end) one D0 asked for in a round, cut into pieces that end at block
//! boundaries: piece k is [max(begin, block_first(b0 + k)), min(end, block_first(b0 + k + 1))).
struct Ask {
  std::size_t point = 0;
  std::int64_t begin = 0, end = 0;
  std::int64_t first_block() const { return begin / kBlockSamples; }
  std::int64_t pieces() const { return blocks_for(end) - first_block(); }
};

}  // namespace

PolicyRun run_under_policy(const Experiment& e, const SamplePolicy& policy,
                           const RunControl& control) {
  const std::size_t m = e.D0_mps2.size();
  SweepJob job;
  job.experiment = e;
  std::vector<PointAssembly> points(m, PointAssembly(e.scenario.followers));
  std::vector<bool> open(m, true);
  // A cross_entropy proposal is tuned once per D0 here, before the rounds, its pilot on every
  // thread: simulate_block would otherwise run the pilot again in every block (the same
  // proposal, 40 pilots for 20,000 samples).
  std::vector<std::string> warnings;
  const std::vector<Scenario> tuned =
      tuned_scenarios(e, control.threads, control.cancel, &warnings);
  if (control.on_warning)
    for (const std::string& w : warnings) control.on_warning(w);
  for (;;) {
    std::vector<Ask> asks;
    std::vector<std::int64_t> ends;  // pieces of asks [0, i] together
    for (std::size_t p = 0; p < m; ++p) {
      if (!open[p]) continue;
      const std::int64_t done = points[p].done();
      const std::int64_t want = policy.samples_wanted(job, p, points[p]);
      if (want <= done) {
        open[p] = false;
        continue;
      }
      asks.push_back({p, done, want});
      ends.push_back((ends.empty() ? 0 : ends.back()) + asks.back().pieces());
    }
    if (asks.empty()) break;
    // Pieces are claimed in increasing order, D0 by D0, so few wait in an assembly for an
    // earlier one; tallies are exact, so the order they are merged in changes no bit.
    std::mutex merge_mutex;
    parallel_for(
        ends.back(), control.threads,
        [&](std::int64_t task) {
          const auto i = static_cast<std::size_t>(std::upper_bound(ends.begin(), ends.end(), task) -
                                                  ends.begin());
          const Ask& a = asks[i];
          const std::int64_t b = a.first_block() + task - (i ? ends[i - 1] : 0);
          const std::int64_t begin = std::max(a.begin, block_first(b));
          const std::int64_t end = std::min(a.end, block_first(b + 1));
          Tally t;
          try {
            t = simulate_block(tuned[a.point], e.D0_mps2[a.point], e.seed, begin, end - begin,
                               control, false)
                    .tally;
          } catch (const Cancelled&) {
            return;  // seen after the loop
          }
          std::lock_guard<std::mutex> lock(merge_mutex);
          points[a.point].add(begin, end, std::move(t));
          if (control.on_samples_done) control.on_samples_done(end - begin);
        },
        control.cancel);
    if (control.cancel && control.cancel->load()) throw Cancelled();
  }
  PolicyRun out;
  for (const PointAssembly& p : points) {
    out.tallies.push_back(p.tally());
    out.blocks.push_back(p.blocks());
  }
  return out;
}

}  // namespace platoon
