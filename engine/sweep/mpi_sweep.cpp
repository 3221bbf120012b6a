#include "sweep/mpi_sweep.h"

#include <cstdlib>
#include <string>

#include "sweep/mpi_launch.h"
#include "sweep/sweep_log.h"

#ifdef PLATOON_HAVE_MPI

#include <fmt/format.h>
#include <mpi.h>

#include <chrono>
#include <condition_variable>
#include <exception>
#include <functional>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <numeric>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "core/parallel.h"
#include "io/provenance.h"
#include "io/tally_json.h"
#include "model/validate.h"
#include "sweep/job_stability.h"
#include "sweep/job_store.h"
#include "sweep/sweep_log.h"

#endif

namespace platoon {

DistributedOptions distributed_options_from_env() {
  DistributedOptions o;
  o.chunk_samples = resolve_chunk_samples(0);
  if (const char* v = std::getenv("PLATOON_MPI_ROOT_COMPUTES"); v && std::string(v) == "0")
    o.root_computes = false;
  return o;
}

#ifndef PLATOON_HAVE_MPI

bool mpi_available() {
  return false;
}

std::optional<SweepRunSummary> run_sweep_distributed(const SweepPlan& plan,
                                                     const SweepRunOptions& options,
                                                     const DistributedOptions& /*distributed*/) {
  if (detect_mpi_launch().distributed()) {
    // Every rank would run the whole sweep; let rank 0 do it and the others step aside.
    if (is_secondary_mpi_rank()) return std::nullopt;
    sweep_log().warn(
        "launched by MPI, but this platoon was built without MPI: rank 0 runs the whole sweep");
  }
  return run_sweep(plan, options);
}

#else  // PLATOON_HAVE_MPI

bool mpi_available() {
  return true;
}

namespace {

using Clock = std::chrono::steady_clock;

enum Tag : int { kTagHello = 1, kTagResult = 2, kTagError = 3, kTagWork = 4, kTagStop = 5 };
//! How long a waiting rank sleeps between polls: short against a chunk (a fraction of a second),
//! long enough that a waiting rank uses no measurable CPU.
constexpr auto kPollInterval = std::chrono::microseconds(200);

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

void check(int rc, const char* what) {
  if (rc != MPI_SUCCESS)
    throw std::runtime_error(fmt::format("MPI: {} failed (error {})", what, rc));
}

bool cancelled(const std::atomic<bool>* cancel) {
  return cancel && cancel->load();
}

//! Waits for a request by testing it between short sleeps: MPI_Wait would spin a core.
void wait_polling(MPI_Request& request, MPI_Status* status, const std::atomic<bool>* cancel) {
  for (;;) {
    int done = 0;
    check(MPI_Test(&request, &done, status ? status : MPI_STATUS_IGNORE), "MPI_Test");
    if (done) return;
    if (cancelled(cancel)) throw Cancelled();
    std::this_thread::sleep_for(kPollInterval);
  }
}

void send_text(const std::string& text, int tag, MPI_Comm comm, const std::atomic<bool>* cancel) {
  MPI_Request request;
  check(MPI_Isend(text.data(), static_cast<int>(text.size()), MPI_CHAR, 0, tag, comm, &request),
        "MPI_Isend");
  wait_polling(request, nullptr, cancel);
}

//! FNV-1a over the job ids: every rank must have planned the same sweep.
std::string plan_fingerprint(const SweepPlan& plan) {
  std::uint64_t h = 1469598103934665603ull;
  for (const auto& job : plan.jobs)
    for (const char c : job.id + "\n") {
      h ^= static_cast<unsigned char>(c);
      h *= 1099511628211ull;
    }
  return fmt::format("{:016x}/{}", h, plan.jobs.size());
}

int threads_of(const SweepRunOptions& o) {
  return o.threads > 0 ? o.threads : hardware_threads();
}

std::int64_t job_samples(const SweepJob& job) {
  return job.experiment.samples * static_cast<std::int64_t>(job.experiment.D0_mps2.size());
}

// ---------------------------------------------------------------------------------------------
// Workers (ranks 1..K-1)

void run_worker(const SweepPlan& plan, const SweepRunOptions& options, MPI_Comm comm) {
  RunControl control;
  control.threads = options.threads;
  control.cancel = options.cancel;
  const nlohmann::json hello = {{"fingerprint", plan_fingerprint(plan)},
                                {"threads", threads_of(options)},
                                {"host", host_name()}};
  send_text(hello.dump(), kTagHello, comm, options.cancel);
  for (;;) {
    std::int64_t work[4] = {0, 0, 0, 0};  // chunk id, job index, first sample, samples
    MPI_Request request;
    MPI_Status status;
    check(MPI_Irecv(work, 4, MPI_INT64_T, 0, MPI_ANY_TAG, comm, &request), "MPI_Irecv");
    wait_polling(request, &status, options.cancel);
    if (status.MPI_TAG == kTagStop) return;
    std::string reply;
    int tag = kTagResult;
    try {
      const SweepJob& job = plan.jobs.at(static_cast<std::size_t>(work[1]));
      const auto t0 = Clock::now();
      const std::vector<Tally> tallies = run_job_range(job, work[2], work[3], control);
      nlohmann::json r = {
          {"chunk", work[0]}, {"wall_s", seconds_since(t0)}, {"tallies", nlohmann::json::array()}};
      for (const Tally& t : tallies) r["tallies"].push_back(tally_to_json(t));
      reply = r.dump();
    } catch (const Cancelled&) {
      throw;
    } catch (const std::exception& e) {
      tag = kTagError;
      reply = e.what();
    }
    send_text(reply, tag, comm, options.cancel);
  }
}

// ---------------------------------------------------------------------------------------------
// Rank 0: the coordinator, and a local worker thread

//! Rank 0's own worker: a thread that computes the chunks the coordinator gives it, one at a time.
class LocalWorker {
 public:
  using Compute = std::function<std::vector<Tally>(std::size_t chunk)>;
  explicit LocalWorker(Compute compute)
      : compute_(std::move(compute)), thread_([this] { loop(); }) {}
  ~LocalWorker() {
    stop();
    thread_.join();
  }
  //! Whether it waits for a chunk (no chunk running, no result left to collect).
  bool wants_work() {
    std::lock_guard lk(m_);
    return !busy_ && !stopped_;
  }
  void give(std::size_t chunk) {
    std::lock_guard lk(m_);
    assigned_ = chunk;
    busy_ = true;
    cv_.notify_one();
  }
  void stop() {
    std::lock_guard lk(m_);
    stopped_ = true;
    cv_.notify_one();
  }
  bool stopped() {
    std::lock_guard lk(m_);
    return stopped_;
  }
  //! A finished chunk, if any (chunk id and tallies); an error of the thread is rethrown here.
  std::optional<std::pair<std::size_t, std::vector<Tally> > > collect() {
    std::lock_guard lk(m_);
    if (error_) {
      stopped_ = true;
      std::rethrow_exception(std::exchange(error_, nullptr));
    }
    auto out = std::move(result_);
    result_.reset();
    if (out) busy_ = false;
    return out;
  }

 private:
  void loop() {
    for (;;) {
      std::size_t chunk = 0;
      {
        std::unique_lock lk(m_);
        cv_.wait(lk, [&] { return assigned_.has_value() || stopped_; });
        if (!assigned_) return;
        chunk = *std::exchange(assigned_, std::nullopt);
      }
      try {
        std::vector<Tally> t = compute_(chunk);
        std::lock_guard lk(m_);
        result_.emplace(chunk, std::move(t));
      } catch (...) {
        std::lock_guard lk(m_);
        error_ = std::current_exception();
        return;
      }
    }
  }

  Compute compute_;
  std::mutex m_;
  std::condition_variable cv_;
  std::optional<std::size_t> assigned_;
  std::optional<std::pair<std::size_t, std::vector<Tally> > > result_;
  std::exception_ptr error_;
  bool busy_ = false, stopped_ = false;
  std::thread thread_;  // last: starts once the members above exist
};

class Coordinator {
 public:
  Coordinator(const SweepPlan& plan, const SweepRunOptions& options,
              const DistributedOptions& distributed, MPI_Comm comm, int ranks)
      : plan_(plan), options_(options), distributed_(distributed), comm_(comm), ranks_(ranks) {}

  SweepRunSummary run() {
    const auto t0 = Clock::now();
    try {
      prepare();
    } catch (...) {
      fail(std::current_exception());
    }
    serve();
    if (error_) std::rethrow_exception(error_);
    if (options_.progress) options_.progress->end();
    SweepRunSummary summary;
    for (auto& f : found_) summary.records.push_back(std::move(*f));
    summary.computed = to_run_.size();
    summary.reused = selected_.size() - to_run_.size();
    summary.samples_computed = samples_to_run_;
    summary.wall_s = seconds_since(t0);
    return summary;
  }

 private:
  struct JobState {
    std::size_t slot = 0;  //!< into selected_ / found_
    ChunkAssembler assembler;
    RunInfo info;
    Clock::time_point started;
    bool begun = false;
  };

  void prepare() {
    selected_ = options_.only;
    if (selected_.empty()) {
      selected_.resize(plan_.jobs.size());
      std::iota(selected_.begin(), selected_.end(), std::size_t{0});
    }
    const ResultLayout layout{options_.results_dir, plan_.spec.name};
    layout.prepare();
    log_sweep_warnings(plan_, selected_);
    found_.resize(selected_.size());
    std::vector<std::size_t> jobs;
    for (std::size_t k = 0; k < selected_.size(); ++k) {
      const SweepJob& job = plan_.jobs.at(selected_[k]);
      if (!options_.force) found_[k] = find_job_result(layout, job);
      if (found_[k]) continue;
      to_run_.push_back(k);
      jobs.push_back(job.index);
      samples_to_run_ += job_samples(job);
      const Experiment& e = job.experiment;
      states_.emplace(job.index, JobState{k,
                                          ChunkAssembler(chunk_count(e, distributed_.chunk_samples),
                                                         e.D0_mps2.size(), e.scenario.followers),
                                          {},
                                          {},
                                          false});
    }
    chunks_ = plan_chunks(plan_, jobs, distributed_.chunk_samples);
    sweep_log().info(
        "sweep {}: {} job(s), {} to run, {} already done{}; {} chunk(s) of up to {} samples over "
        "{} MPI ranks{}",
        plan_.spec.name, selected_.size(), to_run_.size(), selected_.size() - to_run_.size(),
        options_.force ? " (--force: all rerun)" : "", chunks_.size(), distributed_.chunk_samples,
        ranks_, distributed_.root_computes ? "" : " (rank 0 coordinates only)");
    if (options_.progress) options_.progress->begin(to_run_.size(), samples_to_run_);
    threads_total_ = distributed_.root_computes ? threads_of(options_) : 0;
  }

  //! Answers requests until every worker (remote and local) has been told to stop.
  void serve() {
    std::optional<LocalWorker> local;
    if (distributed_.root_computes && !error_) {
      RunControl control;
      control.threads = options_.threads;
      control.cancel = options_.cancel;
      control.on_samples_done = [this](std::int64_t n) { local_samples_ += n; };
      local.emplace([this, control](std::size_t c) {
        const WorkChunk& w = chunks_[c];
        return run_job_range(plan_.jobs[w.job], w.first, w.count, control);
      });
    }
    int remote_active = ranks_ - 1;
    while (remote_active > 0 || (local && !local->stopped())) {
      if (cancelled(options_.cancel)) {
        local.reset();  // joins; its chunk throws Cancelled and is dropped
        throw Cancelled();
      }
      bool busy = false;
      if (local) {
        std::optional<std::pair<std::size_t, std::vector<Tally> > > r;
        try {
          r = local->collect();
        } catch (const Cancelled&) {
          throw;
        } catch (...) {
          fail(std::current_exception());
        }
        if (r) {
          try {
            chunk_done(r->first, std::move(r->second), false);
          } catch (...) {
            fail(std::current_exception());
          }
          busy = true;
        }
        if (local->wants_work()) {
          if (const auto c = next_chunk())
            local->give(*c);
          else
            local->stop();
          busy = true;
        }
      }
      if (const std::int64_t n = local_samples_.exchange(0); n > 0 && options_.progress)
        options_.progress->samples_done(n);
      int flag = 0;
      MPI_Status status;
      check(MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, comm_, &flag, &status), "MPI_Iprobe");
      if (flag) {
        busy = true;
        if (!answer(status)) --remote_active;
      }
      if (!busy) std::this_thread::sleep_for(kPollInterval);
    }
  }

  //! Receives one message from a worker and answers it with a chunk (true) or a stop (false).
  bool answer(const MPI_Status& status) {
    int size = 0;
    check(MPI_Get_count(&status, MPI_CHAR, &size), "MPI_Get_count");
    std::string text(static_cast<std::size_t>(size), '\0');
    const int source = status.MPI_SOURCE;
    check(MPI_Recv(text.data(), size, MPI_CHAR, source, status.MPI_TAG, comm_, MPI_STATUS_IGNORE),
          "MPI_Recv");
    try {
      if (status.MPI_TAG == kTagHello) {
        const auto hello = nlohmann::json::parse(text);
        if (hello.at("fingerprint").get<std::string>() != plan_fingerprint(plan_))
          throw std::runtime_error(
              fmt::format("MPI rank {} (host {}) planned another sweep than rank 0 (other sweep "
                          "file or version?)",
                          source, hello.value("host", "?")));
        threads_total_ += hello.at("threads").get<int>();
      } else if (status.MPI_TAG == kTagResult) {
        const auto r = nlohmann::json::parse(text);
        const auto c = r.at("chunk").get<std::size_t>();
        if (c >= chunks_.size())
          throw std::runtime_error(fmt::format("MPI rank {} sent an unknown chunk", source));
        std::vector<Tally> tallies;
        for (const auto& t : r.at("tallies"))
          tallies.push_back(tally_from_json(t, fmt::format("MPI rank {}", source)));
        chunk_done(c, std::move(tallies), true);
      } else if (status.MPI_TAG == kTagError) {
        throw std::runtime_error(fmt::format("MPI rank {}: {}", source, text));
      } else {
        throw std::runtime_error(
            fmt::format("MPI rank {} sent an unknown message (tag {})", source, status.MPI_TAG));
      }
    } catch (...) {
      fail(std::current_exception());
    }
    if (const auto c = next_chunk()) {
      const WorkChunk& w = chunks_[*c];
      const std::int64_t work[4] = {static_cast<std::int64_t>(*c), static_cast<std::int64_t>(w.job),
                                    w.first, w.count};
      check(MPI_Send(work, 4, MPI_INT64_T, source, kTagWork, comm_), "MPI_Send");
      return true;
    }
    const std::int64_t stop[4] = {-1, 0, 0, 0};
    check(MPI_Send(stop, 4, MPI_INT64_T, source, kTagStop, comm_), "MPI_Send");
    return false;
  }

  //! The next chunk to hand out (none after an error); starts its job's clock on its first chunk.
  std::optional<std::size_t> next_chunk() {
    if (error_ || next_ >= chunks_.size()) return std::nullopt;
    const std::size_t c = next_++;
    JobState& st = states_.at(chunks_[c].job);
    if (!st.begun) {
      st.begun = true;
      const SweepJob& job = plan_.jobs[chunks_[c].job];
      st.info = start_run(job.experiment.seed, options_.threads);
      st.started = Clock::now();
      if (options_.progress) options_.progress->job_begin(job, begun_++, to_run_.size());
    }
    return c;
  }

  //! Merges a finished chunk (remote: computed by another rank, whose samples progress has not
  //! seen yet); stores its job when that was the last chunk.
  void chunk_done(std::size_t c, std::vector<Tally> tallies, bool remote) {
    const WorkChunk& w = chunks_.at(c);
    const SweepJob& job = plan_.jobs[w.job];
    JobState& st = states_.at(w.job);
    if (remote && options_.progress)
      options_.progress->samples_done(w.count *
                                      static_cast<std::int64_t>(job.experiment.D0_mps2.size()));
    st.assembler.add(w.part, std::move(tallies));
    if (!st.assembler.complete()) return;
    finish_run(st.info);
    st.info.threads = threads_total_;
    nlohmann::json doc = job_document(job, st.assembler.tallies(), st.info);
    doc["provenance"]["mpi_ranks"] = ranks_;
    doc["provenance"]["chunk_samples"] = distributed_.chunk_samples;
    store_job_result(ResultLayout{options_.results_dir, plan_.spec.name}, job, doc);
    JobRecord rec;
    rec.index = job.index;
    rec.tallies = st.assembler.tallies();
    rec.stability = job_stability(job.experiment);
    rec.provenance = doc.at("provenance");
    found_[st.slot] = std::move(rec);
    if (options_.progress)
      options_.progress->job_end(job, ended_++, to_run_.size(), seconds_since(st.started));
  }

  void fail(std::exception_ptr e) {
    if (!error_) error_ = e;
  }

  const SweepPlan& plan_;
  const SweepRunOptions& options_;
  const DistributedOptions& distributed_;
  MPI_Comm comm_;
  int ranks_;
  std::vector<std::size_t> selected_, to_run_;
  std::vector<std::optional<JobRecord> > found_;
  std::int64_t samples_to_run_ = 0;
  std::map<std::size_t, JobState> states_;  //!< by job index, the jobs to run
  std::vector<WorkChunk> chunks_;
  std::size_t next_ = 0, begun_ = 0, ended_ = 0;
  int threads_total_ = 0;
  std::atomic<std::int64_t> local_samples_{0};
  std::exception_ptr error_;
};

//! Waits at a barrier without spinning (MPI_Barrier would), so finished ranks leave the cores to
//! those still computing.
void barrier_polling(MPI_Comm comm, const std::atomic<bool>* cancel) {
  MPI_Request request;
  check(MPI_Ibarrier(comm, &request), "MPI_Ibarrier");
  wait_polling(request, nullptr, cancel);
}

}  // namespace

std::optional<SweepRunSummary> run_sweep_distributed(const SweepPlan& plan,
                                                     const SweepRunOptions& options,
                                                     const DistributedOptions& requested) {
  if (!detect_mpi_launch().distributed()) return run_sweep(plan, options);
  DistributedOptions distributed = requested;
  distributed.chunk_samples = resolve_chunk_samples(requested.chunk_samples);
  int initialized = 0, finalized = 0;
  check(MPI_Initialized(&initialized), "MPI_Initialized");
  check(MPI_Finalized(&finalized), "MPI_Finalized");
  if (finalized) return run_sweep(plan, options);  // MPI cannot start twice in one process
  if (!initialized) {
    int provided = 0;
    check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  }
  MPI_Comm comm;
  check(MPI_Comm_dup(MPI_COMM_WORLD, &comm), "MPI_Comm_dup");
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  const auto finalize = [&] {
    MPI_Comm_free(&comm);
    if (!initialized) MPI_Finalize();
  };
  if (size == 1) {
    finalize();
    return run_sweep(plan, options);
  }
  // On Cancelled the ranks leave without the closing barrier: the launcher is ending them all.
  if (rank != 0) {
    run_worker(plan, options, comm);
    barrier_polling(comm, options.cancel);
    finalize();
    return std::nullopt;
  }
  std::exception_ptr error;
  SweepRunSummary summary;
  try {
    summary = Coordinator(plan, options, distributed, comm, size).run();
  } catch (const Cancelled&) {
    throw;
  } catch (...) {
    error = std::current_exception();  // the workers have all been stopped: leave together
  }
  barrier_polling(comm, options.cancel);
  finalize();
  if (error) std::rethrow_exception(error);
  return summary;
}

#endif  // PLATOON_HAVE_MPI

}  // namespace platoon
