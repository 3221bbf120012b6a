#include "kernel/simulate.h"

#include <algorithm>
#include <mutex>

#include "core/parallel.h"
#include "kernel/batch_kernel.h"
#include "kernel/cross_entropy.h"

namespace platoon {

BlockOutcome simulate_block(const Scenario& s, double D0_mps2, std::uint64_t seed,
                            std::int64_t first, std::int64_t count, const RunControl& control,
                            bool keep_samples) {
  const int lanes = std::max(1, control.lanes);
  // A cross_entropy proposal is tuned here when the caller has not (simulate_range, a sweep's
  // blocks): the same proposal either way, only the pilot's time differs.
  const bool tune = s.sampling.tunes_proposal();
  std::vector<std::string> warnings;
  const Scenario tuned = tune ? tuned_scenario(s, D0_mps2, seed, std::max(1, control.pilot_threads),
                                               control.cancel, &warnings)
                              : Scenario{};
  if (control.on_warning)
    for (const std::string& w : warnings) control.on_warning(w);
  BatchKernel kernel(tune ? tuned : s, D0_mps2, seed, lanes);
  kernel.set_cancel(control.cancel);
  BlockOutcome out{Tally(s.followers), {}};
  if (keep_samples) out.samples.reserve(static_cast<std::size_t>(std::max<std::int64_t>(count, 0)));
  for (std::int64_t b = first; b < first + count; b += lanes) {
    if (control.cancel && control.cancel->load(std::memory_order_relaxed)) throw Cancelled();
    const int n = static_cast<int>(std::min<std::int64_t>(lanes, first + count - b));
    if (!kernel.run(static_cast<std::uint64_t>(b), n)) throw Cancelled();
    kernel.add_to(out.tally, keep_samples ? &out.samples : nullptr);
  }
  // An exact enumeration is the kernel's importance tally of the uniform proposal
  // (model/enumeration.h); the tally says so, for its standard errors (stats/metrics.h).
  if (s.sampling.exact() && out.tally.weighted.on) out.tally.weighted.exact = true;
  return out;
}

std::vector<Tally> simulate_range(const Experiment& e, std::int64_t first, std::int64_t count,
                                  const RunControl& control) {
  const Scenario& s = e.scenario;
  const std::int64_t chunk = std::max<std::int64_t>(1, control.chunk_samples);
  const std::int64_t chunks = count > 0 ? (count + chunk - 1) / chunk : 0;
  const std::int64_t points = static_cast<std::int64_t>(e.D0_mps2.size());
  std::vector<Tally> out(static_cast<std::size_t>(points), Tally(s.followers));
  std::mutex merge_mutex;
  // Every D0's proposal tuned once, before its chunks (kernel/cross_entropy.h).
  std::vector<std::string> warnings;
  const std::vector<Scenario> tuned =
      tuned_scenarios(e, control.threads, control.cancel, &warnings);
  if (control.on_warning)
    for (const std::string& w : warnings) control.on_warning(w);

  // One pool of (D0, chunk) tasks. Each task tallies its chunk, then adds it to its D0's total:
  // tallies are exact sums, so neither the split nor the order in which tasks finish changes a
  // bit, and memory stays one tally per thread and per D0 whatever n is.
  parallel_for(
      points * chunks, control.threads,
      [&](std::int64_t task) {
        const std::int64_t point = task / chunks, c = task % chunks;
        const std::int64_t begin = first + c * chunk;
        const std::int64_t end = std::min(first + count, begin + chunk);
        Tally t;
        try {
          t = simulate_block(tuned[static_cast<std::size_t>(point)], e.D0_mps2[point], e.seed,
                             begin, end - begin, control, false)
                  .tally;
        } catch (const Cancelled&) {
          return;  // seen after the loop
        }
        std::lock_guard<std::mutex> lock(merge_mutex);
        out[point].merge(t);
        if (control.on_samples_done) control.on_samples_done(end - begin);
      },
      control.cancel);
  if (control.cancel && control.cancel->load()) throw Cancelled();
  return out;
}

std::vector<Tally> simulate(const Experiment& e, const RunControl& control) {
  return simulate_range(e, 0, e.samples, control);
}

Tally simulate(const Scenario& s, double D0_mps2, std::uint64_t seed, std::int64_t first,
               std::int64_t count, const RunControl& control) {
  Experiment e;
  e.scenario = s;
  e.D0_mps2 = {D0_mps2};
  e.seed = seed;
  e.samples = first + count;
  return simulate_range(e, first, count, control).front();
}

}  // namespace platoon
