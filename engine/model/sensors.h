#pragma once
//! The follower's radar (docs/MODEL.md): gap and relative speed to its immediate predecessor, each
//! with optional white Gaussian noise drawn per (sample, follower, measurement), measured every
//! `period` and held between (model/channel/radar.h). The follower's own position, speed and
//! acceleration are exact. Defaults: every step, no noise (the paper).

namespace platoon {

struct SensorSpec {
  double gap_noise_m = 0;          //!< standard deviation of the radar gap's noise
  double rel_speed_noise_mps = 0;  //!< standard deviation of the radar relative speed's noise
  double period_s = 0;             //!< time between measurements; 0 = every step (h). A multiple of h.

  bool noisy() const { return gap_noise_m != 0 || rel_speed_noise_mps != 0; }
  //! Member-wise: validation compares a spec with its defaults.
  bool operator==(const SensorSpec&) const = default;
};

}  // namespace platoon
