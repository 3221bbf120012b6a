// model/radar_noise.h: the radar's errors are N(0, sigma^2), independent of each other and in time.
#include "model/radar_noise.h"

#include <catch2/catch.hpp>
#include <cmath>

using namespace platoon;

TEST_CASE("exact sensors add nothing", "[radar_noise]") {
  const RadarNoise n = radar_noise(SensorSpec{}, 1, 2, 3, 4);
  CHECK(n.gap_m == 0.0);
  CHECK(n.rel_speed_mps == 0.0);
}

TEST_CASE("radar noise: mean 0, standard deviations as given, uncorrelated", "[radar_noise]") {
  SensorSpec spec;
  spec.gap_noise_m = 0.2;
  spec.rel_speed_noise_mps = 0.1;
  const int n = 200000;
  double sg = 0, sr = 0, sgg = 0, srr = 0, sgr = 0, lag1 = 0, g4 = 0;
  double previous = 0;
  for (int k = 0; k < n; ++k) {
    // Steps of one follower, and a few followers and samples, all in one stream of draws.
    const RadarNoise e =
        radar_noise(spec, 99, static_cast<std::uint64_t>(k % 7), 1 + k % 3, k / 21);
    const double zg = e.gap_m / 0.2, zr = e.rel_speed_mps / 0.1;
    sg += zg;
    sr += zr;
    sgg += zg * zg;
    srr += zr * zr;
    sgr += zg * zr;
    g4 += zg * zg * zg * zg;
    if (k >= 21) lag1 += zg * previous;
    previous = zg;
  }
  const double se_mean = 1 / std::sqrt(n), se_var = std::sqrt(2.0 / n), se_prod = 1 / std::sqrt(n);
  // 4 standard errors each: E z = 0, E z^2 = 1 (var of z^2 is 2), E zg zr = 0 (var 1), E z^4 = 3
  // (var of z^4 is 105 - 9 = 96).
  CHECK(std::abs(sg / n) < 4 * se_mean);
  CHECK(std::abs(sr / n) < 4 * se_mean);
  CHECK(std::abs(sgg / n - 1) < 4 * se_var);
  CHECK(std::abs(srr / n - 1) < 4 * se_var);
  CHECK(std::abs(sgr / n) < 4 * se_prod);
  CHECK(std::abs(lag1 / (n - 21)) < 4 * se_prod);
  CHECK(std::abs(g4 / n - 3) < 4 * std::sqrt(96.0 / n));
}

TEST_CASE("Box-Muller never takes the log of 0", "[radar_noise]") {
  double zg, zr;
  box_muller(0, 0, 0, 0, zg, zr);  // u1 = 2^-53, the smallest
  CHECK(std::isfinite(zg));
  CHECK(zg == Approx(std::sqrt(2 * 53 * std::log(2.0))).epsilon(1e-14));
  CHECK(zr == 0.0);
  box_muller(0xffffffffu, 0xffffffffu, 0, 0, zg, zr);  // u1 = 1
  CHECK(zg == 0.0);
}
