// Threshold verdicts from the Bernoulli confidence sequence, sampled block by block and stopped
// at the first exclusion of p0 (or a cap), as a threshold target does: over many seeds on
// Bernoulli draws of a known P the rate of wrong verdicts stays below alpha, and a P far from p0
// is decided in few samples.

#include "stats/threshold_verdict.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "stats/confidence_sequence.h"
#include "stats/seeded_uniform.h"

using namespace platoon;

namespace {

struct Run {
  ThresholdVerdict verdict = ThresholdVerdict::undecided;
  std::int64_t n = 0;
};

//! Blocks of `block` Bernoulli(p) draws until the Jeffreys sequence excludes p0 or n reaches cap.
Run sequential_test(test::SeededUniform& u, double p, double p0, double confidence,
                    std::int64_t block, std::int64_t cap) {
  Run r;
  std::int64_t successes = 0;
  while (r.n < cap) {
    successes += u.binomial(block, p);
    r.n += block;
    r.verdict = threshold_verdict(bernoulli_cs(successes, r.n, confidence), p0);
    if (r.verdict != ThresholdVerdict::undecided) break;
  }
  return r;
}

}  // namespace

TEST_CASE("threshold verdicts read the sequence", "[threshold]") {
  CHECK(threshold_verdict({0.001, 0.009}, 0.01) == ThresholdVerdict::below);
  CHECK(threshold_verdict({0.011, 0.02}, 0.01) == ThresholdVerdict::above);
  CHECK(threshold_verdict({0.005, 0.01}, 0.01) == ThresholdVerdict::undecided);  // touches p0
  CHECK(threshold_verdict({0.01, 0.02}, 0.01) == ThresholdVerdict::undecided);
  CHECK(std::string(threshold_verdict_name(ThresholdVerdict::below)) == "below");
  CHECK(std::string(threshold_verdict_name(ThresholdVerdict::above)) == "above");
  CHECK(std::string(threshold_verdict_name(ThresholdVerdict::undecided)) == "undecided");
}

TEST_CASE("threshold tests stopped on the data err less often than alpha", "[threshold]") {
  // P = p0 (both verdicts wrong: the worst case) and P just on either side of p0 (only the
  // verdict on the wrong side is wrong). Each run samples in blocks of 100 up to 20000 and stops
  // at the first exclusion. The bound is P(wrong) <= alpha; the check allows 3 standard errors of
  // the rate over the runs, sqrt(alpha (1 - alpha) / runs), above it.
  const double p0 = 0.05, confidence = 0.9, alpha = 1 - confidence;
  const int runs = 1500;
  const double tolerance = 3 * std::sqrt(alpha * (1 - alpha) / runs);
  for (const double p : {p0, 0.9 * p0, 1.1 * p0}) {
    test::SeededUniform u(static_cast<std::uint64_t>(1e6 * p));
    int wrong = 0, decided = 0;
    for (int k = 0; k < runs; ++k) {
      const Run r = sequential_test(u, p, p0, confidence, 100, 20000);
      const bool is_wrong = (r.verdict == ThresholdVerdict::below && p >= p0) ||
                            (r.verdict == ThresholdVerdict::above && p <= p0);
      wrong += is_wrong;
      decided += r.verdict != ThresholdVerdict::undecided;
    }
    const double rate = static_cast<double>(wrong) / runs;
    INFO("P = " << p << ": " << wrong << " wrong of " << runs << ", " << decided << " decided");
    CHECK(rate <= alpha + tolerance);
    if (p != p0) CHECK(decided > runs / 10);  // the test has power: not all undecided
  }
}

TEST_CASE("a P far from the threshold is decided early", "[threshold]") {
  // The case: 0 collisions against p0 = 0.01 is decided long before 6500 samples.
  test::SeededUniform u(7);
  const Run zero = sequential_test(u, 0.0, 0.01, 0.95, 500, 100000);
  CHECK(zero.verdict == ThresholdVerdict::below);
  CHECK(zero.n <= 1000);  // Jeffreys sequence at S = 0: hi < 0.01 by n = 500..1000
  const Run high = sequential_test(u, 0.05, 0.01, 0.95, 500, 100000);
  CHECK(high.verdict == ThresholdVerdict::above);
  CHECK(high.n <= 2000);
}
