#include "stats/histogram.h"

#include <catch2/catch.hpp>
#include <cmath>

using platoon::Histogram;

TEST_CASE("histogram: counts, exact min and max, quantiles within one bin", "[stats]") {
  Histogram h(0.5);
  for (int k = 0; k < 100; ++k) h.add(0.01 * k);  // 0 .. 0.99: bins 0 and 1, 50 each
  CHECK(h.count() == 100);
  CHECK(h.min() == 0.0);
  CHECK(h.max() == 0.99);
  CHECK(h.bins().at(0) == 50);
  CHECK(h.bins().at(1) == 50);
  CHECK(h.quantile(0.5) == Approx(0.5));
  CHECK(std::abs(h.quantile(0.9) - 0.9) <= 0.5);
  CHECK(h.quantile(0) == 0.0);
  CHECK(h.quantile(1) == 0.99);
  CHECK(std::isnan(Histogram(1).quantile(0.5)));
}

TEST_CASE("histogram: merging in any order gives the same histogram", "[stats]") {
  Histogram a(0.25), b(0.25), c(0.25);
  for (int k = 0; k < 40; ++k) (k % 3 == 0 ? a : k % 3 == 1 ? b : c).add(-3.0 + 0.37 * k);
  Histogram ab = a, ba = b;
  ab.merge(b);
  ab.merge(c);
  ba.merge(c);
  ba.merge(a);
  CHECK(ab == ba);
  CHECK(ab.count() == 40);
  CHECK(ab.min() == -3.0);
  CHECK_THROWS(ab.merge(Histogram(0.5)));
  CHECK_THROWS(ab.add(std::nan("")));
}

TEST_CASE("histogram: rebuilt from its parts, inconsistent parts refused", "[stats]") {
  Histogram h(0.1);
  for (double x : {0.05, 0.31, 0.33, 4.0}) h.add(x);
  CHECK(Histogram::from_parts(0.1, 0, h.bins(), h.min(), h.max()) == h);
  CHECK_THROWS(Histogram::from_parts(0.1, 0, h.bins(), 0.2, h.max()));  // min in another bin
  CHECK_THROWS(Histogram::from_parts(0, 0, h.bins(), h.min(), h.max()));
}
