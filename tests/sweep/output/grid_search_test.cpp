// Design search by bisection: against a full grid evaluation of the same (deterministic) probes,
// the answer and its bracket agree; at most 1 + ceil(log2 g) probes run, each at 1 - alpha / K;
// the ends of the grid (all pass, none pass) and the largest-value search; probes whose
// sequences contradict the monotone claim are reported.

#include "sweep/output/grid_search.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "stats/confidence_sequence.h"
#include "stats/seeded_uniform.h"
#include "sweep/cache/cache_layout.h"

using namespace platoon;

namespace {

//! A threshold test on Bernoulli(P) draws, seeded by the grid index (so probing an index twice,
//! in the search or in the full grid, gives the same verdict): blocks of 500 until decided.
ThresholdPoint bernoulli_probe(double P, std::size_t index, const ThresholdSpec& t) {
  test::SeededUniform u(1000 + index);
  std::int64_t n = 0, s = 0;
  ThresholdPoint tp;
  while (n < t.max_samples) {
    s += u.binomial(500, P);
    n += 500;
    tp = threshold_point(t, s, n);
    if (tp.verdict != ThresholdVerdict::undecided) break;
  }
  return tp;
}

}  // namespace

TEST_CASE("bisection finds the full grid's answer and bracket", "[sweep][search]") {
  // P falls with the grid value (a spacing): P(x) = 0.2 exp(-x). P <= 0.01 from x = ln 20 ~ 3.0.
  std::vector<double> grid;
  for (double x = 0; x <= 6.0001; x += 0.25) grid.push_back(x);  // 25 values: K = 1 + 5
  ThresholdSpec t;
  t.p0 = 0.01;
  t.max_samples = 40000;
  const auto P = [](double x) { return 0.2 * std::exp(-x); };
  int calls = 0;
  const auto probe = [&](std::size_t i, const ThresholdSpec& pt) {
    ++calls;
    return bernoulli_probe(P(grid[i]), i, pt);
  };
  const SearchResult r = bisect_grid(grid, SearchWant::smallest, t, probe);
  CHECK(r.max_probes == 6);
  CHECK(r.probe_confidence == Approx(1 - 0.05 / 6));
  CHECK(calls == static_cast<int>(r.probes.size()));
  CHECK(r.probes.size() <= 6u);
  // The full grid, independently: every value probed with the same test.
  const ThresholdSpec pt = probe_target(t, grid.size());
  std::vector<bool> met;
  for (std::size_t i = 0; i < grid.size(); ++i)
    met.push_back(bernoulli_probe(P(grid[i]), i, pt).met(pt));
  std::size_t first = grid.size();
  for (std::size_t i = 0; i < grid.size(); ++i)
    if (met[i]) {
      first = i;
      break;
    }
  REQUIRE(first < grid.size());
  for (std::size_t i = first; i < grid.size(); ++i) REQUIRE(met[i]);  // monotone here
  REQUIRE(r.answer);
  CHECK(*r.answer == first);
  CHECK(r.first_passing == r.answer);
  REQUIRE(r.last_failing);
  CHECK(*r.last_failing + 1 == first);
  CHECK(!met[*r.last_failing]);
  // The answer is the first value shown safe: its true P is below p0, and not far past the
  // boundary (undecided counts as failing, so it may sit a few steps above ln 20).
  CHECK(P(grid[first]) <= 0.01);
  CHECK(grid[first] >= std::log(20.0));
  CHECK(grid[first] <= std::log(20.0) + 1.0);
  CHECK(r.contradictions.empty());
}

TEST_CASE("a search at the grid's ends and for the largest value", "[sweep][search]") {
  ThresholdSpec t;
  t.p0 = 0.05;
  t.max_samples = 5000;
  const std::vector<double> grid = {1, 2, 3, 4, 5, 6, 7};
  // Every value safe: the answer is the first, no value failed.
  const SearchResult all = bisect_grid(grid, SearchWant::smallest, t, [&](std::size_t i, auto& pt) {
    return bernoulli_probe(0.0, i, pt);
  });
  CHECK(all.answer == std::optional<std::size_t>(0));
  CHECK(!all.last_failing);
  // None safe: one probe, at the favourable end, and no answer.
  const SearchResult none =
      bisect_grid(grid, SearchWant::smallest, t,
                  [&](std::size_t i, auto& pt) { return bernoulli_probe(0.5, i, pt); });
  CHECK(!none.answer);
  CHECK(none.probes.size() == 1u);
  CHECK(none.last_failing == std::optional<std::size_t>(6));
  // Largest: P rises with the value (a gain, say), safe up to 4.
  const SearchResult big = bisect_grid(grid, SearchWant::largest, t, [&](std::size_t i, auto& pt) {
    return bernoulli_probe(grid[i] <= 4 ? 0.0 : 0.5, i, pt);
  });
  CHECK(big.answer == std::optional<std::size_t>(3));
  CHECK(big.last_failing == std::optional<std::size_t>(4));
  CHECK(big.probes.front().index == 0u);  // the favourable end of a largest search
  CHECK(search_max_probes(1) == 1);
  CHECK(search_max_probes(2) == 2);
  CHECK(search_max_probes(7) == 4);
  CHECK(search_max_probes(8) == 4);
  CHECK(search_max_probes(9) == 5);
  CHECK_THROWS(bisect_grid({}, SearchWant::smallest, t,
                           [&](std::size_t i, auto& pt) { return bernoulli_probe(0.0, i, pt); }));
  CHECK_THROWS(bisect_grid({2, 1}, SearchWant::smallest, t,
                           [&](std::size_t i, auto& pt) { return bernoulli_probe(0.0, i, pt); }));
}

TEST_CASE("probes that contradict the monotone claim are reported", "[sweep][search]") {
  ThresholdSpec t;
  t.p0 = 0.05;
  t.max_samples = 5000;
  // Smallest value with P <= 0.05, P assumed to fall along the grid. Both probes pass, but the
  // one at the smaller value has its sequence wholly below the other's: P rose.
  const ThresholdPoint none = threshold_point(t, 0, 5000);     // [0, ~0.001]
  const ThresholdPoint some = threshold_point(t, 150, 5000);   // about [0.023, 0.039]
  const ThresholdPoint many = threshold_point(t, 1500, 5000);  // about [0.28, 0.32]
  REQUIRE(none.cs.hi < some.cs.lo);
  const SearchResult r = bisect_grid({1, 2, 3}, SearchWant::smallest, t,
                                     [&](std::size_t i, auto&) { return i == 0 ? none : some; });
  REQUIRE(r.probes.size() == 2u);  // 3 (the favourable end), then 1
  CHECK(r.answer == std::optional<std::size_t>(0));
  REQUIRE(r.contradictions.size() == 1u);
  CHECK(r.probes[r.contradictions[0].first].value == 1);
  CHECK(r.probes[r.contradictions[0].second].value == 3);
  // A consistent path (P falls: high at 1, low at 3) reports nothing.
  const SearchResult ok = bisect_grid({1, 2, 3}, SearchWant::smallest, t,
                                      [&](std::size_t i, auto&) { return i == 0 ? many : none; });
  CHECK(ok.contradictions.empty());
  CHECK(ok.answer == std::optional<std::size_t>(1));
  CHECK(ok.last_failing == std::optional<std::size_t>(0));
  // For a largest search on P <= p0 the claim holds up to a value, P is assumed to rise: the
  // same two sequences the other way round contradict it.
  const SearchResult up = bisect_grid({1, 2, 3}, SearchWant::largest, t,
                                      [&](std::size_t i, auto&) { return i == 0 ? some : none; });
  CHECK(up.contradictions.size() == 1u);
}

TEST_CASE("the stepwise bisection runs the probes bisect_grid runs", "[sweep][search]") {
  ThresholdSpec t;
  t.p0 = 0.05;
  t.max_samples = 5000;
  const std::vector<double> grid = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  const auto P = [](double x) { return 0.3 / x; };  // P <= 0.05 from x = 6
  const auto probe = [&](std::size_t i, const ThresholdSpec& pt) {
    return bernoulli_probe(P(grid[i]), i, pt);
  };
  const SearchResult direct = bisect_grid(grid, SearchWant::smallest, t, probe);
  GridBisection b(grid, SearchWant::smallest, t);
  CHECK(b.probe().confidence == Approx(1 - 0.05 / 5));
  std::vector<std::size_t> order;
  while (!b.done()) {
    order.push_back(b.next());
    b.record(probe(b.next(), b.probe()));
  }
  const SearchResult r = b.result();
  REQUIRE(order.size() == direct.probes.size());
  for (std::size_t k = 0; k < order.size(); ++k) CHECK(direct.probes[k].index == order[k]);
  CHECK(r.answer == direct.answer);
  CHECK(r.last_failing == direct.last_failing);
  CHECK_THROWS_AS(b.next(), std::logic_error);
  CHECK_THROWS_AS(GridBisection(grid, SearchWant::smallest, t).result(), std::logic_error);
}

TEST_CASE("a search's wrong verdicts stay below alpha over many seeds", "[sweep][search]") {
  // The sweep path's probe rule exactly: blocks of 500 while threshold_samples_wanted asks for
  // more, each probe read by threshold_stop, common random numbers within a seed (one stream per
  // grid value). P falls along the grid through p0, several values close to it, so that probes
  // are hard to decide. A run errs when any probe's verdict is wrong: met (below) where P > p0,
  // above where P <= p0. The union bound says at most alpha of the runs err.
  const std::vector<double> P = {0.09, 0.075, 0.065, 0.058, 0.05, 0.044, 0.038, 0.03, 0.02};
  std::vector<double> grid;
  for (std::size_t i = 0; i < P.size(); ++i) grid.push_back(static_cast<double>(i));
  ThresholdSpec t;
  t.p0 = 0.05;
  t.confidence = 0.9;  // alpha = 0.1: errors, if the control failed, would show
  t.max_samples = 5000;
  const int runs = 1500;
  int erred = 0, wrong_answer = 0, answered = 0;
  for (int seed = 0; seed < runs; ++seed) {
    GridBisection b(grid, SearchWant::smallest, t);
    bool err = false;
    while (!b.done()) {
      const std::size_t i = b.next();
      test::SeededUniform u(1'000'003ULL * static_cast<std::uint64_t>(seed) + i);
      std::vector<BlockSums> blocks;
      std::int64_t done = 0;
      while (threshold_samples_wanted(b.probe(), done, blocks) > done) {
        BlockSums s;
        s.samples = 500;
        s.collided = u.binomial(500, P[i]);
        blocks.push_back(s);
        done += 500;
      }
      const ThresholdPoint point = threshold_stop(b.probe(), blocks);
      err |= (point.verdict == ThresholdVerdict::below && P[i] > t.p0) ||
             (point.verdict == ThresholdVerdict::above && P[i] <= t.p0);
      b.record(point);
    }
    const SearchResult r = b.result();
    erred += err ? 1 : 0;
    if (r.answer) {
      ++answered;
      wrong_answer += P[*r.answer] > t.p0 ? 1 : 0;
    }
  }
  const double alpha = 1 - t.confidence;
  const double se = std::sqrt(alpha * (1 - alpha) / runs);
  INFO("runs with a wrong verdict: " << erred << " of " << runs << ", answers " << answered
                                     << ", wrong answers " << wrong_answer);
  CHECK(erred <= (alpha + 3 * se) * runs);
  CHECK(wrong_answer <= (alpha + 3 * se) * runs);
  CHECK(answered > runs / 2);  // the searches do find answers: the check is not vacuous
}
