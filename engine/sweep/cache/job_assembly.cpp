#include "sweep/cache/job_assembly.h"

#include <fmt/format.h>

#include <stdexcept>

#include "sweep/cache/cache_layout.h"

namespace platoon {

void PointAssembly::add(std::int64_t begin, std::int64_t end, Tally tally) {
  if (begin < done_ || end <= begin)
    throw std::logic_error(
        fmt::format("samples {}..{} arrived after {} were merged", begin, end, done_));
  const auto next = early_.lower_bound(begin);
  if ((next != early_.end() && next->first < end) ||
      (next != early_.begin() && std::prev(next)->second.first > begin))
    throw std::logic_error(fmt::format("samples {}..{} overlap a range already in", begin, end));
  const auto b = static_cast<std::size_t>(begin / kBlockSamples);
  if ((end - 1) / kBlockSamples != begin / kBlockSamples)
    throw std::logic_error(fmt::format("samples {}..{} cross a block boundary", begin, end));
  if (block_sums_.size() <= b) block_sums_.resize(b + 1);
  block_sums_[b].add(tally);
  early_.emplace(begin, std::make_pair(end, std::move(tally)));
  for (auto it = early_.find(done_); it != early_.end(); it = early_.find(done_)) {
    merged_.merge(it->second.second);
    done_ = it->second.first;
    early_.erase(it);
  }
}

std::vector<BlockSums> PointAssembly::blocks() const {
  const auto merged = static_cast<std::size_t>(blocks_for(done_));
  std::vector<BlockSums> out(block_sums_.begin(),
                             block_sums_.begin() + std::min(merged, block_sums_.size()));
  // A range of the last listed block that waits for an earlier one is counted in it already: the
  // work list reads the blocks only when nothing waits (sample_policy.h).
  return out;
}

void BlockSums::add(const Tally& t) {
  add_count_sums(*this, t);
  const WeightedTally& w = t.weighted;
  if (!w.on) return;  // crude sampling of any collision
  event_samples += w.event_samples;
  if (w.proposal.empty()) {  // crude sampling of a narrower event: every weight is 1
    narrow_event = true;
    return;
  }
  weighted = true;
  each_weighted_sum([&](auto member, auto of) { (this->*member).merge(*of(w)); });
}

void BlockSums::add(const BlockSums& o) {
  add_count_sums(*this, o);
  event_samples += o.event_samples;
  weighted = weighted || o.weighted;
  narrow_event = narrow_event || o.narrow_event;
  each_weighted_sum([&](auto member, auto /*of*/) { (this->*member).merge(o.*member); });
}

BlockSums sum_blocks(const std::vector<BlockSums>& blocks) {
  BlockSums total;
  for (const BlockSums& b : blocks) total.add(b);
  return total;
}

BlockCounts& BlockCounts::operator+=(const BlockCounts& o) {
  reused += o.reused;
  computed += o.computed;
  extended += o.extended;
  samples_computed += o.samples_computed;
  return *this;
}

std::vector<SampleRecord> load_sample_records(const BlockStore& store, const SweepJob& job,
                                              std::size_t point, std::int64_t samples) {
  const double D0 = job.experiment.D0_mps2.at(point);
  std::vector<SampleRecord> out;
  out.reserve(static_cast<std::size_t>(std::max<std::int64_t>(samples, 0)));
  for (std::int64_t b = 0; b < blocks_for(samples); ++b) {
    std::string why;
    const std::optional<Block> block = store.find(job.id, job.unit, D0, b, &why);
    const std::int64_t need = block_count_within(b, samples);
    if (!block || block->count < need)
      throw std::runtime_error(
          fmt::format("{}: {} (samples {}..{} of job {} at D0 = {} are needed)",
                      store.file(job.id, D0, b).string(), block ? "holds too few samples" : why,
                      block_first(b), block_first(b) + need - 1, job.id, D0));
    out.insert(out.end(), block->records.begin(), block->records.begin() + need);
  }
  return out;
}

}  // namespace platoon
