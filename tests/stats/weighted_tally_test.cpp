#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "seeded_uniform.h"
#include "stats/metrics.h"
#include "stats/tally.h"

using namespace platoon;

namespace {

//! A tally of n synthetic weighted samples: weight w_i spread over 1e-14 .. 1, event with
//! probability 0.3, link 1 or 2 collided.
Tally synthetic(std::uint64_t seed, int n, int from) {
  test::SeededUniform u(seed);
  Tally t(2);
  t.weighted = WeightedTally::kept(2, 1);
  t.weighted.proposal = {1.0};
  for (int i = 0; i < n; ++i) {
    const double w = std::pow(10.0, -14 * u());
    const bool hit = u() < 0.3;
    const int l = u() < 0.5 ? 1 : 2;
    const int c = hit ? 1 : 0;
    const double sev = hit ? 5 * u() : 0;
    t.add_sample(c, sev);
    if (hit) t.weighted.add_link(l, w);
    t.weighted.add_sample(w, hit && l >= from, c, sev);
  }
  return t;
}

}  // namespace

TEST_CASE("weighted tallies merge to the same bits in any order", "[weighted_tally]") {
  const Tally a = synthetic(1, 3000, 1), b = synthetic(2, 1000, 1), c = synthetic(3, 17, 1);
  Tally x = a, y = c;
  x.merge(b);
  x.merge(c);
  y.merge(b);
  y.merge(a);
  CHECK(x == y);
  CHECK(x.weighted.event_samples ==
        a.weighted.event_samples + b.weighted.event_samples + c.weighted.event_samples);
  // A tally that keeps nothing merges into one that does without change, and the other way round.
  Tally empty(2);
  Tally z = x;
  z.merge(empty);
  CHECK(z == x);
  empty.merge(x);
  CHECK(empty.weighted == x.weighted);
}

TEST_CASE("weighted metrics are sum(w x) / n with the weighted standard error",
          "[weighted_tally]") {
  test::SeededUniform u(9);
  Tally t(1);
  t.weighted = WeightedTally::kept(1, 1);
  t.weighted.proposal = {1.0};
  std::vector<double> y;
  for (int i = 0; i < 5000; ++i) {
    const double w = 1e-9 * (0.5 + u());
    const bool hit = u() < 0.2;
    t.add_sample(hit ? 1 : 0, hit ? 2.0 : 0.0);
    t.weighted.add_sample(w, hit, hit ? 1 : 0, hit ? 2.0 : 0.0);
    if (hit) t.weighted.add_link(1, w);
    y.push_back(hit ? w : 0.0);
  }
  double mean = 0;
  for (double v : y) mean += v;
  mean /= static_cast<double>(y.size());
  double var = 0;
  for (double v : y) var += (v - mean) * (v - mean);
  var /= static_cast<double>(y.size() - 1);
  const Metrics m = summarize(t);
  REQUIRE(m.importance.on);
  CHECK(m.p_collision.mean == Approx(mean).epsilon(1e-12));
  CHECK(m.p_collision.se == Approx(std::sqrt(var / 5000)).epsilon(1e-6));
  CHECK(m.expected_collisions.mean == Approx(mean).epsilon(1e-12));
  CHECK(m.severity.mean == Approx(2 * mean).epsilon(1e-12));
  CHECK(m.severity_given_collision.mean == Approx(2.0).epsilon(1e-12));
  REQUIRE(m.link_p.size() == 1);
  CHECK(m.link_p[0].mean == Approx(mean).epsilon(1e-12));
  CHECK(m.importance.relative_error == Approx(m.p_collision.se / mean).epsilon(1e-12));
  CHECK(m.importance.effective_samples > 900);  // weights within a factor 3: ESS near the count
  CHECK(m.importance.max_weight_share < 0.01);
  CHECK(importance_warning(m).empty());
}

TEST_CASE("importance warnings: no event, one dominant weight, a small ESS, and none under crude",
          "[weighted_tally]") {
  Tally t(1);
  t.weighted = WeightedTally::kept(1, 1);
  t.weighted.proposal = {1.0};
  for (int i = 0; i < 100; ++i) t.weighted.add_sample(1e-6, false, 0, 0), t.add_sample(0, 0);
  CHECK(importance_warning(summarize(t)).find("no sample in the event") != std::string::npos);
  t.weighted.add_sample(1e-3, true, 1, 1);
  t.add_sample(1, 1);
  for (int i = 0; i < 5; ++i) t.weighted.add_sample(1e-6, true, 1, 1), t.add_sample(1, 1);
  CHECK(importance_warning(summarize(t)).find("one sample carries") != std::string::npos);
  Tally even(1);
  even.weighted = WeightedTally::kept(1, 1);
  even.weighted.proposal = {1.0};
  for (int i = 0; i < 10; ++i) even.weighted.add_sample(1e-6, true, 1, 1), even.add_sample(1, 1);
  CHECK(importance_warning(summarize(even)).find("effective sample size") != std::string::npos);
  Tally crude(1);
  crude.add_sample(1, 1);
  CHECK(importance_warning(summarize(crude)).empty());
}
