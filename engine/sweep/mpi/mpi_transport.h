#pragma once
//! The messages of a distributed sweep (mpi_sweep.h) and how they travel between ranks.
//!
//!   worker -> rank 0   kTagHello   {"fingerprint", "threads", "host"} (JSON text), once
//!   rank 0 -> worker   kTagWork    a task: 6 int64 {id, job, point, block, have, count}
//!   rank 0 -> worker   kTagProposal {"job", "point", "proposal": proposal_to_text(...)}: a
//!                                 cross-entropy proposal rank 0 tuned, sent before the first task
//!                                 of that (job, D0) the worker gets, so that it never tunes it
//!   worker -> rank 0   kTagResult  computed_to_text: {"task", "tally", "records", "provenance",
//!                                 "proposal"}
//!   worker -> rank 0   kTagError   {"task", "error"}: the task failed (its job fails, not the run)
//!   rank 0 -> worker   kTagStop    6 int64, ignored: no more work
//!
//! Rank 0 hands a worker at most as many tasks as it has threads; the worker computes them in a
//! task pool (task_pool.h) and answers each. Waiting ranks poll (MPI_Test / MPI_Iprobe between
//! sleeps of kPollInterval) rather than block in MPI, whose blocking calls spin a core: on
//! oversubscribed machines that core would be taken from the ranks computing. Only each rank's
//! main thread calls MPI (MPI_THREAD_FUNNELED).

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>
#include <utility>

#include "sweep/plan/sweep_plan.h"
#include "sweep/run/work_list.h"

namespace platoon {

//! A hash of every job id and the plan's size: ranks that planned another sweep (another file or
//! version) differ and are refused.
std::string plan_fingerprint(const SweepPlan& plan);

//! A task as the kTagWork message carries it, and back.
std::array<std::int64_t, 6> task_message(const BlockTask& task);
BlockTask task_from_message(const std::array<std::int64_t, 6>& m);

//! A computed task as text (lossless: the tally as io/tally_json.h writes it, the records as
//! record_codec.h encodes them), and back; the reader throws ValidationError naming `where`.
std::string computed_to_text(std::size_t task_id, const ComputedBlock& computed);
std::pair<std::size_t, ComputedBlock> computed_from_text(const std::string& text,
                                                         const std::string& where);

}  // namespace platoon

#ifdef PLATOON_HAVE_MPI

#include <mpi.h>

#include <list>

namespace platoon::mpi {

enum Tag : int {
  kTagHello = 1,
  kTagResult = 2,
  kTagError = 3,
  kTagWork = 4,
  kTagStop = 5,
  kTagProposal = 6
};

//! How long a waiting rank sleeps between polls: short against a block (tens of milliseconds),
//! long enough that a waiting rank uses no measurable CPU.
inline constexpr auto kPollInterval = std::chrono::microseconds(200);

//! Throws std::runtime_error "MPI: <what> failed" unless rc is MPI_SUCCESS.
void check(int rc, const char* what);
//! Waits for a request by testing it between sleeps; throws Cancelled when `cancel` is set.
void wait_polling(MPI_Request& request, MPI_Status* status, const std::atomic<bool>* cancel);
//! Sends text to a rank and waits (polling) until it is sent.
void send_text(const std::string& text, int tag, int dest, MPI_Comm comm,
               const std::atomic<bool>* cancel);
//! Sends a 6-int64 message (a task or a stop).
void send_task(const std::array<std::int64_t, 6>& m, int tag, int dest, MPI_Comm comm);
//! Texts sent without waiting for their receiver (MPI_Isend), each kept alive until it is out:
//! rank 0's proposals, which a worker busy sending its own result could not take at once (two
//! ranks each waiting on the other's send would hang).
class PendingSends {
 public:
  void post(std::string text, int tag, int dest, MPI_Comm comm);
  //! Drops the sends that are done.
  void poll();
  //! Waits (polling) until every send is done; throws Cancelled when `cancel` is set.
  void wait_all(const std::atomic<bool>* cancel);
  ~PendingSends();

 private:
  struct Send {
    std::string text;
    MPI_Request request = MPI_REQUEST_NULL;
  };
  std::list<Send> sends_;
};

//! Receives the text message that `probed` (from MPI_Iprobe) announced.
std::string receive_text(const MPI_Status& probed, MPI_Comm comm);
//! A barrier without spinning (MPI_Ibarrier, polled), so finished ranks leave their cores to the
//! ranks still computing.
void barrier_polling(MPI_Comm comm, const std::atomic<bool>* cancel);

}  // namespace platoon::mpi

#endif  // PLATOON_HAVE_MPI
