#include "sweep/mpi/mpi_worker.h"

#ifdef PLATOON_HAVE_MPI

#include <array>
#include <nlohmann/json.hpp>
#include <thread>

#include "core/parallel.h"
#include "io/provenance.h"
#include "sweep/mpi/mpi_transport.h"
#include "sweep/mpi/task_pool.h"

namespace platoon {

void run_mpi_worker(const SweepPlan& plan, const SweepRunOptions& options, MPI_Comm comm) {
  const int threads = options.threads > 0 ? options.threads : hardware_threads();
  RunControl control;
  control.threads = 1;
  control.pilot_threads = threads;  // a pilot's other threads wait for its proposal
  control.cancel = options.cancel;
  const BlockCompute compute =
      options.compute ? options.compute : cached_block_compute(options.results_dir);
  TaskPool pool(threads, [&](const BlockTask& t) { return compute(plan, t, control); });
  const nlohmann::json hello = {
      {"fingerprint", plan_fingerprint(plan)}, {"threads", threads}, {"host", host_name()}};
  mpi::send_text(hello.dump(), mpi::kTagHello, 0, comm, options.cancel);
  for (;;) {
    bool busy = false;
    while (std::optional<TaskResult> r = pool.collect()) {
      busy = true;
      if (r->cancelled) throw Cancelled();
      if (r->computed)
        mpi::send_text(computed_to_text(r->task.id, *r->computed), mpi::kTagResult, 0, comm,
                       options.cancel);
      else
        mpi::send_text(nlohmann::json({{"task", r->task.id}, {"error", r->error}})
                           .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace),
                       mpi::kTagError, 0, comm, options.cancel);
    }
    int flag = 0;
    MPI_Status status;
    mpi::check(MPI_Iprobe(0, MPI_ANY_TAG, comm, &flag, &status), "MPI_Iprobe");
    if (flag) {
      busy = true;
      std::array<std::int64_t, 6> m{};
      mpi::check(MPI_Recv(m.data(), 6, MPI_INT64_T, 0, status.MPI_TAG, comm, MPI_STATUS_IGNORE),
                 "MPI_Recv");
      if (status.MPI_TAG == mpi::kTagStop) return;
      pool.give(task_from_message(m));
    }
    if (options.cancel && options.cancel->load()) throw Cancelled();
    if (!busy) std::this_thread::sleep_for(mpi::kPollInterval);
  }
}

}  // namespace platoon

#endif  // PLATOON_HAVE_MPI
