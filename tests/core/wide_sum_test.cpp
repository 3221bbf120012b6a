#include "core/wide_sum.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

using platoon::WideSum;

namespace {

//! Doubles spread over 1e-30 .. 1e12, both signs, from a fixed seed.
std::vector<double> spread_terms(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 gen(seed);
  std::vector<double> xs(n);
  for (double& x : xs) {
    const double u = static_cast<double>(gen() >> 11) * 0x1.0p-53;
    const double mag = std::pow(10.0, -30.0 + 42.0 * u);
    x = (gen() & 1) ? mag : -mag;
  }
  return xs;
}

}  // namespace

TEST_CASE("WideSum gives the same bits whatever the order and grouping", "[wide_sum]") {
  std::vector<double> xs = spread_terms(20000, 11);
  WideSum forward;
  for (double x : xs) forward.add(x);
  std::mt19937_64 gen(3);
  std::shuffle(xs.begin(), xs.end(), gen);
  WideSum a, b, c;
  for (std::size_t i = 0; i < xs.size(); ++i) (i % 3 == 0 ? a : i % 3 == 1 ? b : c).add(xs[i]);
  c.merge(a);
  c.merge(b);
  CHECK(c == forward);
}

TEST_CASE("WideSum keeps terms of 1e-12 and their squares exactly", "[wide_sum]") {
  // ExactSum's 2^-40 grid would round 1e-24 to 0; here a million of them add up exactly.
  WideSum s, big;
  for (int i = 0; i < 1000000; ++i) s.add(1e-24);
  CHECK(s.value() == Approx(1e-18).epsilon(1e-12));
  // A large term does not swallow small ones: (1e12 + 1e-20 * 1000) - 1e12 = 1e-17.
  big.add(1e12);
  for (int i = 0; i < 1000; ++i) big.add(1e-20);
  big.add(-1e12);
  CHECK(big.value() == Approx(1e-17).epsilon(1e-12));
  // Powers of two are exact: 3 * 2^-150 and 2^-199.
  WideSum p;
  p.add(std::ldexp(1.0, -150));
  p.add(std::ldexp(2.0, -150));
  p.add(std::ldexp(1.0, -199));
  CHECK(p.value() == std::ldexp(3.0, -150) + std::ldexp(1.0, -199));
}

TEST_CASE("WideSum agrees with a long-double sum and handles signs and cancellation",
          "[wide_sum]") {
  const std::vector<double> xs = spread_terms(5000, 21);
  WideSum s;
  long double ref = 0;
  for (double x : xs) {
    s.add(x);
    ref += x;
  }
  CHECK(s.value() == Approx(static_cast<double>(ref)).epsilon(1e-12));
  WideSum z;
  for (double x : xs) z.add(x);
  for (double x : xs) z.add(-x);
  CHECK(z.is_zero());
  CHECK(z.value() == 0.0);
  WideSum neg;
  neg.add(-2.5e-13);
  CHECK(neg.value() == -2.5e-13);
}

TEST_CASE("WideSum rounds below its resolution, refuses what it cannot hold, round-trips text",
          "[wide_sum]") {
  const int f = WideSum::kFractionBits;
  WideSum tiny;
  tiny.add(std::ldexp(1.0, -f - 60));  // far below 2^-kFractionBits: 0
  CHECK(tiny.is_zero());
  WideSum half;
  half.add(std::ldexp(3.0, -f - 2));  // 0.75 units: rounds to 1 unit
  CHECK(half.value() == std::ldexp(1.0, -f));
  WideSum w;
  CHECK_THROWS_AS(w.add(std::nan("")), std::overflow_error);
  CHECK_THROWS_AS(w.add(INFINITY), std::overflow_error);
  CHECK_THROWS_AS(w.add(std::ldexp(1.0, WideSum::kIntegerBits)), std::overflow_error);
  WideSum t;
  t.add(-1234.5);
  t.add(7e-40);
  const WideSum back = WideSum::from_string(t.to_string());
  CHECK(back == t);
  CHECK(back.value() == t.value());
  CHECK_THROWS_AS(WideSum::from_string("12"), std::invalid_argument);
  CHECK_THROWS_AS(WideSum::from_string(std::string(WideSum::kLimbs * 16, 'g')),
                  std::invalid_argument);
}

TEST_CASE("WideSum holds the squares of weights over its whole domain, 2^-511 .. 2^101",
          "[wide_sum]") {
  // Issue 36: the squares of weights below about 1e-30 were lost at the old 2^-200 resolution.
  // Over the whole domain, a sum of squares agrees with a long-double sum to 1e-15, and a
  // sum of the weights themselves too; both are order-independent.
  std::mt19937_64 gen(36);
  for (int trial = 0; trial < 200; ++trial) {
    const double u = static_cast<double>(gen() >> 11) * 0x1.0p-53;
    const double scale = std::ldexp(1.0, static_cast<int>(-511 + u * 611));  // 2^-511 .. 2^100
    WideSum sum, sq;
    long double ref = 0, ref_sq = 0;
    for (int i = 0; i < 300; ++i) {
      const double w = scale * (0.5 + static_cast<double>(gen() >> 11) * 0x1.0p-54);
      sum.add(w);
      sq.add(w * w);
      ref += w;
      ref_sq += static_cast<long double>(w * w);
    }
    INFO("trial " << trial << ", scale " << scale);
    CHECK(sum.value() == Approx(static_cast<double>(ref)).epsilon(1e-15));
    CHECK(sq.value() == Approx(static_cast<double>(ref_sq)).epsilon(1e-15));
    CHECK(sq.value() > 0);
    CHECK(WideSum::from_string(sq.to_string()) == sq);
  }
  // The floor's square and the largest weight's square are both held.
  WideSum lo, hi;
  lo.add(WideSum::kSquareFloor * WideSum::kSquareFloor);
  hi.add(std::ldexp(1.0, 200));
  CHECK(lo.value() == WideSum::kSquareFloor * WideSum::kSquareFloor);
  CHECK(hi.value() == std::ldexp(1.0, 200));
}

TEST_CASE("WideSum writes the old 96-digit form where it is exact and reads it back",
          "[wide_sum]") {
  // A block file written before the wider layout keeps its bytes: a sum the old 2^-200 layout
  // holds is written in it, and the old text reads as the same value.
  WideSum a;
  a.add(-1234.5);
  a.add(std::ldexp(1.0, -199));
  const std::string text = a.to_string();
  CHECK(text.size() == static_cast<std::size_t>(WideSum::kCompactLimbs) * 16);
  CHECK(WideSum::from_string(text) == a);
  CHECK(WideSum::from_string(text).value() == a.value());
  // The old form written by hand: 1 = 2^200 units is bit 8 of limb 3 (of limbs 5..0); -1234.5
  // in two's complement fills the top limb with ones.
  WideSum one, minus;
  one.add(1.0);
  const std::string zeros(16, '0');
  CHECK(one.to_string() == zeros + zeros + "0000000000000100" + zeros + zeros + zeros);
  CHECK(WideSum::from_string(zeros + zeros + "0000000000000100" + zeros + zeros + zeros) == one);
  minus.add(-1234.5);
  CHECK(minus.to_string().substr(0, 16) == "ffffffffffffffff");
  CHECK(WideSum::from_string(minus.to_string()).value() == -1234.5);
  // Below 2^-200 or beyond the old range: the long form, read back exactly.
  WideSum fine, large;
  fine.add(std::ldexp(1.0, -300));
  large.add(std::ldexp(1.0, 190));
  CHECK(fine.to_string().size() == static_cast<std::size_t>(WideSum::kLimbs) * 16);
  CHECK(large.to_string().size() == static_cast<std::size_t>(WideSum::kLimbs) * 16);
  CHECK(WideSum::from_string(fine.to_string()) == fine);
  CHECK(WideSum::from_string(large.to_string()) == large);
  CHECK(WideSum::from_string(std::string(96, '0')).is_zero());
}
