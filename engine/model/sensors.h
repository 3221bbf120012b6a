#pragma once
//! The follower's radar (docs/MODEL.md): gap and relative speed to its immediate predecessor every
//! step, each with optional white Gaussian noise drawn per (sample, follower, step). The
//! follower's own position, speed and acceleration are exact. Defaults: no noise (the paper).

namespace platoon {

struct SensorSpec {
  double gap_noise_m = 0;          //!< standard deviation of the radar gap's noise
  double rel_speed_noise_mps = 0;  //!< standard deviation of the radar relative speed's noise

  bool noisy() const { return gap_noise_m != 0 || rel_speed_noise_mps != 0; }
  //! Member-wise: validation compares a spec with its defaults.
  bool operator==(const SensorSpec&) const = default;
};

}  // namespace platoon
