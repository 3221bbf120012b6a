// core/fast_math.h against <cmath>: the accuracy it documents, over its domains.
#include "core/fast_math.h"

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

}  // namespace

TEST_CASE("fast_log is within 1e-15 relative of std::log over the normal doubles", "[fast_math]") {
  std::uint64_t s = 7;
  double worst = 0;
  for (int n = 0; n < 1000000; ++n) {
    double x;
    switch (n % 4) {
      case 0:
        x = std::ldexp(1.0 + unit(s), static_cast<int>(splitmix(s) % 2040) - 1020);
        break;
      case 1:
        x = 1.0 + (unit(s) - 0.5) * 1e-6;
        break;  // near 1, where ln x is small
      case 2:
        x = (static_cast<double>(splitmix(s) >> 11) + 1.0) * 0x1.0p-53;
        break;  // Box-Muller's u1
      default:
        x = 0.5 + unit(s) * 1.5;
        break;  // around the sqrt(2) split
    }
    const double want = std::log(x);
    const double err =
        want == 0 ? std::abs(fast_log(x)) : std::abs(fast_log(x) - want) / std::abs(want);
    if (err > worst) worst = err;
  }
  INFO("worst relative error " << worst);
  CHECK(worst < 1e-15);
  CHECK(fast_log(1.0) == 0.0);
  CHECK(fast_log(2.0) == Approx(0.6931471805599453).epsilon(1e-16));
  CHECK(fast_log(0x1.0p-53) == Approx(-53 * 0.6931471805599453).epsilon(1e-16));
  CHECK(fast_log(0x1.0p-1022) == Approx(-1022 * 0.6931471805599453).epsilon(1e-16));
  CHECK(fast_log(1.7976931348623157e308) ==
        Approx(std::log(1.7976931348623157e308)).epsilon(1e-16));
}

TEST_CASE("fast_sincos is within 1e-15 of std::sin and std::cos", "[fast_math]") {
  std::uint64_t s = 11;
  double worst_abs = 0, worst_rel = 0;
  for (int n = 0; n < 1000000; ++n) {
    double x;
    switch (n % 4) {
      case 0:
        x = 6.283185307179586 * unit(s);
        break;  // Box-Muller's angle
      case 1:
        x = (unit(s) - 0.5) * 200.0;
        break;
      case 2:
        x = (unit(s) - 0.5) * 0x1.0p21;
        break;  // the documented range, |x| <= 2^20
      default:
        x = static_cast<double>(splitmix(s) % 64) * 0.7853981633974483 + (unit(s) - 0.5) * 1e-9;
        break;  // octant edges
    }
    double sx, cx;
    fast_sincos(x, sx, cx);
    const double ws = std::sin(x), wc = std::cos(x);
    worst_abs = std::max({worst_abs, std::abs(sx - ws), std::abs(cx - wc)});
    if (std::abs(ws) > 1e-3) worst_rel = std::max(worst_rel, std::abs(sx - ws) / std::abs(ws));
    if (std::abs(wc) > 1e-3) worst_rel = std::max(worst_rel, std::abs(cx - wc) / std::abs(wc));
  }
  INFO("worst absolute error " << worst_abs << ", relative (|value| > 1e-3) " << worst_rel);
  CHECK(worst_abs < 1e-15);
  CHECK(worst_rel < 1e-12);
  double sx, cx;
  fast_sincos(0.0, sx, cx);
  CHECK(sx == 0.0);
  CHECK(cx == 1.0);
}
