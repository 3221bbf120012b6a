#pragma once
//! The radar's noise (docs/MODEL.md, "Radar" under "Where the information comes from"): follower
//! i's gap and relative-speed errors at step k, white Gaussian, independent per (sample, follower,
//! step) and of each other.
//!
//! One Philox draw gives the errors of two followers: followers 2p - 1 and 2p share the draw
//! w = random_words(seed, sample, p, Stream::radar_noise, k), the odd one taking words (w0, w1),
//! the even one (w2, w3). From its two 32-bit words (a, b), Box-Muller in single precision:
//! u1 = float(a >> 1) 2^-31 + 2^-32 in [2^-32, 1] (never 0, so the log is finite), rho =
//! sqrt(-2 ln u1), the angle 2 pi b 2^-32, z_gap = rho cos, z_rel = rho sin; the errors are
//! gap_noise_m z_gap and rel_speed_noise_mps z_rel (in double). ln, sin and cos are
//! core/fast_math.h's float functions (IEEE float operations only), so the kernel's lanes compute
//! the same bits on every ISA; |z| is at most sqrt(2 ln 2^32) = 6.66. This is the noise model of
//! kNoiseModelVersion 2 (core/version.h); version 1 took one draw per follower and 53-bit uniforms.

#include <cmath>
#include <cstdint>

#include "core/fast_math.h"
#include "core/inline.h"
#include "core/philox.h"
#include "core/rng.h"
#include "model/sensors.h"

namespace platoon {

//! Two independent standard normals from two 32-bit words (Box-Muller, see above).
PLATOON_INLINE void box_muller(std::uint32_t w_radius, std::uint32_t w_angle, float& z_gap,
                               float& z_rel) {
  // One rounding (int32 -> float), then exact scaling; the + 2^-32 rounds to the float grid.
  const float u1 =
      static_cast<float>(static_cast<std::int32_t>(w_radius >> 1)) * 0x1.0p-31f + 0x1.0p-32f;
  const float rho = std::sqrt(-2.0f * fast_logf(u1));
  float s, c;
  fast_sincos_turn(w_angle, s, c);
  z_gap = rho * c;
  z_rel = rho * s;
}

//! The Philox draw's vehicle word for follower i's radar noise: followers 2p - 1 and 2p share p.
PLATOON_INLINE constexpr std::uint32_t radar_noise_draw(int follower) {
  return static_cast<std::uint32_t>((follower + 1) / 2);
}
//! Whether follower i takes words 2, 3 of its draw (even i) rather than words 0, 1 (odd i).
PLATOON_INLINE constexpr bool radar_noise_high_words(int follower) {
  return follower % 2 == 0;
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
  const auto w = random_words(seed, sample, radar_noise_draw(follower), Stream::radar_noise,
                              static_cast<std::uint64_t>(step));
  const int at = radar_noise_high_words(follower) ? 2 : 0;
  float z_gap, z_rel;
  box_muller(w[at], w[at + 1], z_gap, z_rel);
  return {spec.gap_noise_m * static_cast<double>(z_gap),
          spec.rel_speed_noise_mps * static_cast<double>(z_rel)};
}

}  // namespace platoon
