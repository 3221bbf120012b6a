#include <algorithm>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

#include "core/exact_sum.h"

using platoon::ExactSum;

TEST_CASE("ExactSum gives the same bits whatever the order and grouping", "[exact_sum]") {
  std::mt19937_64 gen(5);
  std::uniform_real_distribution<double> dist(-50.0, 50.0);
  std::vector<double> xs(10000);
  for (double& x : xs) x = dist(gen);
  ExactSum forward;
  for (double x : xs) forward.add(x);
  std::shuffle(xs.begin(), xs.end(), gen);
  ExactSum a, b;  // shuffled, split in two, merged
  for (std::size_t i = 0; i < xs.size(); ++i) (i % 3 ? a : b).add(xs[i]);
  a.merge(b);
  CHECK(a == forward);
  double naive = 0;
  for (double x : xs) naive += x;
  CHECK(forward.value() == Approx(naive).margin(1e-6));
}

TEST_CASE("ExactSum text form round-trips, negatives included", "[exact_sum]") {
  ExactSum s;
  s.add(-22.125);
  s.add(1e6);
  const ExactSum back = ExactSum::from_string(s.to_string());
  CHECK(back == s);
  CHECK(back.value() == Approx(1e6 - 22.125).epsilon(1e-15));
  ExactSum neg;
  neg.add(-3.5);
  CHECK(neg.to_string().front() == '-');
  CHECK(ExactSum::from_string(neg.to_string()).value() == -3.5);
  CHECK_THROWS(ExactSum::from_string("12x"));
  CHECK_THROWS(ExactSum::from_string(""));
}

TEST_CASE("ExactSum refuses terms it cannot hold", "[exact_sum]") {
  ExactSum s;
  CHECK_THROWS(s.add(std::nan("")));
  CHECK_THROWS(s.add(1e30));
}
