#pragma once
//! The job life cycle, one for the local runner (sweep_runner.h) and the MPI coordinator
//! (mpi_coordinator.h): select the jobs, look up the cache for every (job, D0) block the sample
//! policy asks for, hand out the blocks still to compute, store each computed block at once, and
//! put the jobs back together (job_assembly.h).
//!
//! A task (block_task.h) is one block of one (job, D0): samples [block_first(b) + have,
//! block_first(b) + count) computed on one thread (compute_block_task). `have` > 0 extends a block
//! the cache holds with fewer samples (a sweep whose n grew): the computed end is appended to it
//! and the block rewritten, the same bits as computing it at once. Tasks come costliest job first
//! (sample_cost), so the end of a sweep is made of small pieces. Each round asks the policy
//! (sample_policy.h) for every open (job, D0) how many samples it needs; FixedSamples needs one
//! round.
//!
//! take(), complete() and fail() may be called from many threads at once. A task that throws
//! while computing fails its job only (fail()): its other tasks are dropped, the other jobs go on,
//! and the failure is reported at the end. An error while storing (disk full, folder gone) stops
//! everything (abort()).

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "sweep/cache/block_store.h"
#include "sweep/cache/job_assembly.h"
#include "sweep/plan/sweep_plan.h"
#include "sweep/run/block_task.h"
#include "sweep/run/sample_policy.h"
#include "sweep/run/sweep_progress.h"

namespace platoon {

//! Jobs `only` (plan indices, in plan order), or every job when it is empty.
std::vector<std::size_t> selected_jobs(const SweepPlan& plan, const std::vector<std::size_t>& only);

//! What a run of the life cycle ends with.
struct SweepRunSummary {
  std::vector<JobRecord> records;    //!< the jobs done (computed or reused), in plan order
  std::vector<JobFailure> failures;  //!< the jobs that failed, in plan order
  BlockCounts blocks;                //!< over all jobs
  std::size_t jobs_computed = 0;     //!< jobs with at least one block computed in this run
  std::size_t jobs_reused = 0;       //!< jobs found whole in the cache
  double wall_s = 0;
};

class WorkList {
 public:
  //! The selected jobs of `plan`, against the cache `store` (ignored, but written, when `force`).
  //! `progress` may be null; the plan, store, policy and progress must outlive the list.
  WorkList(const SweepPlan& plan, std::vector<std::size_t> jobs, const BlockStore& store,
           const SamplePolicy& policy, bool force, SweepProgress* progress);

  //! Asks the policy for every open (job, D0) whose blocks are all in, looks its new blocks up in
  //! the cache (reusing what is there, logging what cannot be trusted) and queues the rest; returns
  //! the tasks queued (0: the work is done). Call it when no task is queued or in flight.
  std::size_t plan_round();
  //! A flag plan_round() watches between jobs: once set it throws Cancelled (a sweep of 100000
  //! jobs lists 100000 cache folders before its first task).
  void set_cancel(const std::atomic<bool>* cancel) { cancel_ = cancel; }

  //! The next task (costliest job first), or nullopt when none is queued or after abort().
  std::optional<BlockTask> take();
  //! Stores a computed task (merged into the block it extends) and records it.
  void complete(const BlockTask& task, ComputedBlock&& computed);
  //! The task failed while computing: its job is recorded as failed and its queued tasks dropped.
  void fail(const BlockTask& task, const std::string& what);
  //! Stops handing out tasks (an error that ends the run).
  void abort();

  //! Tasks queued and not yet taken: how many, how many of them extend a stored block, and the
  //! samples they compute.
  struct Queued {
    std::size_t tasks = 0, extensions = 0;
    std::int64_t samples = 0;
  };
  Queued queued() const;
  //! Tasks queued per (job, D0), in plan order: what is still to compute, without taking it
  //! (O(queued ranges), not O(tasks): 2^40 samples are 2.2e9 tasks per D0).
  struct QueuedPoint {
    std::size_t job = 0, point = 0;  //!< plan index, index into its D0 list
    std::int64_t tasks = 0;
    std::int64_t samples = 0;  //!< the samples those tasks compute
  };
  std::vector<QueuedPoint> queued_points() const;
  //! Taken and neither completed nor failed.
  std::size_t in_flight() const;
  //! The counts so far.
  BlockCounts counts() const;
  //! Samples merged so far over every (job, D0): after the first plan_round, what the cache held.
  std::int64_t merged_samples() const;

  //! The records of the jobs done and the failures, once every round is over.
  SweepRunSummary summary() const;

 private:
  struct Point {
    PointAssembly assembly;
    std::int64_t target = 0;  //!< samples asked for so far
    bool closed = false;      //!< the policy wants no more
  };
  struct Job {
    std::size_t index = 0;
    std::vector<Point> points;
    BlockCounts blocks;
    bool failed = false;
    std::string error;
    bool started = false;
    bool ended = false;    //!< every point closed and job_end told (once)
    bool counted = false;  //!< among the jobs to compute (it had work in some round)
    std::chrono::steady_clock::time_point t0{};
  };
  //! Consecutive tasks of one (job, D0): blocks [next, end), the first with `have` kept.
  struct Pending {
    std::size_t job = 0, point = 0;
    std::int64_t next = 0, end = 0, target = 0, have = 0;
    bool store = true;
    double cost = 0;
  };

  void plan_point(Job& job, std::size_t p, std::vector<Pending>& out);
  void maybe_end(Job& job);
  Job& job_of(std::size_t plan_index);

  const SweepPlan& plan_;
  const BlockStore& store_;
  const SamplePolicy& policy_;
  bool force_;
  SweepProgress* progress_;
  mutable std::mutex m_;
  std::vector<Job> jobs_;
  std::map<std::size_t, std::size_t> slot_;  //!< plan index -> jobs_ index
  std::vector<Pending> queue_;               //!< front at the back (popped)
  //! (job, point, block) -> the stored block an extension task appends to.
  std::map<std::tuple<std::size_t, std::size_t, std::int64_t>, Block> kept_;
  //! jobs_ended_ <= jobs_to_compute_ always: a job is counted before its first task and ends once.
  std::size_t next_id_ = 0, in_flight_ = 0, jobs_to_compute_ = 0, jobs_ended_ = 0;
  bool aborted_ = false;
  const std::atomic<bool>* cancel_ = nullptr;
};

}  // namespace platoon
