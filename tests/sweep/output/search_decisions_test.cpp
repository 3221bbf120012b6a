// Searches that decide (issues 34 and 36): an indifference zone around p0 (a zone verdict is
// never given outside the zone), the crude fall-back of an importance probe that sees no event,
// and "none in the grid" only where a probe has shown the claim false.

#include <catch2/catch.hpp>
#include <cmath>

#include "stats/seeded_uniform.h"
#include "stats/threshold_verdict.h"
#include "sweep/cache/cache_layout.h"
#include "sweep/output/grid_search.h"
#include "sweep/run/threshold_target.h"

using namespace platoon;

namespace {

//! The blocks a probe rule takes on Bernoulli(P) draws, read by threshold_stop.
ThresholdPoint probe_on(double P, const ThresholdSpec& t, test::SeededUniform& u) {
  std::vector<BlockSums> blocks;
  std::int64_t done = 0;
  while (threshold_samples_wanted(t, done, blocks) > done) {
    BlockSums s;
    s.samples = kBlockSamples;
    s.collided = u.binomial(kBlockSamples, P);
    blocks.push_back(s);
    done += kBlockSamples;
  }
  return threshold_stop(t, blocks);
}

}  // namespace

TEST_CASE("a zone verdict says the sequence lies inside the zone, never otherwise",
          "[sweep][search][zone]") {
  // Property over the whole range of intervals, thresholds and zones.
  test::SeededUniform u(34);
  int zones = 0;
  for (int k = 0; k < 200000; ++k) {
    const double p0 = 1e-6 + (1 - 2e-6) * u();
    const double zone = u() < 0.2 ? 0.0 : u() * std::min(p0, 1 - p0);
    double a = u(), b = u();
    if (u() < 0.5) a = p0 + (a - 0.5) * 4 * zone, b = p0 + (b - 0.5) * 4 * zone;  // near p0
    const Interval cs{std::min(a, b), std::max(a, b)};
    const ThresholdVerdict v = threshold_verdict(cs, p0, zone);
    if (v == ThresholdVerdict::within_zone) {
      ++zones;
      REQUIRE(zone > 0);
      REQUIRE(cs.lo >= p0 - zone);
      REQUIRE(cs.hi <= p0 + zone);
      REQUIRE(cs.lo <= p0);
      REQUIRE(cs.hi >= p0);
    }
    if (v == ThresholdVerdict::below) REQUIRE(cs.hi < p0);
    if (v == ThresholdVerdict::above) REQUIRE(cs.lo > p0);
  }
  CHECK(zones > 1000);  // not vacuous
}

TEST_CASE("over many seeds, a zone verdict outside the zone is as rare as a wrong verdict",
          "[sweep][search][zone]") {
  // A zone verdict where the true P lies outside [p0 - zone, p0 + zone] is wrong: its sequence
  // excluded P. At confidence 0.9 that must happen in at most alpha of the runs (+ 3 se); inside
  // the zone the verdict must come, and sooner than the cap.
  ThresholdSpec t;
  t.p0 = 0.05;
  t.zone = 0.01;
  t.confidence = 0.9;
  t.max_samples = 200000;
  const int runs = 400;
  const double alpha = 1 - t.confidence;
  const double se = std::sqrt(alpha * (1 - alpha) / runs);
  for (double P : {0.036, 0.064, 0.03, 0.07}) {  // outside the zone, near its edges
    int wrong = 0;
    for (int seed = 0; seed < runs; ++seed) {
      test::SeededUniform u(7'000'003ULL * static_cast<std::uint64_t>(seed) + 11);
      const ThresholdPoint p = probe_on(P, t, u);
      wrong += p.verdict == ThresholdVerdict::within_zone ? 1 : 0;
      if (p.verdict == ThresholdVerdict::within_zone) {
        REQUIRE(p.cs.lo >= t.p0 - t.zone);
        REQUIRE(p.cs.hi <= t.p0 + t.zone);
      }
    }
    INFO("P = " << P << ": zone verdicts " << wrong << " of " << runs);
    CHECK(wrong <= (alpha + 3 * se) * runs);
  }
  int in_zone = 0;
  std::int64_t samples = 0;
  for (int seed = 0; seed < 100; ++seed) {
    test::SeededUniform u(9'000'011ULL * static_cast<std::uint64_t>(seed) + 5);
    const ThresholdPoint p = probe_on(0.0496, t, u);  // the probe: 0.8 se from 0.05
    in_zone += p.verdict == ThresholdVerdict::within_zone ? 1 : 0;
    samples += p.samples;
  }
  CHECK(in_zone >= 85);
  CHECK(samples / 100 < t.max_samples / 2);  // the zone stops it well before the cap
}

TEST_CASE("a search with a zone stops at a probe within it, and the answer says so",
          "[sweep][search][zone]") {
  const std::vector<double> grid = {1, 2, 3, 4, 5, 6, 7, 8};
  const std::vector<double> P = {0.3, 0.2, 0.12, 0.08, 0.0496, 0.03, 0.01, 0.0};
  ThresholdSpec t;
  t.p0 = 0.05;
  t.zone = 0.01;
  t.max_samples = 400000;
  GridBisection b(grid, SearchWant::smallest, t);
  while (!b.done()) {
    test::SeededUniform u(100 + b.next());
    b.record(probe_on(P[b.next()], b.probe(), u));
  }
  const SearchResult r = b.result();
  REQUIRE(r.answer);
  CHECK(grid[*r.answer] == 5);
  CHECK(r.answer_in_zone);
  CHECK(r.last_failing == std::optional<std::size_t>(3));
  std::int64_t n = 0;
  for (const SearchProbe& p : r.probes) n += p.point.samples;
  // Without the zone the same search spends the cap on the undecided probe.
  ThresholdSpec plain = t;
  plain.zone = 0;
  GridBisection c(grid, SearchWant::smallest, plain);
  while (!c.done()) {
    test::SeededUniform u(100 + c.next());
    c.record(probe_on(P[c.next()], c.probe(), u));
  }
  std::int64_t m = 0;
  for (const SearchProbe& p : c.result().probes) m += p.point.samples;
  INFO("samples with the zone " << n << ", without " << m);
  CHECK(n * 2 <= m);
  CHECK_FALSE(c.result().answer_in_zone);
}

TEST_CASE("an importance probe that sees no event falls back to crude sampling",
          "[sweep][search][importance]") {
  ThresholdSpec t;
  t.p0 = 0.05;
  t.max_samples = 20000;
  const ThresholdSpec probe = probe_target(t, 8);
  REQUIRE(probe.crude_fallback);
  // Weighted blocks with no event: the probe closes once a crude sequence with no event would
  // have decided, says "no event", and claims nothing.
  std::vector<BlockSums> blocks;
  std::int64_t done = 0;
  while (threshold_samples_wanted(probe, done, blocks) > done) {
    BlockSums s;
    s.samples = kBlockSamples;
    s.weighted = true;
    blocks.push_back(s);
    done += kBlockSamples;
  }
  const ThresholdPoint none = threshold_stop(probe, blocks);
  CHECK(none.no_event);
  CHECK(none.verdict == ThresholdVerdict::undecided);
  CHECK(none.samples == no_event_samples(probe, kBlockSamples));
  CHECK(none.samples < t.max_samples);
  CHECK(none.stopped_by() == "no event");
  // A plain threshold target (not a search's probe) is unchanged: it samples to the cap.
  std::vector<BlockSums> capped;
  done = 0;
  while (threshold_samples_wanted(t, done, capped) > done) {
    BlockSums s;
    s.samples = kBlockSamples;
    s.weighted = true;
    capped.push_back(s);
    done += kBlockSamples;
  }
  CHECK(done == t.max_samples);
  CHECK_FALSE(threshold_stop(t, capped).no_event);
  // The bisection probes the value again, crude, and reads the crude verdict.
  const std::vector<double> grid = {1, 2, 3, 4, 5, 6, 7, 8};
  GridBisection b(grid, SearchWant::smallest, t);
  const std::size_t first = b.next();
  b.record(none);
  CHECK(b.next_crude());
  CHECK(b.next() == first);
  test::SeededUniform u(3);
  b.record(probe_on(0.0, b.probe(), u));  // crude: P = 0 there, decided below
  CHECK_FALSE(b.next_crude());
  CHECK_FALSE(b.done());
  CHECK(b.next() != first);
  while (!b.done()) {
    test::SeededUniform v(40 + b.next());
    b.record(probe_on(grid[b.next()] >= 4 ? 0.0 : 0.3, b.probe(), v));
  }
  const SearchResult r = b.result();
  REQUIRE(r.answer);
  CHECK(grid[*r.answer] == 4);
  CHECK(r.probes.at(1).crude);
  CHECK_FALSE(r.probes.at(0).crude);
}

TEST_CASE("none in the grid only where the favourable end was shown to fail", "[sweep][search]") {
  const std::vector<double> grid = {1, 2, 3, 4};
  ThresholdSpec t;
  t.p0 = 0.05;
  t.max_samples = 1000;  // too few to decide P = 0.05
  GridBisection undecided(grid, SearchWant::smallest, t);
  test::SeededUniform u(8);
  undecided.record(probe_on(0.05, undecided.probe(), u));
  REQUIRE(undecided.done());
  CHECK_FALSE(undecided.result().answer);
  CHECK_FALSE(undecided.result().none_shown);  // undecided, not "none in the grid"
  GridBisection refuted(grid, SearchWant::smallest, t);
  refuted.record(probe_on(0.5, refuted.probe(), u));
  REQUIRE(refuted.done());
  CHECK_FALSE(refuted.result().answer);
  CHECK(refuted.result().none_shown);
  // A no-event importance probe at the favourable end is no failure: its crude fall-back runs.
  GridBisection fallback(grid, SearchWant::smallest, t);
  ThresholdPoint none;
  none.no_event = true;
  none.samples = 500;
  fallback.record(none);
  CHECK_FALSE(fallback.done());
  CHECK(fallback.next_crude());
}
