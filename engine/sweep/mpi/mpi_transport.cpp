#include "sweep/mpi/mpi_transport.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <thread>

#include "io/json_text.h"
#include "io/tally_json.h"
#include "kernel/simulate.h"
#include "model/validation_error.h"
#include "sweep/cache/record_codec.h"
#include "sweep/plan/job_id.h"

namespace platoon {

std::string plan_fingerprint(const SweepPlan& plan) {
  std::string ids;
  for (const auto& job : plan.jobs) ids += job.id + "\n";
  return fmt::format("{}/{}", hex64(fnv1a_64(ids)), plan.jobs.size());
}

std::array<std::int64_t, 6> task_message(const BlockTask& t) {
  return {static_cast<std::int64_t>(t.id),
          static_cast<std::int64_t>(t.job),
          static_cast<std::int64_t>(t.point),
          t.block,
          t.have,
          t.count};
}

BlockTask task_from_message(const std::array<std::int64_t, 6>& m) {
  BlockTask t;
  t.id = static_cast<std::size_t>(m[0]);
  t.job = static_cast<std::size_t>(m[1]);
  t.point = static_cast<std::size_t>(m[2]);
  t.block = m[3];
  t.have = m[4];
  t.count = m[5];
  return t;
}

std::string computed_to_text(std::size_t task_id, const ComputedBlock& c) {
  const nlohmann::json j = {{"task", task_id},
                            {"tally", tally_to_json(c.outcome.tally)},
                            {"records", encode_sample_records(c.outcome.samples)},
                            {"provenance", c.provenance},
                            {"proposal", c.proposal}};
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::pair<std::size_t, ComputedBlock> computed_from_text(const std::string& text,
                                                         const std::string& where) {
  const nlohmann::json j = parse_json_text(text, where);
  try {
    ComputedBlock c;
    const auto id = j.at("task").get<std::size_t>();
    c.outcome.tally = tally_from_json(j.at("tally"), where);
    c.outcome.samples = decode_sample_records(j.at("records").get<std::string>(),
                                              static_cast<std::size_t>(c.outcome.tally.samples));
    c.provenance = j.at("provenance");
    c.proposal = j.at("proposal").get<std::string>();
    return {id, std::move(c)};
  } catch (const ValidationError&) {
    throw;
  } catch (const std::exception& e) {
    throw ValidationError(fmt::format("{}: a malformed result: {}", where, e.what()));
  }
}

}  // namespace platoon

#ifdef PLATOON_HAVE_MPI

namespace platoon::mpi {

void check(int rc, const char* what) {
  if (rc != MPI_SUCCESS)
    throw std::runtime_error(fmt::format("MPI: {} failed (error {})", what, rc));
}

void wait_polling(MPI_Request& request, MPI_Status* status, const std::atomic<bool>* cancel) {
  for (;;) {
    int done = 0;
    check(MPI_Test(&request, &done, status ? status : MPI_STATUS_IGNORE), "MPI_Test");
    if (done) return;
    if (cancel && cancel->load()) throw Cancelled();
    std::this_thread::sleep_for(kPollInterval);
  }
}

void send_text(const std::string& text, int tag, int dest, MPI_Comm comm,
               const std::atomic<bool>* cancel) {
  MPI_Request request;
  check(MPI_Isend(text.data(), static_cast<int>(text.size()), MPI_CHAR, dest, tag, comm, &request),
        "MPI_Isend");
  wait_polling(request, nullptr, cancel);
}

void PendingSends::post(std::string text, int tag, int dest, MPI_Comm comm) {
  Send& s = sends_.emplace_back();
  s.text = std::move(text);
  check(MPI_Isend(s.text.data(), static_cast<int>(s.text.size()), MPI_CHAR, dest, tag, comm,
                  &s.request),
        "MPI_Isend");
}

void PendingSends::poll() {
  for (auto it = sends_.begin(); it != sends_.end();) {
    int done = 0;
    check(MPI_Test(&it->request, &done, MPI_STATUS_IGNORE), "MPI_Test");
    it = done ? sends_.erase(it) : std::next(it);
  }
}

void PendingSends::wait_all(const std::atomic<bool>* cancel) {
  for (Send& s : sends_) wait_polling(s.request, nullptr, cancel);
  sends_.clear();
}

PendingSends::~PendingSends() {
  if (sends_.empty()) return;
  // Left on an error or a signal, with the run ending: a send still out may yet read its text,
  // so the texts are kept (leaked) rather than freed under it, and the requests let go.
  auto* kept = new std::list<Send>(std::move(sends_));
  for (Send& s : *kept)
    if (s.request != MPI_REQUEST_NULL) MPI_Request_free(&s.request);
}

void send_task(const std::array<std::int64_t, 6>& m, int tag, int dest, MPI_Comm comm) {
  check(MPI_Send(m.data(), 6, MPI_INT64_T, dest, tag, comm), "MPI_Send");
}

std::string receive_text(const MPI_Status& probed, MPI_Comm comm) {
  int size = 0;
  check(MPI_Get_count(&probed, MPI_CHAR, &size), "MPI_Get_count");
  std::string text(static_cast<std::size_t>(size), '\0');
  check(MPI_Recv(text.data(), size, MPI_CHAR, probed.MPI_SOURCE, probed.MPI_TAG, comm,
                 MPI_STATUS_IGNORE),
        "MPI_Recv");
  return text;
}

void barrier_polling(MPI_Comm comm, const std::atomic<bool>* cancel) {
  MPI_Request request;
  check(MPI_Ibarrier(comm, &request), "MPI_Ibarrier");
  wait_polling(request, nullptr, cancel);
}

}  // namespace platoon::mpi

#endif  // PLATOON_HAVE_MPI
