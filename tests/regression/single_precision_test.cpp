// Statistical validation of `precision: single` against the double kernel (fixed seed), on the
// paper's 99 points (d = 2, 4, 6 x r = 1, 2, 3 x the 11 D0, n = 2000, seed 1, default gains) and on
// Table I's 11 (coordination none, d = 6). Single precision gives up bit-identity with double, so
// it must show, sample by sample, the same collision sets (per-link flags) on at least 99.9% of
// the samples, and P, N, S within 4 standard errors at every point:
//  - P and N: the standard error of the paired difference (single - double, sample by sample), the
//    strict test: a systematic flip of k samples at one point gives |z| ~ sqrt(k), so 17 flips in
//    the same direction at one point fail it;
//  - S: the larger of the two single standard errors. The paired one is meaningless for S: the
//    impact speeds of the same collisions differ by rounding (~1e-6 m/s) in a deterministic way,
//    so the paired spread is ~1e-7 and any bias of rounding "fails"; what matters is that the
//    difference is far inside the sampling error (a hit seen a step apart moves one impact speed
//    by ~a h = 0.1 m/s, so S moves by ~5e-5 per such sample).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <iostream>
#include <vector>

#include "core/parallel.h"
#include "kernel/batch_kernel.h"

using namespace platoon;

namespace {

//! Mean and standard error of n values from their sum and sum of squares.
struct Moments {
  double sum = 0, sum_sq = 0;
  void add(double x) { sum += x, sum_sq += x * x; }
  double mean(double n) const { return sum / n; }
  double se(double n) const {
    const double var = std::max(0.0, (sum_sq - sum * sum / n) / (n - 1));
    return std::sqrt(var / n);
  }
};

struct PointResult {
  int agree = 0;                    //!< samples whose per-link collision flags are identical
  Moments diff[3], dbl[3], sgl[3];  //!< [P, N, S]: single - double, double, single
};

struct Point {
  Scenario scenario;
  double D0;
};

PointResult compare(const Point& p, int samples) {
  Scenario single = p.scenario;
  single.precision = Precision::single_precision;
  const int lanes = 64;
  BatchKernel kd(p.scenario, p.D0, 1, lanes), ks(single, p.D0, 1, lanes);
  PointResult r;
  for (int first = 0; first < samples; first += lanes) {
    const int count = std::min(lanes, samples - first);
    kd.run(static_cast<std::uint64_t>(first), count);
    ks.run(static_cast<std::uint64_t>(first), count);
    for (int j = 0; j < count; ++j) {
      const SampleOutcome d = kd.outcome(j), s = ks.outcome(j);
      r.agree += d.collided == s.collided;
      const double xd[3] = {d.collisions() > 0 ? 1.0 : 0.0, static_cast<double>(d.collisions()),
                            d.severity()};
      const double xs[3] = {s.collisions() > 0 ? 1.0 : 0.0, static_cast<double>(s.collisions()),
                            s.severity()};
      for (int m = 0; m < 3; ++m) {
        r.diff[m].add(xs[m] - xd[m]);
        r.dbl[m].add(xd[m]);
        r.sgl[m].add(xs[m]);
      }
    }
  }
  return r;
}

}  // namespace

TEST_CASE("single precision agrees with double on the paper's 99 points and Table I",
          "[regression][single]") {
  const int samples = 2000;
  std::vector<Point> points;
  for (double d : {2.0, 4.0, 6.0})
    for (int r = 1; r <= 3; ++r)
      for (double D0 : paper_D0_values()) {
        Scenario s;
        s.d_m = d;
        s.r = r;
        points.push_back({s, D0});
      }
  const std::size_t paper_points = points.size();
  REQUIRE(paper_points == 99);
  for (double D0 : paper_D0_values()) {  // Table I
    Scenario s;
    s.coordination = Coordination::none;
    s.d_m = 6;
    points.push_back({s, D0});
  }
  std::vector<PointResult> results(points.size());
  parallel_for(static_cast<std::int64_t>(points.size()), 0,
               [&](std::int64_t i) { results[i] = compare(points[i], samples); });

  const double n = samples;
  long agree_paper = 0, agree_table1 = 0;
  double worst_paired_z[2] = {0, 0}, worst_s_z = 0, worst_s_diff = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const PointResult& r = results[i];
    (i < paper_points ? agree_paper : agree_table1) += r.agree;
    INFO("point " << i << ": d = " << points[i].scenario.d_m
                  << ", r = " << points[i].scenario.terms_for(99) << ", D0 = " << points[i].D0
                  << ", agreeing samples " << r.agree << " / " << samples);
    for (int m = 0; m < 2; ++m) {  // P, N: paired
      const double delta = r.diff[m].mean(n), se = r.diff[m].se(n);
      INFO((m == 0 ? "P" : "N") << ": single - double = " << delta << ", paired se " << se);
      CHECK(std::abs(delta) <= 4 * se);  // se = 0 only when every sample agrees, then delta = 0
      if (se > 0) worst_paired_z[m] = std::max(worst_paired_z[m], std::abs(delta) / se);
    }
    const double delta_s = r.sgl[2].mean(n) - r.dbl[2].mean(n);
    const double se_s = std::max(r.sgl[2].se(n), r.dbl[2].se(n));
    INFO("S: single - double = " << delta_s << ", larger single se " << se_s);
    CHECK(std::abs(delta_s) <= 4 * se_s);
    if (se_s > 0) worst_s_z = std::max(worst_s_z, std::abs(delta_s) / se_s);
    worst_s_diff = std::max(worst_s_diff, std::abs(delta_s));
  }
  const double rate_paper =
      static_cast<double>(agree_paper) / (n * static_cast<double>(paper_points));
  const double rate_table1 =
      static_cast<double>(agree_table1) / (n * static_cast<double>(points.size() - paper_points));
  std::cout << "single vs double: collision sets agree on " << agree_paper << " / "
            << samples * paper_points << " samples of the 99 paper points (" << rate_paper
            << ") and " << agree_table1 << " / " << samples * (points.size() - paper_points)
            << " of Table I (" << rate_table1 << "); worst |z|: P " << worst_paired_z[0] << ", N "
            << worst_paired_z[1] << " (paired se), S " << worst_s_z
            << " (larger single se), worst |S single - S double| " << worst_s_diff << " m/s\n";
  CHECK(rate_paper >= 0.999);
  CHECK(rate_table1 >= 0.999);
}
