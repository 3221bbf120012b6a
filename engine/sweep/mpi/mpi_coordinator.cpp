#include "sweep/mpi/mpi_coordinator.h"

#include "sweep/run/precision_target.h"

#ifdef PLATOON_HAVE_MPI

#include <fmt/format.h>

#include <chrono>
#include <exception>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <thread>
#include <vector>

#include "core/parallel.h"
#include "core/pmf.h"
#include "io/json_text.h"
#include "io/provenance.h"
#include "sweep/cache/block_store.h"
#include "sweep/cache/proposal_store.h"
#include "sweep/mpi/mpi_sweep.h"
#include "sweep/mpi/mpi_transport.h"
#include "sweep/mpi/task_pool.h"
#include "sweep/sweep_log.h"

namespace platoon {

namespace {

class Coordinator {
 public:
  Coordinator(const SweepPlan& plan, const SweepRunOptions& options,
              const DistributedOptions& distributed, MPI_Comm comm, int ranks)
      : plan_(plan),
        options_(options),
        distributed_(distributed),
        comm_(comm),
        selected_(selected_jobs(plan, options.only)),
        store_(BlockStore::of_results(options.results_dir)),
        own_policy_(sample_policy_for(plan.spec)),
        policy_(options.policy ? *options.policy : *own_policy_),
        work_(plan, selected_, store_, policy_, options.force, options.progress),
        ranks_(static_cast<std::size_t>(ranks)) {
    work_.set_cancel(options.cancel);
  }

  SweepRunSummary run() {
    const auto t0 = std::chrono::steady_clock::now();
    RunInfo info = start_run(plan_.spec.base.value("seed", std::uint64_t{0}), 0);
    try {
      log_sweep_warnings(plan_, selected_);
      const std::size_t tasks = work_.plan_round();
      log_work_plan(plan_, selected_.size(), work_, options_.force,
                    fmt::format(" over {} MPI ranks{}", ranks_.size(),
                                distributed_.root_computes ? "" : " (rank 0 coordinates only)"));
      if (options_.progress) options_.progress->begin(tasks, work_.queued().samples);
      finished_ = tasks == 0;
      tune_queued_proposals();
    } catch (const Cancelled&) {
      throw;
    } catch (...) {
      fail(std::current_exception());
    }
    if (distributed_.root_computes && !error_) {
      const int threads = options_.threads > 0 ? options_.threads : hardware_threads();
      control_.threads = 1;
      control_.pilot_threads = threads;  // a pilot's other threads wait for its proposal
      control_.cancel = options_.cancel;
      const BlockCompute compute =
          options_.compute ? options_.compute : cached_block_compute(proposals_);
      local_.emplace(threads,
                     [this, compute](const BlockTask& t) { return compute(plan_, t, control_); });
      threads_total_ += threads;
    }
    serve();
    local_.reset();
    if (error_) std::rethrow_exception(error_);
    sends_.wait_all(options_.cancel);
    if (options_.progress) options_.progress->end();
    finish_run(info);
    info.threads = threads_total_;
    SweepRunSummary summary = work_.summary();
    stamp_records(summary, info, {{"mpi_ranks", ranks_.size()}});
    summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return summary;
  }

 private:
  struct Rank {
    int capacity = 0, outstanding = 0;
    bool said_hello = false, stopped = false;
    std::string host;
  };

  bool active() const {
    for (std::size_t r = 1; r < ranks_.size(); ++r)
      if (!ranks_[r].stopped) return true;
    return local_ && local_->outstanding() > 0;
  }

  //! Polls the local pool and the ranks until every rank has been stopped.
  void serve() {
    while (active()) {
      if (options_.cancel && options_.cancel->load()) {
        local_.reset();  // joins: its tasks see the flag and stop
        throw Cancelled();
      }
      bool busy = false;
      sends_.poll();
      if (local_)
        while (std::optional<TaskResult> r = local_->collect()) {
          busy = true;
          if (r->cancelled) throw Cancelled();
          finished_task(r->task.id, 0, r->computed ? &*r->computed : nullptr, r->error);
        }
      int flag = 0;
      MPI_Status status;
      mpi::check(MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, comm_, &flag, &status), "MPI_Iprobe");
      if (flag) {
        busy = true;
        receive(status);
      }
      dispatch();
      if (!busy) std::this_thread::sleep_for(mpi::kPollInterval);
    }
  }

  void receive(const MPI_Status& status) {
    const int source = status.MPI_SOURCE;
    const std::string text = mpi::receive_text(status, comm_);
    const std::string where = fmt::format("MPI rank {}", source);
    Rank& rank = ranks_.at(static_cast<std::size_t>(source));
    try {
      if (status.MPI_TAG == mpi::kTagHello) {
        rank.said_hello = true;  // from now on it waits for tasks or a stop, whatever follows
        rank.capacity = 1;
        const nlohmann::json hello = parse_json_text(text, where);
        rank.host = hello.value("host", "?");
        if (hello.at("fingerprint").get<std::string>() != plan_fingerprint(plan_))
          throw std::runtime_error(
              fmt::format("MPI rank {} (host {}) planned another sweep than rank 0 (another sweep "
                          "file or version?)",
                          source, rank.host));
        rank.capacity = std::max(1, hello.at("threads").get<int>());
        threads_total_ += rank.capacity;
      } else if (status.MPI_TAG == mpi::kTagResult) {
        auto [id, computed] = computed_from_text(text, where);
        finished_task(id, source, &computed, "");
      } else if (status.MPI_TAG == mpi::kTagError) {
        const nlohmann::json e = parse_json_text(text, where);
        finished_task(e.at("task").get<std::size_t>(), source, nullptr,
                      fmt::format("on MPI rank {} ({}): {}", source, rank.host,
                                  e.at("error").get<std::string>()));
      } else {
        throw std::runtime_error(
            fmt::format("MPI rank {} sent an unknown message (tag {})", source, status.MPI_TAG));
      }
    } catch (...) {
      fail(std::current_exception());
    }
  }

  //! A task came back from `rank` (0: the local pool): stored and recorded, or its job failed.
  void finished_task(std::size_t id, int rank, ComputedBlock* computed, const std::string& error) {
    const auto it = in_flight_.find(id);
    if (it == in_flight_.end() || it->second.second != rank) {
      fail(std::make_exception_ptr(
          std::runtime_error(fmt::format("MPI rank {} sent a task it was not given", rank))));
      return;
    }
    const BlockTask task = it->second.first;
    in_flight_.erase(it);
    if (rank > 0) --ranks_[static_cast<std::size_t>(rank)].outstanding;
    if (!computed) {
      work_.fail(task, error);
      return;
    }
    try {
      work_.complete(task, std::move(*computed));
    } catch (...) {
      fail(std::current_exception());
    }
  }

  //! Gives every rank with room the next tasks; starts a new round when the last one is in; stops
  //! the ranks with nothing out once there is no more work.
  void dispatch() {
    if (!finished_ && !error_ && work_.in_flight() == 0 && work_.queued().tasks == 0) {
      try {
        const std::size_t tasks = work_.plan_round();
        finished_ = tasks == 0;
        if (tasks > 0 && options_.progress) options_.progress->more(tasks, work_.queued().samples);
        tune_queued_proposals();
      } catch (const Cancelled&) {
        throw;
      } catch (...) {
        fail(std::current_exception());
      }
    }
    for (std::size_t r = 1; r < ranks_.size(); ++r) {
      Rank& rank = ranks_[r];
      if (rank.stopped || !rank.said_hello) continue;
      while (!error_ && rank.outstanding < rank.capacity) {
        const std::optional<BlockTask> t = work_.take();
        if (!t) break;
        in_flight_[t->id] = {*t, static_cast<int>(r)};
        ++rank.outstanding;
        send_proposal(*t, r);  // before the task: a worker takes messages in the order sent
        mpi::send_task(task_message(*t), mpi::kTagWork, static_cast<int>(r), comm_);
      }
      if (rank.outstanding == 0 && (finished_ || error_)) {
        mpi::send_task({-1, 0, 0, 0, 0, 0}, mpi::kTagStop, static_cast<int>(r), comm_);
        rank.stopped = true;
      }
    }
    if (local_)
      while (!error_ && local_->outstanding() < static_cast<std::size_t>(local_->threads())) {
        const std::optional<BlockTask> t = work_.take();
        if (!t) break;
        in_flight_[t->id] = {*t, 0};
        local_->give(*t);
      }
  }

  //! Reads or tunes, here and once, every cross-entropy proposal the queued tasks need (the
  //! pilot on all of this rank's threads), as the local runner does, and keeps each as the text
  //! a worker adopts (ProposalStore::adopt): one tuning per (job, D0) whatever the number of
  //! ranks, instead of one per rank. A tuning that fails is left to the job's blocks, whose
  //! failure then fails that job only.
  void tune_queued_proposals() {
    if (options_.compute) return;  // a test's own compute: it brings its proposals
    const int threads = options_.threads > 0 ? options_.threads : hardware_threads();
    for (const WorkList::QueuedPoint& q : work_.queued_points()) {
      const SweepJob& job = plan_.jobs.at(q.job);
      const Experiment& e = job.experiment;
      if (!e.scenario.sampling.tunes_proposal() || proposal_texts_.count({q.job, q.point}))
        continue;
      const double D0 = e.D0_mps2.at(q.point);
      try {
        proposals_->tuned(job.id, e.scenario, D0, e.seed, threads, options_.cancel);
      } catch (const Cancelled&) {
        throw;
      } catch (const std::exception&) {
        continue;
      }
      const std::optional<CrossEntropyResult> r = proposals_->result(job.id, D0);
      if (!r) continue;
      const int count = static_cast<int>(Pmf(e.scenario.decel).values().size());
      proposal_texts_[{q.job, q.point}] =
          nlohmann::json(
              {{"job", q.job},
               {"point", q.point},
               {"proposal", proposal_to_text(job.id, D0, e.scenario.followers, count, *r)}})
              .dump();
    }
  }

  //! The proposal of task t's (job, D0), to rank r unless it has it already.
  void send_proposal(const BlockTask& t, std::size_t r) {
    const auto it = proposal_texts_.find({t.job, t.point});
    if (it == proposal_texts_.end() || !sent_proposals_[r].insert(it->first).second) return;
    sends_.post(it->second, mpi::kTagProposal, static_cast<int>(r), comm_);
  }

  void fail(std::exception_ptr e) {
    if (!error_) error_ = e;
    finished_ = true;
    work_.abort();
  }

  const SweepPlan& plan_;
  const SweepRunOptions& options_;
  const DistributedOptions& distributed_;
  MPI_Comm comm_;
  std::vector<std::size_t> selected_;
  BlockStore store_;
  std::unique_ptr<SamplePolicy> own_policy_;  //!< the sweep's (precision target or fixed n)
  const SamplePolicy& policy_;
  WorkList work_;
  std::vector<Rank> ranks_;  //!< by rank; [0] is this one (its pool is local_)
  RunControl control_;
  //! The proposals of this run: tuned here, used by the local pool, sent to the workers.
  std::shared_ptr<ProposalStore> proposals_ =
      std::make_shared<ProposalStore>(ProposalStore::of_results(options_.results_dir));
  std::map<std::pair<std::size_t, std::size_t>, std::string> proposal_texts_;  //!< (job, point)
  std::map<std::size_t, std::set<std::pair<std::size_t, std::size_t>>> sent_proposals_;  //!< rank
  mpi::PendingSends sends_;
  std::optional<TaskPool> local_;
  std::map<std::size_t, std::pair<BlockTask, int>> in_flight_;  //!< task id -> (task, rank)
  int threads_total_ = 0;
  bool finished_ = false;
  std::exception_ptr error_;
};

}  // namespace

SweepRunSummary run_mpi_coordinator(const SweepPlan& plan, const SweepRunOptions& options,
                                    const DistributedOptions& distributed, MPI_Comm comm,
                                    int ranks) {
  return Coordinator(plan, options, distributed, comm, ranks).run();
}

}  // namespace platoon

#endif  // PLATOON_HAVE_MPI
