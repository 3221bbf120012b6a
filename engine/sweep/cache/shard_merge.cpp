#include "sweep/cache/shard_merge.h"

#include <fmt/format.h>

#include <algorithm>
#include <optional>
#include <system_error>

#include "io/json_fields.h"
#include "kernel/simulate.h"
#include "sweep/cache/cache_layout.h"
#include "sweep/cache/proposal_store.h"
#include "sweep/run/precision_target.h"
#include "sweep/sweep_log.h"

namespace platoon {

namespace fs = std::filesystem;

BlockStore shard_block_store(const fs::path& dir) {
  std::error_code ec;
  for (const fs::path& p : {dir / ".cache" / "blocks", dir / "blocks"})
    if (fs::is_directory(p, ec)) return BlockStore(p);
  return BlockStore(dir);
}

ResultLayout layout_for_sweep_dir(const fs::path& into) {
  fs::path p = into.lexically_normal();
  if (!p.empty() && p.filename().empty()) p = p.parent_path();  // "results/smoke/"
  if (p.empty() || p.filename() == "." || p.filename() == "..")
    throw std::invalid_argument(fmt::format(
        "--into {}: expected a sweep folder such as results/<sweep>", text_excerpt(into.string())));
  fs::path parent = p.parent_path();
  if (parent.empty()) parent = ".";
  return ResultLayout{parent, p.filename().string()};
}

ShardMergeResult merge_shard_outputs(const SweepPlan& plan, const std::vector<fs::path>& dirs,
                                     const ResultLayout& target, const std::atomic<bool>* cancel) {
  const BlockStore into = BlockStore::of_results(target.results_dir);
  std::vector<BlockStore> shards;
  for (const fs::path& d : dirs) shards.push_back(shard_block_store(d));
  std::vector<ProposalStore> shard_proposals;  // a tuned proposal travels with its blocks
  for (const BlockStore& s : shards) shard_proposals.emplace_back(s.root());
  const ProposalStore proposals_into(into.root(), into.anchor());
  ShardMergeResult out;
  for (const SweepJob& job : plan.jobs) {
    const std::int64_t n = job.experiment.samples;
    for (const double D0 : job.experiment.D0_mps2) {
      import_proposal(proposals_into, shard_proposals, job.id, job.experiment.scenario, D0);
      // Blocks are taken only with the proposal kept: one drawn from another is left out (and
      // then computed again by the sweep), never mixed in (issue 36).
      const std::string proposal =
          expected_proposal(proposals_into, job.id, job.experiment.scenario, D0);
      // Only the blocks some folder lists are looked at (O(files), not O(blocks of n)).
      std::vector<std::int64_t> listed = into.present(job.id, D0);
      for (const BlockStore& s : shards) {
        const std::vector<std::int64_t> more = s.present(job.id, D0);
        listed.insert(listed.end(), more.begin(), more.end());
      }
      std::sort(listed.begin(), listed.end());
      listed.erase(std::unique(listed.begin(), listed.end()), listed.end());
      for (const std::int64_t b : listed) {
        if (b >= blocks_for(n)) break;
        if (cancel && cancel->load(std::memory_order_relaxed)) throw Cancelled();
        const std::int64_t need = block_count_within(b, n);
        std::string why;
        std::optional<Block> kept = into.find(job.id, job.unit, D0, b, &why, proposal);
        fs::path kept_file = into.file(job.id, D0, b);
        bool from_shard = false;
        for (const BlockStore& s : shards) {
          const fs::path f = s.file(job.id, D0, b);
          std::error_code ec;
          if (!fs::exists(f, ec) || (fs::exists(kept_file, ec) && fs::equivalent(f, kept_file, ec)))
            continue;
          std::optional<Block> other = s.find(job.id, job.unit, D0, b, &why, proposal);
          if (!other) {
            sweep_log().warn("{} {}: ignored", f.string(), why);
            continue;
          }
          if (kept && other->count == kept->count && !(other->tally == kept->tally))
            throw std::runtime_error(fmt::format(
                "{} and {} hold different tallies for block {} of job {} ({}) at D0 = {}: the "
                "same samples computed twice must agree",
                kept_file.string(), f.string(), b, job.index, job.id, D0));
          if (!kept || (kept->count < need && other->count > kept->count)) {
            kept = std::move(other);
            kept_file = f;
            from_shard = true;
          }
        }
        if (!kept || kept->count < need) continue;  // the work list lists it as missing
        if (from_shard) {
          into.import_file(kept_file, *kept);
          ++out.imported;
        } else {
          ++out.already_there;
        }
      }
    }
  }
  // The life cycle, computing nothing: what it would compute is what is missing.
  const std::unique_ptr<SamplePolicy> policy = sample_policy_for(plan.spec);
  WorkList work(plan, selected_jobs(plan, {}), into, *policy, false, nullptr);
  if (work.plan_round() > 0) {
    for (const WorkList::QueuedPoint& q : work.queued_points())
      out.missing.push_back({q.job, plan.jobs[q.job].experiment.D0_mps2[q.point], q.tasks});
    return out;
  }
  out.summary = work.summary();
  return out;
}

}  // namespace platoon
