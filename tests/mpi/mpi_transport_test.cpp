// What travels between ranks: tasks and computed blocks survive the trip bit for bit, and a rank
// that planned another sweep is told apart by the plan's fingerprint.

#include "sweep/mpi/mpi_transport.h"

#include <catch2/catch.hpp>
#include <chrono>
#include <nlohmann/json.hpp>
#include <thread>

#include "model/validation_error.h"
#include "sweep/mpi/task_pool.h"
#include "sweep/plan/sweep_plan.h"
#include "sweep/spec/sweep_spec.h"

using namespace platoon;

namespace {

SweepPlan tiny_plan(std::int64_t seed) {
  const nlohmann::json j = {
      {"name", "transport"},
      {"base", {{"coordination", "cacc"}, {"d", 2}, {"T", 5}, {"h", 0.01}}},
      {"axes",
       {{{"field", "followers"}, {"values", {3, 6}}}, {{"field", "D0"}, {"values", {6.25, 9.25}}}}},
      {"samples", 700},
      {"seed", seed}};
  return plan_sweep(sweep_from_json(j, "mpi_transport_test"));
}

}  // namespace

TEST_CASE("tasks and computed blocks travel losslessly", "[mpi]") {
  const SweepPlan plan = tiny_plan(11);
  BlockTask t;
  t.id = 42;
  t.job = 1;
  t.point = 1;
  t.block = 1;
  t.have = 20;
  t.count = 200;
  const BlockTask back = task_from_message(task_message(t));
  CHECK(back.id == 42);
  CHECK(back.job == 1);
  CHECK(back.point == 1);
  CHECK(back.begin() == 520);
  CHECK(back.samples() == 180);
  const ComputedBlock c = compute_block_task(plan, back, RunControl{});
  REQUIRE(c.outcome.tally.collided > 0);
  const auto [id, again] = computed_from_text(computed_to_text(42, c), "MPI rank 1");
  CHECK(id == 42);
  CHECK(again.outcome.tally == c.outcome.tally);
  CHECK(again.outcome.samples == c.outcome.samples);
  CHECK(again.provenance.at("samples") == nlohmann::json({520, 700}));
  CHECK_THROWS_AS(computed_from_text("{\"task\": 1}", "MPI rank 1"), ValidationError);
  CHECK_THROWS_AS(computed_from_text("{", "MPI rank 1"), ValidationError);
}

TEST_CASE("the plan's fingerprint tells another sweep apart", "[mpi]") {
  CHECK(plan_fingerprint(tiny_plan(11)) == plan_fingerprint(tiny_plan(11)));
  CHECK(plan_fingerprint(tiny_plan(11)) != plan_fingerprint(tiny_plan(12)));
}

TEST_CASE("a task pool computes what it is given, failures and all", "[mpi]") {
  const SweepPlan plan = tiny_plan(11);
  TaskPool pool(2, [&](const BlockTask& t) {
    if (t.id == 3) throw std::runtime_error("bad block");
    return compute_block_task(plan, t, RunControl{});
  });
  for (std::size_t k = 0; k < 4; ++k) {
    BlockTask t;
    t.id = k;
    t.job = k % 2;
    t.block = 0;
    t.count = 100;
    pool.give(t);
  }
  std::vector<TaskResult> done;
  while (done.size() < 4)
    if (auto r = pool.collect())
      done.push_back(std::move(*r));
    else
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
  CHECK(pool.outstanding() == 0);
  for (const auto& r : done) {
    INFO(r.task.id);
    CHECK(r.computed.has_value() == (r.task.id != 3));
    if (r.task.id == 3) CHECK(r.error == "bad block");
    if (r.computed) CHECK(r.computed->outcome.tally.samples == 100);
  }
}
