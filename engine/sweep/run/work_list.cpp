#include "sweep/run/work_list.h"

#include <fmt/format.h>

#include <algorithm>
#include <numeric>

#include "io/provenance.h"
#include "sweep/cache/cache_layout.h"
#include "sweep/cache/proposal_store.h"
#include "sweep/plan/job_stability.h"
#include "sweep/run/stopwatch.h"
#include "sweep/sweep_log.h"

namespace platoon {

std::vector<std::size_t> selected_jobs(const SweepPlan& plan,
                                       const std::vector<std::size_t>& only) {
  if (!only.empty()) return only;
  std::vector<std::size_t> all(plan.jobs.size());
  std::iota(all.begin(), all.end(), std::size_t{0});
  return all;
}

WorkList::WorkList(const SweepPlan& plan, std::vector<std::size_t> jobs, const BlockStore& store,
                   const SamplePolicy& policy, bool force, SweepProgress* progress)
    : plan_(plan), store_(store), policy_(policy), force_(force), progress_(progress) {
  jobs_.reserve(jobs.size());
  for (const std::size_t j : jobs) {
    const SweepJob& sj = plan_.jobs.at(j);
    Job job;
    job.index = j;
    job.points.assign(sj.experiment.D0_mps2.size(),
                      Point{PointAssembly(sj.experiment.scenario.followers)});
    slot_[j] = jobs_.size();
    jobs_.push_back(std::move(job));
  }
}

WorkList::Job& WorkList::job_of(std::size_t plan_index) {
  return jobs_[slot_.at(plan_index)];
}

void WorkList::plan_point(Job& job, std::size_t p, std::vector<Pending>& out) {
  const SweepJob& sj = plan_.jobs[job.index];
  const double D0 = sj.experiment.D0_mps2[p];
  const double cost = sample_cost(sj.experiment);
  Point& pt = job.points[p];
  if (pt.target > pt.assembly.done()) return;  // blocks asked for before are not all in yet
  std::vector<std::int64_t> present;
  bool listed = false;
  // What its blocks must record as their proposal: a tuned job's only with the proposal the
  // cache holds (issue 36: an edited proposal.json is never mixed with blocks of the original).
  std::optional<std::string> proposal;
  for (;;) {
    const std::int64_t done = pt.assembly.done();
    const std::int64_t want = policy_.samples_wanted(sj, p, pt.assembly);
    if (want <= done) {
      pt.closed = true;
      return;
    }
    pt.target = want;
    if (!listed && !force_) {
      present = store_.present(sj.id, D0);
      if (!present.empty())
        proposal = expected_proposal(ProposalStore(store_.root(), store_.anchor()), sj.id,
                                     sj.experiment.scenario, D0);
    }
    listed = true;
    const std::int64_t first_block = done / kBlockSamples;
    const std::int64_t merged_in_first = done - block_first(first_block);
    bool queued = false;
    const auto queue_one = [&](std::int64_t b, std::int64_t have, bool store) {
      out.push_back({job.index, p, b, b + 1, want, have, store, cost});
      queued = true;
    };
    // Only the blocks the cache holds (and the first, when part of it is merged) are looked at
    // one by one; each run of absent blocks between them is one task range, so a round costs
    // O(blocks present), not O(blocks asked for) (issue 21: 2^40 samples are 2.2e9 blocks).
    const std::int64_t end = blocks_for(want);
    for (std::int64_t b = first_block; b < end;) {
      const std::int64_t need = block_count_within(b, want);
      const std::int64_t h = b == first_block ? merged_in_first : 0;
      const auto it = std::lower_bound(present.begin(), present.end(), b);
      const bool is_present = it != present.end() && *it == b;
      if (!is_present && h == 0) {
        const std::int64_t until = it == present.end() ? end : std::min(end, *it);
        const bool extends_fresh = queued && out.back().job == job.index && out.back().point == p &&
                                   out.back().end == b && out.back().have == 0 && out.back().store;
        if (extends_fresh)
          out.back().end = until;  // more fresh blocks right after fresh ones
        else
          out.push_back({job.index, p, b, until, want, 0, true, cost}), queued = true;
        b = until;
        continue;
      }
      std::optional<Block> found;
      if (is_present) {
        std::string why;
        found = store_.find(sj.id, sj.unit, D0, b, &why, proposal);
        if (!found && why != "missing")
          sweep_log().warn("{} {}: computed again", store_.file(sj.id, D0, b).string(), why);
      }
      const std::int64_t c = found ? found->count : 0;
      const bool extends_fresh = queued && out.back().job == job.index && out.back().point == p &&
                                 out.back().end == b && out.back().have == 0 && out.back().store;
      if (h > 0) {
        // Samples [first, first + h) are merged already (an earlier round): compute the rest,
        // appended to the stored block when it holds exactly those samples.
        if (c == h) kept_[{job.index, p, b}] = std::move(*found);
        queue_one(b, h, c == h);
      } else if (c == need) {  // reused whole
        pt.assembly.add(block_first(b), block_first(b) + need, std::move(found->tally));
        ++job.blocks.reused;
      } else if (c > need) {  // the cache holds more (n went down): compute these, keep the file
        queue_one(b, 0, false);
      } else if (c > 0) {  // the cache holds fewer (n went up): compute the end, extend the file
        pt.assembly.add(block_first(b), block_first(b) + c, found->tally);
        kept_[{job.index, p, b}] = std::move(*found);
        queue_one(b, c, true);
      } else if (extends_fresh) {
        ++out.back().end;  // one more fresh block right after fresh ones
      } else {
        queue_one(b, 0, true);
      }
      ++b;
    }
    if (queued) return;
  }
}

std::size_t WorkList::plan_round() {
  std::lock_guard lk(m_);
  std::vector<Pending> round;
  for (Job& job : jobs_) {
    if (cancel_ && cancel_->load(std::memory_order_relaxed)) throw Cancelled();
    if (job.failed) continue;
    const std::size_t before = round.size();
    for (std::size_t p = 0; p < job.points.size(); ++p)
      if (!job.points[p].closed) plan_point(job, p, round);
    if (round.size() > before && !job.counted) {  // counted once, whatever its rounds
      job.counted = true;
      ++jobs_to_compute_;
    }
  }
  // Costliest job first; within a job block by block, every D0 at each block. The queue is
  // popped from the back.
  std::stable_sort(round.begin(), round.end(), [](const Pending& a, const Pending& b) {
    if (a.cost != b.cost) return a.cost > b.cost;
    if (a.job != b.job) return a.job < b.job;
    return a.next < b.next;
  });
  std::size_t tasks = 0;
  for (const Pending& r : round) tasks += static_cast<std::size_t>(r.end - r.next);
  queue_.insert(queue_.begin(), round.rbegin(), round.rend());
  return tasks;
}

std::optional<BlockTask> WorkList::take() {
  std::lock_guard lk(m_);
  while (!aborted_ && !queue_.empty()) {
    Pending& r = queue_.back();
    Job& job = job_of(r.job);
    if (job.failed) {
      queue_.pop_back();
      continue;
    }
    BlockTask t;
    t.id = next_id_++;
    t.job = r.job;
    t.point = r.point;
    t.block = r.next;
    t.have = r.have;
    t.count = block_count_within(r.next, r.target);
    t.store = r.store;
    r.have = 0;
    if (++r.next == r.end) queue_.pop_back();
    if (!job.started) {
      job.started = true;
      job.t0 = std::chrono::steady_clock::now();
    }
    ++in_flight_;
    return t;
  }
  return std::nullopt;
}

void WorkList::complete(const BlockTask& task, ComputedBlock&& computed) {
  const SweepJob& sj = plan_.jobs.at(task.job);
  const double D0 = sj.experiment.D0_mps2.at(task.point);
  BlockOutcome& o = computed.outcome;
  if (o.tally.samples != task.samples() ||
      static_cast<std::int64_t>(o.samples.size()) != task.samples())
    throw std::logic_error(fmt::format("block {} of job {} at D0 = {}: {} samples computed for {}",
                                       task.block, sj.id, D0, o.tally.samples, task.samples()));
  if (task.store) {
    Block b;
    if (task.have > 0) {
      {
        std::lock_guard lk(m_);
        auto node = kept_.extract({task.job, task.point, task.block});
        if (node.empty()) throw std::logic_error("an extension task without its stored block");
        b = std::move(node.mapped());
      }
      if (b.proposal != computed.proposal)  // the cache's proposal changed under the run
        throw std::runtime_error(fmt::format(
            "block {} of job {} at D0 = {} was drawn from the proposal {}, its new samples from "
            "{}: proposal.json changed while the sweep ran",
            task.block, sj.id, D0, b.proposal.empty() ? "(none)" : b.proposal,
            computed.proposal.empty() ? "(none)" : computed.proposal));
      b.tally.merge(o.tally);
      b.records.insert(b.records.end(), o.samples.begin(), o.samples.end());
      nlohmann::json parts = b.provenance.contains("parts") ? b.provenance["parts"]
                                                            : nlohmann::json::array({b.provenance});
      parts.push_back(computed.provenance);
      b.provenance = {{"parts", parts}};
    } else {
      b.unit_id = sj.id;
      b.unit = sj.unit;
      b.D0_mps2 = D0;
      b.index = task.block;
      b.tally = o.tally;
      b.records = o.samples;
      b.provenance = computed.provenance;
      b.proposal = computed.proposal;
    }
    b.count = task.count;
    try {
      store_.store(b);
    } catch (...) {
      std::lock_guard lk(m_);
      --in_flight_;
      throw;
    }
  }
  std::lock_guard lk(m_);
  --in_flight_;
  Job& job = job_of(task.job);
  job.points[task.point].assembly.add(task.begin(), task.begin() + task.samples(),
                                      std::move(o.tally));
  if (task.have > 0 && task.store)
    ++job.blocks.extended;
  else
    ++job.blocks.computed;
  job.blocks.samples_computed += task.samples();
  if (progress_) progress_->samples_done(task.samples());
  maybe_end(job);
}

void WorkList::maybe_end(Job& job) {
  if (job.ended || job.failed) return;
  const SweepJob& sj = plan_.jobs[job.index];
  for (std::size_t p = 0; p < job.points.size(); ++p) {
    Point& pt = job.points[p];
    if (pt.closed) continue;
    if (pt.assembly.waiting() > 0 || pt.assembly.done() < pt.target) return;  // blocks out
    // Its blocks are in: done only if the policy wants no more of it (else a later round follows,
    // and the job ends once, after its last round).
    if (policy_.samples_wanted(sj, p, pt.assembly) > pt.assembly.done()) return;
    pt.closed = true;
  }
  job.ended = true;
  if (progress_ && job.started)
    progress_->job_end(plan_.jobs[job.index], jobs_ended_++, jobs_to_compute_,
                       seconds_since(job.t0));
}

void WorkList::fail(const BlockTask& task, const std::string& what) {
  std::lock_guard lk(m_);
  --in_flight_;
  Job& job = job_of(task.job);
  kept_.erase({task.job, task.point, task.block});
  if (job.failed) return;
  job.failed = true;
  job.error = fmt::format("{} (at D0 = {}, samples {}..{})", what,
                          plan_.jobs[task.job].experiment.D0_mps2.at(task.point), task.begin(),
                          task.begin() + task.samples() - 1);
}

void WorkList::abort() {
  std::lock_guard lk(m_);
  aborted_ = true;
}

WorkList::Queued WorkList::queued() const {
  std::lock_guard lk(m_);
  Queued q;
  for (const Pending& r : queue_) {
    q.tasks += static_cast<std::size_t>(r.end - r.next);
    if (r.have > 0 && r.store) ++q.extensions;
    q.samples += std::min(block_first(r.end), r.target) - block_first(r.next) - r.have;
  }
  return q;
}

std::vector<WorkList::QueuedPoint> WorkList::queued_points() const {
  std::lock_guard lk(m_);
  std::map<std::pair<std::size_t, std::size_t>, std::pair<std::int64_t, std::int64_t>> per;
  for (const Pending& r : queue_) {
    auto& [tasks, samples] = per[{r.job, r.point}];
    tasks += r.end - r.next;
    samples += std::min(block_first(r.end), r.target) - block_first(r.next) - r.have;
  }
  std::vector<QueuedPoint> out;
  for (const auto& [key, n] : per) out.push_back({key.first, key.second, n.first, n.second});
  return out;
}

std::size_t WorkList::in_flight() const {
  std::lock_guard lk(m_);
  return in_flight_;
}

BlockCounts WorkList::counts() const {
  std::lock_guard lk(m_);
  BlockCounts c;
  for (const Job& j : jobs_) c += j.blocks;
  return c;
}

std::int64_t WorkList::merged_samples() const {
  std::lock_guard lk(m_);
  std::int64_t n = 0;
  for (const Job& j : jobs_)
    for (const Point& p : j.points) n += p.assembly.done();
  return n;
}

SweepRunSummary WorkList::summary() const {
  std::lock_guard lk(m_);
  SweepRunSummary s;
  for (const Job& job : jobs_) {
    s.blocks += job.blocks;
    if (job.failed) {
      s.failures.push_back({job.index, job.error});
      continue;
    }
    if (!std::all_of(job.points.begin(), job.points.end(), [](const Point& p) { return p.closed; }))
      continue;  // not finished (the run was stopped)
    const SweepJob& sj = plan_.jobs[job.index];
    JobRecord rec;
    rec.index = job.index;
    for (const Point& p : job.points) {
      rec.tallies.push_back(p.assembly.tally());
      rec.block_sums.push_back(p.assembly.blocks());
    }
    rec.stability = job_stability(sj.experiment);
    rec.blocks = job.blocks;
    rec.reused = job.blocks.computed == 0 && job.blocks.extended == 0;
    (rec.reused ? s.jobs_reused : s.jobs_computed) += 1;
    s.records.push_back(std::move(rec));
  }
  std::sort(s.records.begin(), s.records.end(),
            [](const JobRecord& a, const JobRecord& b) { return a.index < b.index; });
  std::sort(s.failures.begin(), s.failures.end(),
            [](const JobFailure& a, const JobFailure& b) { return a.index < b.index; });
  return s;
}

}  // namespace platoon
