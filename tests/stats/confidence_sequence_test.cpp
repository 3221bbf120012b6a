#include "stats/confidence_sequence.h"

#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "stats/metrics.h"
#include "stats/seeded_uniform.h"

using namespace platoon;
using platoon::test::SeededUniform;

namespace {

bool verbose() {
  return std::getenv("PLATOON_TEST_VERBOSE") != nullptr;
}

double lbeta(double a, double b) {
  return std::lgamma(a) + std::lgamma(b) - std::lgamma(a + b);
}

//! log M_n(p) straight from the definition, independent of the implementation under test.
double log_mixture(std::int64_t s, std::int64_t n, double p, double confidence, double tuned_n) {
  double a = 0.5, b = 0.5;
  if (tuned_n > 0) {
    const double l = std::log(1 / (1 - confidence));
    const double rho = p * (1 - p) * tuned_n / (2 * l + std::log(1 + 2 * l));
    const double r = std::max(rho - p * (1 - p), 1e-3 * p * (1 - p));
    a = std::max(0.5, r / (1 - p));
    b = std::max(0.5, r / p);
  }
  const double sd = static_cast<double>(s), fd = static_cast<double>(n - s);
  return lbeta(a + sd, b + fd) - lbeta(a, b) - sd * std::log(p) - fd * std::log1p(-p);
}

//! The fixed-n normal interval of a mean from its sums: the comparator that must fail.
Interval normal_interval(std::int64_t n, double sum, double sum_sq, double z = 1.959963984540054) {
  const double nn = static_cast<double>(n), mean = sum / nn;
  const double var = std::max(0.0, (sum_sq - sum * sum / nn) / (nn - 1));
  return {mean - z * std::sqrt(var / nn), mean + z * std::sqrt(var / nn)};
}

}  // namespace

TEST_CASE("bernoulli_cs: edges, and ends where M_n(p) = 1/alpha", "[confidence_sequence]") {
  const double log_threshold = std::log(20.0);  // 95%
  CHECK(bernoulli_cs(0, 0).lo == 0.0);
  CHECK(bernoulli_cs(0, 0).hi == 1.0);

  // S = 0: M_n(p) = B(1/2, n + 1/2) / B(1/2, 1/2) / (1 - p)^n, so hi = 1 - exp((log B ratio -
  // ln 20) / n) by hand; lo is exactly 0. S = n is the mirror image.
  for (std::int64_t n : {1, 2, 10, 1000, 1000000}) {
    const double nd = static_cast<double>(n);
    const double hi = 1 - std::exp((lbeta(0.5, nd + 0.5) - lbeta(0.5, 0.5) - log_threshold) / nd);
    const Interval zero = bernoulli_cs(0, n);
    CHECK(zero.lo == 0.0);
    CHECK(zero.hi == Approx(hi).epsilon(1e-9));
    const Interval all = bernoulli_cs(n, n);
    CHECK(all.hi == 1.0);
    CHECK(all.lo == Approx(1 - hi).epsilon(1e-9));
  }

  // Interior ends: M_n >= 1/alpha at the returned ends (rounded outwards), < 1/alpha just inside.
  for (double tuned_n : {0.0, 2000.0}) {
    for (auto [s, n] : std::vector<std::array<std::int64_t, 2>>{
             {1, 7}, {3, 100}, {50, 100}, {99, 100}, {20, 1000}, {3000, 10000}, {12345, 1000000}}) {
      const Interval cs = bernoulli_cs(s, n, 0.95, tuned_n);
      const double p_hat = static_cast<double>(s) / static_cast<double>(n);
      INFO("S = " << s << ", n = " << n << ", tuned_n = " << tuned_n);
      CHECK(cs.lo < p_hat);
      CHECK(cs.hi > p_hat);
      CHECK(log_mixture(s, n, cs.lo, 0.95, tuned_n) >= log_threshold - 1e-9);
      CHECK(log_mixture(s, n, cs.hi, 0.95, tuned_n) >= log_threshold - 1e-9);
      CHECK(log_mixture(s, n, cs.lo * (1 + 1e-8), 0.95, tuned_n) < log_threshold);
      CHECK(log_mixture(s, n, cs.hi * (1 - 1e-8), 0.95, tuned_n) < log_threshold);
      // The prior is symmetric in p <-> 1 - p, so the interval mirrors.
      const Interval mirror = bernoulli_cs(n - s, n, 0.95, tuned_n);
      CHECK(mirror.lo == Approx(1 - cs.hi).epsilon(1e-9));
      CHECK(mirror.hi == Approx(1 - cs.lo).epsilon(1e-9));
      // Nested in the confidence.
      const Interval wider = bernoulli_cs(s, n, 0.99, tuned_n);
      CHECK(wider.lo < cs.lo);
      CHECK(wider.hi > cs.hi);
    }
  }
  CHECK(bernoulli_cs_halfwidth(30, 100) == bernoulli_cs(30, 100).halfwidth());
  CHECK_THROWS(bernoulli_cs(5, 4));
  CHECK_THROWS(bernoulli_cs(-1, 4));
  CHECK_THROWS(bernoulli_cs(1, 4, 1.0));
  CHECK_THROWS(bernoulli_cs(1, 4, 0.95, std::nan("")));
}

TEST_CASE("bernoulli_cs is an interval: no p outside it has M_n(p) < 1/alpha",
          "[confidence_sequence]") {
  // A dense logit grid from 1e-9 to 1 - 1e-9; the tuned prior changes with p, so this checks
  // that its acceptance set has no pieces beyond the two roots found.
  const double log_threshold = std::log(20.0);
  for (double tuned_n : {0.0, 10.0, 1000.0, 1e6}) {
    for (auto [s, n] : std::vector<std::array<std::int64_t, 2>>{
             {0, 1}, {1, 1}, {0, 50}, {1, 50}, {25, 50}, {2, 1000}, {998, 1000}, {1, 100000}}) {
      const Interval cs = bernoulli_cs(s, n, 0.95, tuned_n);
      int stray = 0;
      for (int i = 0; i <= 20000; ++i) {
        const double x = -20.7 + 41.4 * i / 20000.0;
        const double p = 1 / (1 + std::exp(-x));
        if (!cs.contains(p) && log_mixture(s, n, p, 0.95, tuned_n) < log_threshold) ++stray;
      }
      INFO("S = " << s << ", n = " << n << ", tuned_n = " << tuned_n);
      CHECK(stray == 0);
    }
  }
}

TEST_CASE("bernoulli_cs at huge n stays finite and near its asymptotic width",
          "[confidence_sequence]") {
  const std::int64_t n = 1000000000000;  // 1e12
  const Interval cs = bernoulli_cs(n / 10 * 3, n);
  // Squared halfwidth ~ (2 ln 20 + ln n + 0.45) p (1 - p) / n for the Jeffreys mixture.
  const double asymptotic = std::sqrt((2 * std::log(20.0) + std::log(1e12) + 0.45) * 0.21 / 1e12);
  CHECK(cs.lo < 0.3);
  CHECK(cs.hi > 0.3);
  CHECK(cs.halfwidth() == Approx(asymptotic).epsilon(0.01));
}

// Adversarial optional stopping (the 'sampling to a foregone conclusion' of Armitage): each
// replication samples blocks of 100 Bernoulli(p) draws, up to 100 blocks, and stops at the first
// block boundary where the interval excludes the true p. A CS must still cover in >= 95% of the
// replications; the fixed-n Wilson interval, looked at 100 times, must not (< 90%): so this test
// can fail. 1000 replications: a coverage of 0.95 has a standard error of 0.007.
// Observed (seed 2021 + index; Jeffreys CS, CS tuned at n = 2000, Wilson):
// p = 0.02: 0.993, 0.973, 0.609; p = 0.3: 0.993, 0.976, 0.658; p = 0.5: 0.994, 0.976, 0.619.
TEST_CASE("bernoulli_cs covers under stopping on the data, where the Wilson interval fails",
          "[confidence_sequence][coverage]") {
  const int reps = 1000, max_blocks = 100;
  const std::int64_t block = 100;
  const std::array<double, 3> ps{0.02, 0.3, 0.5};
  for (std::size_t k = 0; k < ps.size(); ++k) {
    const double p = ps[k];
    SeededUniform u(2021 + k);
    int jeffreys_ok = 0, tuned_ok = 0, wilson_ok = 0;
    for (int rep = 0; rep < reps; ++rep) {
      std::int64_t s = 0, n = 0;
      bool jeffreys = true, tuned = true, wilson_alive = true;
      for (int b = 0; b < max_blocks && (jeffreys || tuned || wilson_alive); ++b) {
        s += u.binomial(block, p);
        n += block;
        if (jeffreys && !bernoulli_cs(s, n).contains(p)) jeffreys = false;
        if (tuned && !bernoulli_cs(s, n, 0.95, 2000).contains(p)) tuned = false;
        if (wilson_alive) {
          const Estimate w = wilson(s, n);
          if (!(Interval{w.lo, w.hi}.contains(p))) wilson_alive = false;
        }
      }
      jeffreys_ok += jeffreys;
      tuned_ok += tuned;
      wilson_ok += wilson_alive;
    }
    const double jc = jeffreys_ok / double(reps), tc = tuned_ok / double(reps),
                 wc = wilson_ok / double(reps);
    if (verbose())
      std::printf("adversarial stopping, p = %.2f: Jeffreys CS %.3f, tuned CS %.3f, Wilson %.3f\n",
                  p, jc, tc, wc);
    INFO("p = " << p << ": Jeffreys " << jc << ", tuned " << tc << ", Wilson " << wc);
    CHECK(jc >= 0.95);
    CHECK(tc >= 0.95);
    CHECK(wc < 0.90);
  }
}

// Sampling until a target precision: blocks of 100 until the 95% CS halfwidth is <= 0.01. The
// stop is at most one block after the first n where the halfwidth falls to 0.01, so the final
// halfwidth is <= 0.01 by construction of the rule, and its n is compared with the fixed-n
// Wilson requirement z^2 p (1 - p) / 0.01^2 (which a sequential run could not use validly).
// tuned_n = 2.5 z^2 / 4 / 0.01^2 = 24010 is the worst case p = 1/2, known without knowing p.
// Observed mean ratios n_stop / n_Wilson (200 replications, seed 77 + index):
// p = 0.02: Jeffreys 3.81, tuned 3.75 (tuned_n is 8x this p's stopping n); p = 0.3: 4.41,
// 2.41; p = 0.5: 4.46, 2.41. The final intervals covered p in 199 to 200 of the 200.
TEST_CASE("bernoulli_cs reaches a target halfwidth at a bounded multiple of the fixed-n count",
          "[confidence_sequence][coverage]") {
  const double eps = 0.01, z = normal_quantile_two_sided(0.95);
  const double tuned_n = 2.5 * z * z * 0.25 / (eps * eps);
  const std::int64_t block = 100;
  const int reps = 200;
  const std::array<double, 3> ps{0.02, 0.3, 0.5};
  for (std::size_t k = 0; k < ps.size(); ++k) {
    const double p = ps[k];
    const double n_wilson = z * z * p * (1 - p) / (eps * eps);
    for (double tn : {0.0, tuned_n}) {
      SeededUniform u(77 + k);
      double n_sum = 0;
      int covered = 0;
      bool all_precise = true;
      for (int rep = 0; rep < reps; ++rep) {
        std::int64_t s = 0, n = 0;
        Interval cs{0, 1};
        while (cs.halfwidth() > eps && n < 100000000) {
          s += u.binomial(block, p);
          n += block;
          cs = bernoulli_cs(s, n, 0.95, tn);
        }
        all_precise = all_precise && cs.halfwidth() <= eps;
        covered += cs.contains(p);
        n_sum += static_cast<double>(n);
      }
      const double ratio = n_sum / reps / n_wilson;
      if (verbose())
        std::printf(
            "target halfwidth 0.01, p = %.2f, tuned_n = %.0f: n_stop / n_Wilson = %.2f, "
            "final coverage %.3f\n",
            p, tn, ratio, covered / double(reps));
      INFO("p = " << p << ", tuned_n = " << tn << ": ratio " << ratio);
      CHECK(all_precise);
      CHECK(covered >= 0.95 * reps);
      CHECK(ratio > 1.0);
      CHECK(ratio < (tn > 0 && p >= 0.3 ? 3.0 : 5.0));
    }
  }
}

TEST_CASE("stitched boundary: Howard et al.'s eq. (10) by hand", "[confidence_sequence]") {
  // zeta(1.4) by Euler-Maclaurin: sum_{k < N} k^-s + N^(1-s)/(s-1) + N^-s/2 + s N^(-s-1)/12.
  const double s = 1.4;
  double zeta = 0;
  const int big = 20000;
  for (int k = 1; k < big; ++k) zeta += std::pow(k, -s);
  zeta += std::pow(big, 1 - s) / (s - 1) + std::pow(big, -s) / 2 + s * std::pow(big, -s - 1) / 12;
  CHECK(zeta == Approx(3.1055472779775).epsilon(1e-10));

  const double k1 = (std::pow(2, 0.25) + std::pow(2, -0.25)) / std::sqrt(2.0);
  const double k2 = (std::sqrt(2.0) + 1) / 2;
  const auto by_hand = [&](double v, double alpha, double m, double c) {
    const double vv = std::max(v, m);
    const double l =
        s * std::log(std::log(2 * vv / m)) + std::log(zeta / (alpha * std::pow(std::log(2.0), s)));
    return std::sqrt(k1 * k1 * vv * l + k2 * k2 * c * c * l * l) + k2 * c * l;
  };
  CHECK(stitched_boundary(1, 0.025, 1, 1) == Approx(by_hand(1, 0.025, 1, 1)).epsilon(1e-12));
  CHECK(stitched_boundary(0.1, 0.025, 1, 1) == stitched_boundary(1, 0.025, 1, 1));  // flat below
  CHECK(stitched_boundary(5e4, 0.025, 1, 1) == Approx(by_hand(5e4, 0.025, 1, 1)).epsilon(1e-12));
  CHECK(stitched_boundary(5e4, 0.05, 3, 0) == Approx(by_hand(5e4, 0.05, 3, 0)).epsilon(1e-12));
  CHECK_THROWS(stitched_boundary(1, 0, 1, 1));
  CHECK_THROWS(stitched_boundary(1, 0.05, 0, 1));
}

TEST_CASE("bounded_mean_cs: edges, units and the block accumulator", "[confidence_sequence]") {
  CHECK(bounded_mean_cs(0, 0, 0, 0, 10).lo == 0.0);
  CHECK(bounded_mean_cs(1, 4, 16, 0, 10).hi == 10.0);
  CHECK_THROWS(bounded_mean_cs(5, 1, 1, 1, 1));
  CHECK_THROWS(bounded_mean_cs(5, 1, 1, 0, 1, 0.0));

  // 1000 values, 900 at 0 and 100 at 2, in [0, 10].
  const Interval a = bounded_mean_cs(1000, 200, 400, 0, 10);
  CHECK(a.lo > 0.0);
  CHECK(a.lo < 0.2);
  CHECK(a.hi > 0.2);
  // The same values in other units, x' = 3 x - 5 in [-5, 25]: the interval maps exactly.
  const Interval b =
      bounded_mean_cs(1000, 3 * 200 - 5 * 1000.0, 9 * 400 - 30 * 200 + 25 * 1000.0, -5, 25);
  CHECK(b.lo == Approx(3 * a.lo - 5).epsilon(1e-9));
  CHECK(b.hi == Approx(3 * a.hi - 5).epsilon(1e-9));
  // By hand: V = sum x^2 = 400; radius = 10 u(400 / 100) / 1000 with u at alpha / 2 = 0.025.
  CHECK(a.hi == Approx(0.2 + 10 * stitched_boundary(4, 0.025, 1, 1) / 1000).epsilon(1e-12));
  // All values at the lower bound: the interval hugs it, within the boundary's linear term.
  const Interval flat = bounded_mean_cs(100000, 0, 0, 0, 1);
  CHECK(flat.lo == 0.0);
  CHECK(flat.hi < 1e-3);

  // One block through the accumulator is bounded_mean_cs; later blocks centre on the mean so far.
  BoundedMeanCs acc(0, 10);
  CHECK(acc.interval().lo == 0.0);
  CHECK(acc.interval().hi == 10.0);
  acc.add_block(1000, 200, 400);
  CHECK(acc.interval().lo == a.lo);
  CHECK(acc.interval().hi == a.hi);
  acc.add_block(1000, 200, 400);  // centred on 0.2: adds 400 - 2 0.2 200 + 1000 0.04 = 360
  CHECK(acc.samples() == 2000);
  CHECK(acc.mean() == Approx(0.2));
  CHECK(acc.variance_process() == Approx(760).epsilon(1e-12));
  CHECK_THROWS(BoundedMeanCs(1, 0));
}

namespace {

//! A skewed discrete source on [0, 10]: its values, cumulative probabilities and mean.
struct DiscreteSource {
  std::vector<double> values, cdf;
  double mean = 0;
  DiscreteSource(std::vector<double> v, const std::vector<double>& prob) : values(std::move(v)) {
    double c = 0;
    for (std::size_t i = 0; i < prob.size(); ++i) {
      c += prob[i];
      cdf.push_back(c);
      mean += prob[i] * values[i];
    }
    cdf.back() = 1.0;
  }
};

}  // namespace

// The same adversarial stopping for a bounded mean (values in [0, 10], blocks of 100, up to 100
// blocks, 1000 replications, stop at the first exclusion of the true mean). Two sources:
//  - mostly at the lower bound, like the collision count: P(0, 1, 2, 10) = (.7, .15, .1, .05),
//    mean 0.85;
//  - far from it: P(5, 6, 7, 10) = (.1, .3, .4, .2), mean 7.1, where bounded_mean_cs (centred
//    on 0) is valid but loose and BoundedMeanCs (centred on the earlier blocks) is not.
// A coverage of 0.95 has a standard error of 0.007 over 1000 replications.
// Observed (seed 4242 + index; bounded_mean_cs, BoundedMeanCs, normal): low source 1.000,
// 1.000, 0.603; high source 1.000, 1.000, 0.627. Mean halfwidths at n = 1e4: low source 0.106,
// 0.100, 0.043; high source 0.314, 0.080, 0.031 (the price of validity at every n: about 2.5x
// the normal halfwidth, 6x its sample count).
TEST_CASE("bounded_mean_cs covers under stopping on the data, where the normal interval fails",
          "[confidence_sequence][coverage]") {
  const std::array<DiscreteSource, 2> sources{DiscreteSource({0, 1, 2, 10}, {0.7, 0.15, 0.1, 0.05}),
                                              DiscreteSource({5, 6, 7, 10}, {0.1, 0.3, 0.4, 0.2})};
  const int reps = 1000, max_blocks = 100, block = 100;
  for (std::size_t k = 0; k < sources.size(); ++k) {
    const DiscreteSource& src = sources[k];
    SeededUniform u(4242 + k);
    int fixed_ok = 0, blocked_ok = 0, normal_ok = 0;
    double fixed_width = 0, blocked_width = 0, normal_width = 0;
    for (int rep = 0; rep < reps; ++rep) {
      std::int64_t n = 0;
      double sum = 0, sum_sq = 0;
      BoundedMeanCs blocked(0, 10);
      bool fixed_alive = true, blocked_alive = true, normal_alive = true;
      for (int b = 0; b < max_blocks; ++b) {
        double bs = 0, bss = 0;
        for (int i = 0; i < block; ++i) {
          const double x = src.values[u.categorical(src.cdf)];
          bs += x;
          bss += x * x;
        }
        n += block;
        sum += bs;
        sum_sq += bss;
        blocked.add_block(block, bs, bss);
        const Interval f = bounded_mean_cs(n, sum, sum_sq, 0, 10);
        const Interval g = blocked.interval();
        const Interval z = normal_interval(n, sum, sum_sq);
        if (fixed_alive && !f.contains(src.mean)) fixed_alive = false;
        if (blocked_alive && !g.contains(src.mean)) blocked_alive = false;
        if (normal_alive && !z.contains(src.mean)) normal_alive = false;
        if (b == max_blocks - 1) {
          fixed_width += f.halfwidth() / reps;
          blocked_width += g.halfwidth() / reps;
          normal_width += z.halfwidth() / reps;
        }
      }
      fixed_ok += fixed_alive;
      blocked_ok += blocked_alive;
      normal_ok += normal_alive;
    }
    const double fc = fixed_ok / double(reps), bc = blocked_ok / double(reps),
                 nc = normal_ok / double(reps);
    if (verbose())
      std::printf(
          "bounded mean %.2f: bounded_mean_cs %.3f, BoundedMeanCs %.3f, normal %.3f; "
          "halfwidths at n = 1e4: %.3f, %.3f, %.3f\n",
          src.mean, fc, bc, nc, fixed_width, blocked_width, normal_width);
    INFO("mean " << src.mean << ": fixed " << fc << ", blocked " << bc << ", normal " << nc);
    CHECK(fc >= 0.95);
    CHECK(bc >= 0.95);
    CHECK(nc < 0.90);
    if (k == 1) CHECK(blocked_width < 0.5 * fixed_width);
  }
}
