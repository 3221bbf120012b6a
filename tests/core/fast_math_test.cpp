// core/fast_math.h against <cmath> in double: the accuracy it documents, over its domains.
#include "core/fast_math.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>

using namespace platoon;

namespace {

std::uint64_t splitmix(std::uint64_t& s) {
  std::uint64_t z = (s += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}
double unit(std::uint64_t& s) {
  return static_cast<double>(splitmix(s) >> 11) * 0x1.0p-53;
}
std::uint32_t word(std::uint64_t& s) {
  return static_cast<std::uint32_t>(splitmix(s) >> 32);
}

constexpr double kFloatEps = 0x1.0p-23;  // one ulp of a float in [1, 2)
constexpr double kTwoPi = 6.283185307179586476925286766559;

}  // namespace

TEST_CASE("fast_logf is within 3 float ulps (relative) of ln over the normal floats",
          "[fast_math]") {
  std::uint64_t s = 7;
  double worst = 0;
  for (int n = 0; n < 1000000; ++n) {
    float x;
    switch (n % 4) {
      case 0:  // any normal float
        x = std::ldexp(static_cast<float>(1.0 + unit(s)),
                       static_cast<int>(splitmix(s) % 252) - 125);
        break;
      case 1:  // near 1, where ln x is small
        x = static_cast<float>(1.0 + (unit(s) - 0.5) * 1e-3);
        break;
      case 2:  // Box-Muller's u1 (model/radar_noise.h)
        x = static_cast<float>(static_cast<std::int32_t>(word(s) >> 1)) * 0x1.0p-31f + 0x1.0p-32f;
        break;
      default:  // around the sqrt(2) split
        x = static_cast<float>(0.5 + unit(s) * 1.5);
        break;
    }
    if (x == 1.0f) continue;
    const double want = std::log(static_cast<double>(x));
    const double err = std::abs(static_cast<double>(fast_logf(x)) - want) / std::abs(want);
    worst = std::max(worst, err);
  }
  INFO("worst relative error " << worst << " (" << worst / kFloatEps << " ulps)");
  CHECK(worst < 3 * kFloatEps);
  CHECK(fast_logf(1.0f) == 0.0f);
  CHECK(fast_logf(0x1.0p-32f) == Approx(-32 * 0.6931471805599453).epsilon(2 * kFloatEps));
  CHECK(fast_logf(0x1.0p-126f) == Approx(-126 * 0.6931471805599453).epsilon(2 * kFloatEps));
  CHECK(fast_logf(3.4028235e38f) == Approx(std::log(3.4028235e38)).epsilon(2 * kFloatEps));
  // Just below 1: negative, so that -2 ln u1 is never negative.
  CHECK(fast_logf(std::nextafter(1.0f, 0.0f)) < 0.0f);
}

TEST_CASE("fast_sincos_turn is within 2 float ulps of sin and cos of 2 pi w 2^-32", "[fast_math]") {
  std::uint64_t s = 11;
  double worst = 0;
  auto check = [&](std::uint32_t w) {
    float sx, cx;
    fast_sincos_turn(w, sx, cx);
    const double x = kTwoPi * static_cast<double>(w) * 0x1.0p-32;
    worst = std::max({worst, std::abs(sx - std::sin(x)), std::abs(cx - std::cos(x))});
  };
  for (int n = 0; n < 1000000; ++n) check(word(s));
  // The quadrant edges and the rounding to the nearest quarter turn: every 2^29 and around it.
  for (std::uint32_t edge = 0; edge < 8; ++edge)
    for (std::uint32_t d = 0; d < 64; ++d) {
      check((edge << 29) + d);
      check((edge << 29) - d);
    }
  INFO("worst absolute error " << worst << " (" << worst / kFloatEps << " ulps of 1)");
  CHECK(worst < 2 * kFloatEps);
  float sx, cx;
  fast_sincos_turn(0, sx, cx);
  CHECK(sx == 0.0f);
  CHECK(cx == 1.0f);
  fast_sincos_turn(1u << 30, sx, cx);  // a quarter turn
  CHECK(sx == 1.0f);
  CHECK(cx == 0.0f);
  fast_sincos_turn(1u << 31, sx, cx);  // a half turn
  CHECK(sx == 0.0f);
  CHECK(cx == -1.0f);
  fast_sincos_turn(3u << 30, sx, cx);
  CHECK(sx == -1.0f);
  CHECK(cx == 0.0f);
}
