#include "stats/equivalence.h"

#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "stats/paired_proportions.h"
#include "stats/seeded_uniform.h"

using namespace platoon;
using platoon::test::SeededUniform;

namespace {

bool verbose() {
  return std::getenv("PLATOON_TEST_VERBOSE") != nullptr;
}

}  // namespace

TEST_CASE("equivalence verdicts from the two intervals", "[equivalence]") {
  CHECK(std::string(equivalence_name(Equivalence::equivalent)) == "equivalent");
  CHECK(std::string(equivalence_name(Equivalence::a_lower)) == "a_lower");
  CHECK(std::string(equivalence_name(Equivalence::a_higher)) == "a_higher");
  CHECK(std::string(equivalence_name(Equivalence::inconclusive)) == "inconclusive");

  const double margin = 0.05;
  // Tight around 0: equivalent.
  CHECK(equivalence_verdict({-0.01, 0.01}, {-0.012, 0.012}, margin).verdict ==
        Equivalence::equivalent);
  // A real difference, but smaller than the margin: still equivalent (equivalence first).
  CHECK(equivalence_verdict({0.01, 0.03}, {0.008, 0.032}, margin).verdict ==
        Equivalence::equivalent);
  // Straddling the margin and containing 0: inconclusive.
  CHECK(equivalence_verdict({-0.02, 0.07}, {-0.03, 0.08}, margin).verdict ==
        Equivalence::inconclusive);
  // Far away: a_higher / a_lower.
  CHECK(equivalence_verdict({0.1, 0.2}, {0.09, 0.21}, margin).verdict == Equivalence::a_higher);
  CHECK(equivalence_verdict({-0.2, -0.1}, {-0.21, -0.09}, margin).verdict == Equivalence::a_lower);
  // Across the margin but away from 0: different, not shown equivalent.
  CHECK(equivalence_verdict({0.02, 0.08}, {0.01, 0.09}, margin).verdict == Equivalence::a_higher);
  // The margin is open: touching it is not inside it.
  CHECK(equivalence_verdict({-0.01, 0.05}, {-0.02, 0.06}, margin).verdict ==
        Equivalence::inconclusive);
  const EquivalenceResult r = equivalence_verdict({-0.01, 0.01}, {-0.012, 0.012}, margin);
  CHECK(r.tost.lo == -0.01);
  CHECK(r.two_sided.hi == 0.012);
  CHECK_THROWS(equivalence_verdict({-0.01, 0.01}, {-0.01, 0.01}, 0.0));
}

TEST_CASE("equivalence of paired proportions and paired means", "[equivalence]") {
  // 1e5 paired samples, 500 A-only and 520 B-only: D = -0.0002 with a halfwidth near 0.0005.
  const EquivalenceResult close = paired_proportions_equivalence(2000, 500, 520, 96980, 0.05);
  CHECK(close.verdict == Equivalence::equivalent);
  CHECK(paired_proportions_equivalence(2000, 500, 520, 96980, 0.001).verdict ==
        Equivalence::equivalent);
  const Interval newcombe90 = newcombe_paired_difference(2000, 500, 520, 96980, 0.90);
  CHECK(close.tost.lo == newcombe90.lo);
  CHECK(close.tost.hi == newcombe90.hi);
  CHECK(close.two_sided.lo < close.tost.lo);
  CHECK(close.two_sided.hi > close.tost.hi);
  // 100 samples, 3 A-only and 1 B-only: D = 0.02, the interval spans 0 and the margin.
  CHECK(paired_proportions_equivalence(10, 3, 1, 86, 0.05).verdict == Equivalence::inconclusive);
  // 1000 samples, 200 A-only and 10 B-only: D = 0.19, far beyond the margin.
  CHECK(paired_proportions_equivalence(50, 200, 10, 740, 0.05).verdict == Equivalence::a_higher);
  CHECK(paired_proportions_equivalence(50, 10, 200, 740, 0.05).verdict == Equivalence::a_lower);
  // Nothing collides in 1e6 samples: equivalent within 1e-5 (the Wilson limit is 3.8e-6).
  CHECK(paired_proportions_equivalence(0, 0, 0, 1000000, 1e-5).verdict == Equivalence::equivalent);
  CHECK_THROWS(paired_proportions_equivalence(1, 1, 1, 1, 0.05, 0.5));

  // Means: 1e4 differences of standard deviation 1: se 0.01, the 90% interval is -/+ 0.0164.
  CHECK(paired_means_equivalence(10000, 0, 10000, 0.05).verdict == Equivalence::equivalent);
  CHECK(paired_means_equivalence(10000, 0, 10000, 0.01).verdict == Equivalence::inconclusive);
  // Mean 0.1 (sum of squares n (1 + 0.01)): the 95% interval is about [0.08, 0.12].
  CHECK(paired_means_equivalence(10000, 1000, 10100, 0.05).verdict == Equivalence::a_higher);
  CHECK(paired_means_equivalence(10000, -1000, 10100, 0.05).verdict == Equivalence::a_lower);
  CHECK(paired_means_equivalence(1, 0.0, 0.0, 0.05).verdict == Equivalence::inconclusive);
}

// TOST's level: with the true difference exactly at the margin, 'equivalent' must come out in
// at most about alpha = 5% of the runs. 2000 replications: 4 standard errors of 0.05 is 0.0195.
// Observed (seeds 8, 9): proportions 0.0540; means 0.0360, where the exact rate is below alpha,
// Phi(-1.645) - Phi(-2.36) = 0.041, because the 90% interval (-/+ 0.041) is nearly as wide as
// the margin band (-/+ 0.05) and its lower end fails too in some runs (0.040 over 1.2e5 runs).
TEST_CASE("TOST declares equivalence at the margin in about alpha of the runs",
          "[equivalence][coverage]") {
  const int reps = 2000;
  const double limit = 0.05 + 4 * std::sqrt(0.05 * 0.95 / reps);
  // Proportions: (p11, p10, p01, p00) = (.05, .06, .01, .88), p_A - p_B = 0.05 = the margin.
  {
    SeededUniform u(8);
    const std::array<double, 4> cdf{0.05, 0.11, 0.12, 1.0};
    int equivalent = 0;
    for (int rep = 0; rep < reps; ++rep) {
      std::array<std::int64_t, 4> c{0, 0, 0, 0};
      for (int i = 0; i < 2000; ++i) ++c[u.categorical(cdf)];
      equivalent += paired_proportions_equivalence(c[0], c[1], c[2], c[3], 0.05).verdict ==
                    Equivalence::equivalent;
    }
    if (verbose())
      std::printf("TOST at the margin, proportions: %.4f\n", equivalent / double(reps));
    INFO("proportions: " << equivalent / double(reps));
    CHECK(equivalent / double(reps) <= limit);
  }
  // Means: d = 0.05 + uniform noise of standard deviation 0.5, n = 400; the margin is 0.05.
  {
    SeededUniform u(9);
    int equivalent = 0;
    for (int rep = 0; rep < reps; ++rep) {
      long double sum = 0, sum_sq = 0;
      for (int i = 0; i < 400; ++i) {
        const double d = 0.05 + (u() - 0.5) * std::sqrt(12.0) * 0.5;
        sum += d;
        sum_sq += d * d;
      }
      equivalent +=
          paired_means_equivalence(400, sum, sum_sq, 0.05).verdict == Equivalence::equivalent;
    }
    if (verbose()) std::printf("TOST at the margin, means: %.4f\n", equivalent / double(reps));
    INFO("means: " << equivalent / double(reps));
    CHECK(equivalent / double(reps) <= limit);
  }
}
