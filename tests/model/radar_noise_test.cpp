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

TEST_CASE("followers sharing a Philox draw have independent radar noise", "[radar_noise]") {
  // Followers 2p - 1 and 2p take the two halves of one draw (model/radar_noise.h): their four
  // errors are uncorrelated with each other (4 standard errors each), and not the same numbers
  // as the next pair's.
  SensorSpec spec;
  spec.gap_noise_m = 1;
  spec.rel_speed_noise_mps = 1;
  const int n = 100000;
  double gg = 0, rr = 0, gr = 0, rg = 0;
  int same_as_next_pair = 0;
  for (int k = 0; k < n; ++k) {
    const auto sample = static_cast<std::uint64_t>(k % 13);
    const int p = 1 + k % 5;
    const std::int64_t step = k / 65;
    const RadarNoise odd = radar_noise(spec, 5, sample, 2 * p - 1, step);
    const RadarNoise even = radar_noise(spec, 5, sample, 2 * p, step);
    const RadarNoise next = radar_noise(spec, 5, sample, 2 * p + 1, step);
    gg += odd.gap_m * even.gap_m;
    rr += odd.rel_speed_mps * even.rel_speed_mps;
    gr += odd.gap_m * even.rel_speed_mps;
    rg += odd.rel_speed_mps * even.gap_m;
    same_as_next_pair += odd.gap_m == next.gap_m;
  }
  const double se = 1 / std::sqrt(n);
  CHECK(std::abs(gg / n) < 4 * se);
  CHECK(std::abs(rr / n) < 4 * se);
  CHECK(std::abs(gr / n) < 4 * se);
  CHECK(std::abs(rg / n) < 4 * se);
  CHECK(same_as_next_pair == 0);
}

TEST_CASE("Box-Muller never takes the log of 0", "[radar_noise]") {
  float zg, zr;
  box_muller(0, 0, zg, zr);  // u1 = 2^-32, the smallest; angle 0
  CHECK(std::isfinite(zg));
  CHECK(zg == Approx(std::sqrt(2 * 32 * std::log(2.0))).epsilon(1e-6));
  CHECK(zr == 0.0f);
  box_muller(0xffffffffu, 0, zg, zr);  // u1 = 1
  CHECK(zg == 0.0f);
  box_muller(0, 1u << 30, zg, zr);  // a quarter turn: all of it in the relative speed
  CHECK(zg == 0.0f);
  CHECK(zr == Approx(std::sqrt(2 * 32 * std::log(2.0))).epsilon(1e-6));
}
