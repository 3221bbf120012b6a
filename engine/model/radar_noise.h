#pragma once
//! The radar's noise (docs/MODEL.md, "Radar" under "Where the information comes from"): follower
//! i's gap and relative-speed errors at step k, white Gaussian, independent per (sample, follower,
//! step) and of each other.
//!
//! One Philox draw w = random_words(seed, sample, i, Stream::radar_noise, k) gives both by
//! Box-Muller: u1 = (w0 2^21 + (w1 >> 11) + 1) 2^-53 in (0, 1] (never 0, so the log is finite),
//! u2 = uniform01 of (w2, w3) in [0, 1), rho = sqrt(-2 ln u1), z_gap = rho cos(2 pi u2),
//! z_rel = rho sin(2 pi u2); the errors are gap_noise_m z_gap and rel_speed_noise_mps z_rel.
//! ln, sin and cos are core/fast_math.h's, so the kernel's lanes compute the same bits; |z| is at
//! most sqrt(2 ln 2^53) = 8.6.

#include <cmath>
#include <cstdint>

#include "core/fast_math.h"
#include "core/inline.h"
#include "core/philox.h"
#include "core/rng.h"
#include "model/sensors.h"

namespace platoon {

//! Two independent standard normals from one draw's four words (Box-Muller, see above).
PLATOON_INLINE void box_muller(std::uint32_t w0, std::uint32_t w1, std::uint32_t w2,
                               std::uint32_t w3, double& z_gap, double& z_rel) {
  constexpr double kTwoPi = 6.283185307179586476925286766559;
  // w0 2^-32 + ((w1 >> 11) + 1) 2^-53: every part exact, the sum at most 1, so exact too.
  const double u1 =
      exact_double_of_u32(w0) * 0x1.0p-32 + (exact_double_of_u32(w1 >> 11) + 1.0) * 0x1.0p-53;
  const double u2 = uniform01_of_words(w2, w3);
  const double rho = std::sqrt(-2.0 * fast_log(u1));
  double s, c;
  fast_sincos(kTwoPi * u2, s, c);
  z_gap = rho * c;
  z_rel = rho * s;
}

//! Follower i's radar errors at one step: added to the true gap and relative speed.
struct RadarNoise {
  double gap_m = 0;
  double rel_speed_mps = 0;
};

//! The errors of follower i's radar at step k of sample `sample` (zero when the sensors are exact).
inline RadarNoise radar_noise(const SensorSpec& spec, std::uint64_t seed, std::uint64_t sample,
                              int follower, std::int64_t step) {
  if (!spec.noisy()) return {};
  const auto w = random_words(seed, sample, static_cast<std::uint32_t>(follower),
                              Stream::radar_noise, static_cast<std::uint64_t>(step));
  double z_gap, z_rel;
  box_muller(w[0], w[1], w[2], w[3], z_gap, z_rel);
  return {spec.gap_noise_m * z_gap, spec.rel_speed_noise_mps * z_rel};
}

}  // namespace platoon
