#pragma once
//! A few threads that compute block tasks handed to them one at a time, for the MPI ranks: the
//! rank's main thread (the only one that calls MPI) gives tasks and collects what is done between
//! its polls, while the pool's threads compute (one task each, on one core each). The local runner
//! needs no pool: its threads pull from the work list themselves (core/parallel.h).

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "sweep/run/work_list.h"

namespace platoon {

//! What became of a task: computed, failed (the job's fault: `error`), or cancelled.
struct TaskResult {
  BlockTask task;
  std::optional<ComputedBlock> computed;
  std::string error;       //!< when it threw (not Cancelled)
  bool cancelled = false;  //!< stopped by the cancel flag
};

class TaskPool {
 public:
  using Compute = std::function<ComputedBlock(const BlockTask&)>;
  //! `threads` (>= 1) threads computing with `compute`.
  TaskPool(int threads, Compute compute);
  ~TaskPool();  //!< stops and joins (a task running is finished or cancelled first)
  TaskPool(const TaskPool&) = delete;
  TaskPool& operator=(const TaskPool&) = delete;

  int threads() const { return static_cast<int>(threads_.size()); }
  //! Tasks given and not yet collected.
  std::size_t outstanding() const;
  //! Queues a task (callers keep outstanding() <= threads() to keep every thread on one task).
  void give(const BlockTask& task);
  //! A finished task, if one is ready.
  std::optional<TaskResult> collect();

 private:
  void loop();

  Compute compute_;
  mutable std::mutex m_;
  std::condition_variable cv_;
  std::deque<BlockTask> todo_;
  std::deque<TaskResult> done_;
  std::size_t outstanding_ = 0;
  bool stopping_ = false;
  std::vector<std::thread> threads_;  // last: started once the members above exist
};

}  // namespace platoon
