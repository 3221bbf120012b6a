// Issue 36, item 1: every sequential and weighted statistic has a numerically valid domain, and
// is right over the whole of it (property tests over the range, not only the reported examples).
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <vector>

#include "seeded_uniform.h"
#include "stats/confidence_sequence.h"
#include "stats/metrics.h"
#include "stats/tally.h"

using namespace platoon;

TEST_CASE("bernoulli_cs refuses a tuning beyond its domain and is sound up to it",
          "[numerical_domain][confidence_sequence]") {
  // The reported collapse: tuned at 2.4e24 (a target half-width of 1e-12), n = 500 and 74
  // successes gave an interval of width 0 at the estimate. Beyond kMaxTunedN it is refused.
  CHECK_THROWS_AS(bernoulli_cs(74, 500, 0.95, 2.4e24), std::invalid_argument);
  CHECK_THROWS_AS(bernoulli_cs(74, 500, 0.95, 1.01 * kMaxTunedN), std::invalid_argument);
  CHECK_THROWS_AS(bernoulli_cs(74, 500, 0.95, INFINITY), std::invalid_argument);
  CHECK_NOTHROW(bernoulli_cs(74, 500, 0.95, kMaxTunedN));
  // Over the whole domain, the interval holds its estimate and, for a prior tuned far beyond
  // the n seen, widens as the tuning grows (a prior concentrated on p can exclude less): the
  // collapse (an interval narrowing towards the estimate as tuned_n grows) broke exactly this.
  const double confidences[] = {0.5, 0.95, 0.999999};
  const double fractions[] = {0.0, 1e-9, 1e-3, 0.149, 0.5, 0.9, 0.999999, 1.0};
  int checked = 0;
  for (std::int64_t n : {10, 100, 500, 10000, 1000000, 100000000}) {
    for (double f : fractions) {
      const auto s = static_cast<std::int64_t>(std::llround(f * static_cast<double>(n)));
      for (double conf : confidences) {
        double previous = -1;
        for (double lt = std::log10(10.0 * static_cast<double>(n)); lt <= 15.0001; lt += 0.25) {
          const double tuned = std::min(kMaxTunedN, std::pow(10.0, lt));
          const Interval cs = bernoulli_cs(s, n, conf, tuned);
          const double p_hat = static_cast<double>(s) / static_cast<double>(n);
          INFO("n " << n << " s " << s << " confidence " << conf << " tuned " << tuned << ": ["
                    << cs.lo << ", " << cs.hi << "]");
          REQUIRE(cs.lo <= p_hat);
          REQUIRE(cs.hi >= p_hat);
          REQUIRE(cs.hi - cs.lo >= previous * (1 - 1e-9) - 1e-15);
          previous = cs.hi - cs.lo;
          ++checked;
        }
      }
    }
  }
  CHECK(checked > 3000);
}

namespace {

//! A weighted tally of n samples of weight `scale` x u, u in [0.5, 1.5), every one in the event.
Tally all_in_event(double scale, int n, std::uint64_t seed) {
  test::SeededUniform u(seed);
  Tally t(1);
  t.weighted = WeightedTally::kept(1, 1);
  t.weighted.proposal = {1.0};
  for (int i = 0; i < n; ++i) {
    const double w = scale * (0.5 + u());
    t.add_sample(1, 2.0);
    t.weighted.add_link(1, w);
    t.weighted.add_sample(w, true, 1, 2.0);
  }
  return t;
}

}  // namespace

TEST_CASE("weighted sums keep their squares over the whole weight domain, 1e-154 .. 1e30",
          "[numerical_domain][weighted_tally]") {
  // The reported floor: weights below about 1e-30 had squares below the sums' old resolution
  // (2^-200), so se = 0 and ESS = 0 with hundreds of samples in the event, and just above it
  // the ESS exceeded what the weights allow. Over the whole domain now: se agrees with a
  // long-double computation, and 1 / share <= ESS <= min(event samples, 1 / share^2).
  test::SeededUniform pick(36);
  int checked = 0;
  for (int trial = 0; trial < 120; ++trial) {
    const double log2_scale = -510 + 610 * pick();  // 2^-510 .. 2^100
    const double scale = std::exp2(log2_scale);
    const int n = 50 + static_cast<int>(400 * pick());
    const Tally t = all_in_event(scale, n, 100 + static_cast<std::uint64_t>(trial));
    const Metrics m = summarize(t);
    // The reference: the same sums in long double.
    test::SeededUniform u(100 + static_cast<std::uint64_t>(trial));
    long double sum = 0, sum_sq = 0, top = 0;
    for (int i = 0; i < n; ++i) {
      const double w = scale * (0.5 + u());
      sum += w;
      sum_sq += static_cast<long double>(w * w);
      top = std::max<long double>(top, w);
    }
    const long double mean = sum / n;
    const long double var = (sum_sq - sum * sum / n) / (n - 1);
    const double se = static_cast<double>(std::sqrt(var / n));
    INFO("trial " << trial << ": scale 2^" << log2_scale << ", n " << n);
    CHECK(m.p_collision.mean == Approx(static_cast<double>(mean)).epsilon(1e-12));
    CHECK(m.p_collision.se > 0);
    CHECK(m.p_collision.se == Approx(se).epsilon(1e-6));
    const WeightDiagnostics& d = m.importance;
    CHECK(d.effective_samples > 0);
    CHECK(d.effective_samples <= static_cast<double>(n) * (1 + 1e-12));
    CHECK(d.effective_samples >= (1 / d.max_weight_share) * (1 - 1e-12));
    CHECK(d.effective_samples <= 1 / (d.max_weight_share * d.max_weight_share) * (1 + 1e-12));
    CHECK(d.effective_samples == Approx(static_cast<double>(sum * sum / sum_sq)).epsilon(1e-12));
    ++checked;
  }
  CHECK(checked == 120);
}

TEST_CASE("the reported case: 300 samples of weight 1e-31 in the event", "[numerical_domain]") {
  const Tally t = all_in_event(1e-31, 300, 5);
  const Metrics m = summarize(t);
  CHECK(m.p_collision.se > 0);
  CHECK(m.importance.effective_samples > 250);
  CHECK(m.importance.effective_samples <= 300);
}
