// Importance sampling (model/proposal.h, stats/weighted_tally.h): the weighted tallies do not
// depend on how the work is split, and each sample's weight and outcome are the reference's.
#include <catch2/catch.hpp>
#include <cmath>

#include "kernel/batch_kernel.h"
#include "kernel/cross_entropy.h"
#include "kernel/reference.h"
#include "kernel/simulate.h"
#include "stats/metrics.h"

using namespace platoon;

namespace {

Experiment importance_experiment(ProposalKind kind) {
  Experiment e;
  e.scenario.followers = 5;
  e.scenario.d_m = 4;
  e.scenario.r = 2;
  e.scenario.T_s = 20;
  e.scenario.decel.sigma_mps2 = 0.6;
  e.scenario.sampling.method = SamplingMethod::importance;
  e.scenario.sampling.proposal = kind;
  e.scenario.sampling.pilot_samples = 200;
  e.D0_mps2 = {7.25, 9.75};
  e.samples = 700;
  e.seed = 2024;
  return e;
}

}  // namespace

TEST_CASE(
    "importance sampling: tallies are bit-identical for any thread count, batch size and "
    "chunk size",
    "[simulate][importance]") {
  for (ProposalKind kind : {ProposalKind::tilt, ProposalKind::cross_entropy}) {
    Experiment e = importance_experiment(kind);
    e.scenario.event.at_or_behind = kind == ProposalKind::tilt ? 1 : 2;
    RunControl base;
    base.threads = 1;
    const std::vector<Tally> expected = simulate(e, base);
    REQUIRE(expected[1].weighted.on);
    REQUIRE(expected[1].weighted.event_samples > 0);
    for (int threads : {1, 2})
      for (int lanes : {1, 16, 100})
        for (std::int64_t chunk : {64, 333}) {
          RunControl c;
          c.threads = threads;
          c.lanes = lanes;
          c.chunk_samples = chunk;
          INFO("proposal " << proposal_kind_name(kind) << " threads " << threads << " lanes "
                           << lanes << " chunk " << chunk);
          REQUIRE(simulate(e, c) == expected);
        }
    // Blocks of any split, merged, are the whole range (what a sweep's cache and shards do).
    for (std::size_t point = 0; point < e.D0_mps2.size(); ++point) {
      Tally merged(e.scenario.followers);
      for (auto [first, count] :
           {std::pair<std::int64_t, std::int64_t>{0, 250}, {250, 1}, {251, 449}})
        merged.merge(
            simulate_block(e.scenario, e.D0_mps2[point], e.seed, first, count, base, false).tally);
      CHECK(merged == expected[point]);
    }
  }
}

TEST_CASE("importance sampling: each lane's weight and outcome are the reference's",
          "[importance]") {
  Experiment e = importance_experiment(ProposalKind::tilt);
  e.scenario.sampling.tilt_per_mps2 = 1.5;
  const Scenario& s = e.scenario;
  const Pmf pmf(s.decel);
  const Proposal q = Proposal::from_spec(pmf, s.sampling, s.followers);
  const FollowerDraw draw(s, pmf, e.seed, q);
  BatchKernel k(s, 9.75, e.seed, 32);
  REQUIRE(k.run(100, 32));
  int hits = 0;
  for (int j = 0; j < 32; ++j) {
    const std::vector<FollowerParams> f = draw.draw_all(100 + static_cast<std::uint64_t>(j));
    double w = 1;
    for (const FollowerParams& x : f) w *= x.weight;
    CHECK(k.weight(j) == w);
    const SampleOutcome ref =
        reference_run(s, 9.75, f, e.seed, 100 + static_cast<std::uint64_t>(j));
    const SampleOutcome got = k.outcome(j);
    CHECK(got.collided == ref.collided);
    hits += ref.collisions() > 0;
  }
  CHECK(hits > 0);
}

TEST_CASE("cross-entropy tuning is a pure function of (scenario, D0, seed)", "[importance]") {
  const Experiment e = importance_experiment(ProposalKind::cross_entropy);
  const CrossEntropyResult a = tune_cross_entropy(e.scenario, 9.75, 5);
  const CrossEntropyResult b = tune_cross_entropy(e.scenario, 9.75, 5);
  CHECK(a.table == b.table);
  CHECK(a.levels == b.levels);
  CHECK(a.pilot_samples == 200 * static_cast<std::int64_t>(a.levels.size()));
  CHECK(a.reached);
  // The levels rise to the event (0) round by round.
  for (std::size_t i = 1; i < a.levels.size(); ++i) CHECK(a.levels[i] >= a.levels[i - 1]);
  const Scenario t = tuned_scenario(e.scenario, 9.75, 5);
  CHECK(t.sampling.proposal == ProposalKind::table);
  CHECK(t.sampling.table == a.table);
  CHECK(t.sampling.pilot_samples_used == a.pilot_samples);
  CHECK(tuned_scenario_cached("job", e.scenario, 9.75, 5).sampling.table == a.table);
}

TEST_CASE("cross-entropy tuning gives the same proposal on any number of threads",
          "[importance]") {
  // The pilot's platoons run on parallel_for (a round of 200 on up to 7 threads); each keeps its
  // score and weight by index, so the elite and g cannot depend on who simulated what.
  Experiment e = importance_experiment(ProposalKind::cross_entropy);
  e.scenario.event.at_or_behind = 2;
  const CrossEntropyResult one = tune_cross_entropy(e.scenario, 7.25, 11, 1);
  REQUIRE(one.levels.size() >= 2);  // more than one round, so later rounds read earlier g
  for (int threads : {2, 3, 7}) {
    INFO("threads = " << threads);
    const CrossEntropyResult many = tune_cross_entropy(e.scenario, 7.25, 11, threads);
    CHECK(many.table == one.table);
    CHECK(many.levels == one.levels);
    CHECK(many.pilot_samples == one.pilot_samples);
    CHECK(many.reached == one.reached);
  }
  // A cancelled pilot stops with Cancelled, not with a half-tuned proposal.
  const std::atomic<bool> cancel{true};
  CHECK_THROWS_AS(tune_cross_entropy(e.scenario, 7.25, 11, 2, &cancel), Cancelled);
}

TEST_CASE("crude sampling keeps no weighted tally and a crude event behind follower k counts it",
          "[importance]") {
  Experiment e = importance_experiment(ProposalKind::tilt);
  e.scenario.sampling = SamplingSpec{};
  const std::vector<Tally> crude = simulate(e);
  CHECK_FALSE(crude[1].weighted.on);
  e.scenario.event.at_or_behind = 2;
  const std::vector<Tally> behind = simulate(e);
  REQUIRE(behind[1].weighted.on);
  // The event's samples: those where some follower 2..N hit the vehicle ahead.
  std::int64_t want = 0;
  BatchKernel k(e.scenario, 9.75, e.seed, 100);
  for (std::int64_t b = 0; b < e.samples; b += 100) {
    k.run(static_cast<std::uint64_t>(b), 100);
    for (int j = 0; j < 100; ++j) {
      const SampleOutcome o = k.outcome(j);
      bool any = false;
      for (int l = 2; l <= e.scenario.followers; ++l)
        any = any || o.collided[static_cast<std::size_t>(l - 1)];
      want += any;
    }
  }
  CHECK(behind[1].weighted.event_samples == want);
  CHECK(summarize(behind[1]).p_collision.mean ==
        static_cast<double>(want) / static_cast<double>(e.samples));
  // The other metrics are crude's.
  CHECK(behind[1].collided == crude[1].collided);
  CHECK(summarize(behind[1]).expected_collisions.mean ==
        summarize(crude[1]).expected_collisions.mean);
}
