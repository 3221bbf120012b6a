#include "sweep/mpi/mpi_worker.h"

#ifdef PLATOON_HAVE_MPI

#include <fmt/format.h>

#include <array>
#include <nlohmann/json.hpp>
#include <thread>

#include "core/parallel.h"
#include "core/pmf.h"
#include "io/json_text.h"
#include "io/provenance.h"
#include "sweep/cache/proposal_store.h"
#include "sweep/mpi/mpi_transport.h"
#include "sweep/mpi/task_pool.h"

namespace platoon {

namespace {

//! A kTagProposal message: the proposal rank 0 tuned for a (job, D0), checked as a proposal file
//! is, into `store`.
void adopt_proposal(const SweepPlan& plan, const std::string& text, ProposalStore& store) {
  const nlohmann::json m = parse_json_text(text, "MPI rank 0");
  const SweepJob& job = plan.jobs.at(m.at("job").get<std::size_t>());
  const Scenario& s = job.experiment.scenario;
  const double D0 = job.experiment.D0_mps2.at(m.at("point").get<std::size_t>());
  std::string why;
  std::optional<CrossEntropyResult> r =
      proposal_from_text(m.at("proposal").get<std::string>(), job.id, D0, s.followers,
                         static_cast<int>(Pmf(s.decel).values().size()), &why);
  if (!r)
    throw std::runtime_error(
        fmt::format("MPI rank 0 sent a proposal for job {} at D0 = {} that {}", job.id, D0, why));
  store.adopt(job.id, D0, std::move(*r));
}

}  // namespace

void run_mpi_worker(const SweepPlan& plan, const SweepRunOptions& options, MPI_Comm comm) {
  const int threads = options.threads > 0 ? options.threads : hardware_threads();
  RunControl control;
  control.threads = 1;
  control.pilot_threads = threads;  // a pilot's other threads wait for its proposal
  control.cancel = options.cancel;
  // Rank 0 tunes each cross-entropy proposal and sends it before the first task that needs it
  // (kTagProposal): adopted here, never tuned again (issue 36).
  const auto proposals =
      std::make_shared<ProposalStore>(ProposalStore::of_results(options.results_dir));
  const BlockCompute compute = options.compute ? options.compute : cached_block_compute(proposals);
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
    if (flag && status.MPI_TAG == mpi::kTagProposal) {
      busy = true;
      adopt_proposal(plan, mpi::receive_text(status, comm), *proposals);
    } else if (flag) {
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
