#include "sweep/mpi/task_pool.h"

#include <stdexcept>

namespace platoon {

TaskPool::TaskPool(int threads, Compute compute) : compute_(std::move(compute)) {
  if (threads < 1) throw std::invalid_argument("TaskPool: threads must be >= 1");
  threads_.reserve(static_cast<std::size_t>(threads));
  for (int k = 0; k < threads; ++k) threads_.emplace_back([this] { loop(); });
}

TaskPool::~TaskPool() {
  {
    std::lock_guard lk(m_);
    stopping_ = true;
    todo_.clear();
  }
  cv_.notify_all();
  for (auto& t : threads_) t.join();
}

std::size_t TaskPool::outstanding() const {
  std::lock_guard lk(m_);
  return outstanding_;
}

void TaskPool::give(const BlockTask& task) {
  {
    std::lock_guard lk(m_);
    todo_.push_back(task);
    ++outstanding_;
  }
  cv_.notify_one();
}

std::optional<TaskResult> TaskPool::collect() {
  std::lock_guard lk(m_);
  if (done_.empty()) return std::nullopt;
  TaskResult r = std::move(done_.front());
  done_.pop_front();
  --outstanding_;
  return r;
}

void TaskPool::loop() {
  for (;;) {
    BlockTask task;
    {
      std::unique_lock lk(m_);
      cv_.wait(lk, [&] { return stopping_ || !todo_.empty(); });
      if (stopping_) return;
      task = todo_.front();
      todo_.pop_front();
    }
    TaskResult r;
    r.task = task;
    try {
      r.computed = compute_(task);
    } catch (const Cancelled&) {
      r.cancelled = true;
    } catch (const std::exception& e) {
      r.error = task_failure_text(e);
    } catch (...) {
      r.error = "an unknown exception";
    }
    std::lock_guard lk(m_);
    done_.push_back(std::move(r));
  }
}

}  // namespace platoon
