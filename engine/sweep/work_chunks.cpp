#include "sweep/work_chunks.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <numeric>
#include <stdexcept>

namespace platoon {

std::int64_t resolve_chunk_samples(std::int64_t requested) {
  if (requested >= 1) return requested;
  const char* v = std::getenv("PLATOON_CHUNK_SAMPLES");
  if (!v || !*v) return kDefaultChunkSamples;
  char* end = nullptr;
  const long long x = std::strtoll(v, &end, 10);
  if (*end != '\0' || x < 1)
    throw std::invalid_argument(
        fmt::format("PLATOON_CHUNK_SAMPLES = {}: expected a whole number >= 1", v));
  return x;
}

double job_cost(const Experiment& e) {
  const Scenario& s = e.scenario;
  double terms = 0;
  for (int i = 1; i <= s.followers; ++i) terms += s.terms_for(i) + 1;
  return static_cast<double>(e.samples) * static_cast<double>(e.D0_mps2.size()) * terms *
         static_cast<double>(s.steps());
}

std::size_t chunk_count(const Experiment& e, std::int64_t chunk_samples) {
  if (chunk_samples < 1) throw std::invalid_argument("chunk_samples must be >= 1");
  return static_cast<std::size_t>((e.samples + chunk_samples - 1) / chunk_samples);
}

std::vector<WorkChunk> plan_chunks(const SweepPlan& plan, const std::vector<std::size_t>& jobs,
                                   std::int64_t chunk_samples) {
  if (chunk_samples < 1) throw std::invalid_argument("chunk_samples must be >= 1");
  std::vector<std::size_t> order(jobs);
  std::vector<double> cost(plan.jobs.size(), 0.0);
  for (const std::size_t j : order) cost.at(j) = job_cost(plan.jobs.at(j).experiment);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return cost[a] > cost[b]; });
  std::vector<WorkChunk> out;
  for (const std::size_t j : order) {
    const std::int64_t n = plan.jobs[j].experiment.samples;
    std::size_t part = 0;
    for (std::int64_t first = 0; first < n; first += chunk_samples)
      out.push_back({j, part++, first, std::min(chunk_samples, n - first)});
  }
  return out;
}

ChunkAssembler::ChunkAssembler(std::size_t parts, std::size_t D0_count, int followers)
    : parts_(parts), merged_(D0_count, Tally(followers)) {}

void ChunkAssembler::add(std::size_t part, std::vector<Tally> tallies) {
  if (part >= parts_ || part < next_ || early_.count(part))
    throw std::logic_error(
        fmt::format("chunk part {} of {} arrived twice or out of range", part, parts_));
  if (tallies.size() != merged_.size())
    throw std::logic_error(fmt::format("chunk part {} has {} tallies for {} D0 values", part,
                                       tallies.size(), merged_.size()));
  early_.emplace(part, std::move(tallies));
  for (auto it = early_.find(next_); it != early_.end(); it = early_.find(next_)) {
    for (std::size_t k = 0; k < merged_.size(); ++k) merged_[k].merge(it->second[k]);
    early_.erase(it);
    ++next_;
  }
}

const std::vector<Tally>& ChunkAssembler::tallies() const {
  if (!complete()) throw std::logic_error("ChunkAssembler: job not complete");
  return merged_;
}

}  // namespace platoon
