// Chunks of the distributed sweep: they tile every job's samples, come costliest job first, and
// merged in any arrival order give the tallies of one whole run.
#include "sweep/work_chunks.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <random>

#include "kernel/simulate.h"
#include "sweep/sweep_plan.h"
#include "sweep/sweep_runner.h"
#include "sweep/sweep_spec.h"

using namespace platoon;

namespace {

SweepPlan tiny_plan(std::int64_t samples) {
  const nlohmann::json j = {{"name", "chunks"},
                            {"base", {{"coordination", "cacc"}, {"d", 4}, {"T", 5}, {"h", 0.01}}},
                            {"axes",
                             {{{"field", "followers"}, {"values", {3, 6}}},
                              {{"field", "r"}, {"values", {1, 3}}},
                              {{"field", "D0"}, {"values", {6.25, 8.75}}}}},
                            {"samples", samples},
                            {"seed", 11}};
  return plan_sweep(sweep_from_json(j, "work_chunks_test"));
}

}  // namespace

TEST_CASE("plan_chunks tiles every job's samples in fixed pieces, costliest job first") {
  const SweepPlan plan = tiny_plan(50);
  REQUIRE(plan.jobs.size() == 4);
  const std::vector<std::size_t> all = {0, 1, 2, 3};
  const auto chunks = plan_chunks(plan, all, 16);
  REQUIRE(chunks.size() == 4 * 4);  // 16 + 16 + 16 + 2
  for (std::size_t j = 0; j < 4; ++j) {
    std::int64_t next = 0;
    std::size_t part = 0;
    for (const auto& c : chunks)
      if (c.job == j) {
        CHECK(c.first == next);
        CHECK(c.part == part++);
        CHECK(c.count == std::min<std::int64_t>(16, 50 - c.first));
        next += c.count;
      }
    CHECK(next == 50);
    CHECK(part == chunk_count(plan.jobs[j].experiment, 16));
  }
  for (std::size_t k = 1; k < chunks.size(); ++k)
    CHECK(job_cost(plan.jobs[chunks[k - 1].job].experiment) >=
          job_cost(plan.jobs[chunks[k].job].experiment));
  // N = 6, r = 3 is the costliest, N = 3, r = 1 the cheapest
  CHECK(plan.jobs[chunks.front().job].experiment.scenario.followers == 6);
  CHECK(plan.jobs[chunks.front().job].experiment.scenario.r == 3);
  CHECK(plan.jobs[chunks.back().job].experiment.scenario.followers == 3);
  CHECK(plan.jobs[chunks.back().job].experiment.scenario.r == 1);
  CHECK(plan_chunks(plan, {2}, 1000).size() == 1);
  CHECK_THROWS(plan_chunks(plan, all, 0));
}

TEST_CASE("chunks merged in any order give the tallies of the whole job, bit for bit") {
  const SweepPlan plan = tiny_plan(40);
  const SweepJob& job = plan.jobs[3];
  RunControl control;
  control.threads = 1;
  const std::vector<Tally> whole = simulate(job.experiment, control);
  for (const std::int64_t size : {1, 7, 40}) {
    auto chunks = plan_chunks(plan, {3}, size);
    std::mt19937 shuffle(static_cast<unsigned>(size));
    std::shuffle(chunks.begin(), chunks.end(), shuffle);
    ChunkAssembler a(chunk_count(job.experiment, size), job.experiment.D0_mps2.size(),
                     job.experiment.scenario.followers);
    for (const auto& c : chunks) {
      CHECK_FALSE(a.complete());
      a.add(c.part, run_job_range(job, c.first, c.count, control));
    }
    REQUIRE(a.complete());
    CHECK(a.tallies() == whole);
  }
}

TEST_CASE("ChunkAssembler refuses a part twice, out of range, or of the wrong shape") {
  ChunkAssembler a(2, 1, 3);
  CHECK_THROWS(a.tallies());
  a.add(1, {Tally(3)});
  CHECK_THROWS(a.add(1, {Tally(3)}));
  CHECK_THROWS(a.add(2, {Tally(3)}));
  CHECK_THROWS(a.add(0, {Tally(3), Tally(3)}));
  a.add(0, {Tally(3)});
  CHECK(a.complete());
  CHECK_THROWS(a.add(0, {Tally(3)}));
}

TEST_CASE("resolve_chunk_samples: explicit, then PLATOON_CHUNK_SAMPLES, then the default") {
  ::unsetenv("PLATOON_CHUNK_SAMPLES");
  CHECK(resolve_chunk_samples(0) == kDefaultChunkSamples);
  CHECK(resolve_chunk_samples(12) == 12);
  ::setenv("PLATOON_CHUNK_SAMPLES", "64", 1);
  CHECK(resolve_chunk_samples(0) == 64);
  CHECK(resolve_chunk_samples(5) == 5);
  ::setenv("PLATOON_CHUNK_SAMPLES", "0", 1);
  CHECK_THROWS_AS(resolve_chunk_samples(0), std::invalid_argument);
  ::setenv("PLATOON_CHUNK_SAMPLES", "12x", 1);
  CHECK_THROWS_AS(resolve_chunk_samples(0), std::invalid_argument);
  ::unsetenv("PLATOON_CHUNK_SAMPLES");
}
