#include "core/rng.h"

#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <set>

using platoon::Stream;
using platoon::uniform01;

TEST_CASE("uniform01 is a pure function of (seed, sample, vehicle, stream)", "[rng]") {
  CHECK(uniform01(7, 123, 4, Stream::max_decel) == uniform01(7, 123, 4, Stream::max_decel));
  std::set<double> seen;
  for (std::uint64_t seed : {1ull, 2ull, (1ull << 40) + 1})
    for (std::uint64_t sample : {0ull, 1ull, (1ull << 33)})
      for (std::uint32_t vehicle : {1u, 2u, 10u}) seen.insert(uniform01(seed, sample, vehicle, Stream::max_decel));
  CHECK(seen.size() == 27);  // the high halves of seed and sample matter too
}

TEST_CASE("uniform01 lies in the unit interval with mean 1/2 and variance 1/12", "[rng]") {
  const int n = 200000;
  double sum = 0, sum_sq = 0;
  for (int i = 0; i < n; ++i) {
    const double u = uniform01(42, static_cast<std::uint64_t>(i), 3, Stream::max_decel);
    REQUIRE(u >= 0.0);
    REQUIRE(u < 1.0);
    sum += u;
    sum_sq += u * u;
  }
  // Mean: se = sqrt(1/12 / n) = 6.5e-4; 4 standard errors.
  CHECK(std::abs(sum / n - 0.5) < 4 * std::sqrt(1.0 / 12 / n));
  // Variance of u^2 is 1/5 - 1/9 = 4/45; 4 standard errors on E[u^2] = 1/3.
  CHECK(std::abs(sum_sq / n - 1.0 / 3) < 4 * std::sqrt(4.0 / 45 / n));
}

TEST_CASE("uniform01_of_words is the 53-bit uniform D_i has always been drawn with", "[rng]") {
  // The formula before the kernel needed a vectorisable one: (w0 << 21 ^ w1 >> 11) 2^-53.
  const auto old_uniform = [](std::uint32_t w0, std::uint32_t w1) {
    const std::uint64_t bits = (static_cast<std::uint64_t>(w0) << 21) ^ (w1 >> 11);
    return static_cast<double>(bits & ((std::uint64_t{1} << 53) - 1)) * 0x1.0p-53;
  };
  for (std::uint32_t w0 : {0u, 1u, 0x7fffffffu, 0x80000000u, 0xffffffffu})
    for (std::uint32_t w1 : {0u, 2047u, 2048u, 0x80000000u, 0xffffffffu})
      CHECK(platoon::uniform01_of_words(w0, w1) == old_uniform(w0, w1));
  for (std::uint64_t i = 0; i < 100000; ++i) {
    const auto w = platoon::random_words(3, i, 2, Stream::max_decel);
    REQUIRE(platoon::uniform01_of(w) == old_uniform(w[0], w[1]));
  }
  for (std::uint32_t w : {0u, 1u, 0x7fffffffu, 0x80000000u, 0xffffffffu})
    CHECK(platoon::exact_double_of_u32(w) == static_cast<double>(w));
}

TEST_CASE("the counter layout puts the index where rng.h says", "[rng]") {
  const auto c = platoon::rng_counter((std::uint64_t{0xab} << 32) | 0x12345678u, 9, Stream::loss,
                                      (std::uint64_t{0x654321} << 24) | 0xfedcbau);
  CHECK(c[0] == 0x12345678u);
  CHECK(c[1] == (0xabu | (0x654321u << 8)));
  CHECK(c[2] == 9u);
  CHECK(c[3] == (4u | (0xfedcbau << 8)));
  // Index 0 of stream 0: the counter D_i has been drawn with since the first version.
  const auto d = platoon::rng_counter(5, 3, Stream::max_decel);
  CHECK(d == std::array<std::uint32_t, 4>{5u, 0u, 3u, 0u});
}
