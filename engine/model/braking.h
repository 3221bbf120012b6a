#pragma once
//! How vehicles brake beyond the paper (docs/MODEL.md, "How vehicles brake"): the leader's braking
//! profile, the followers' brakes (their dead time, overrides) and a second class of vehicle
//! (trucks). Plain specs with the defaults that change nothing (the paper's platoon);
//! their stages, which turn them into each batch's constants, reference steps and lane steps, are
//! in model/dynamics/.

#include <vector>

#include "core/pmf.h"

namespace platoon {

//! The leader's command and how fast its deceleration builds up.
struct LeaderProfileSpec {
  //! J: the most the leader's acceleration changes per second, m/s^3 (0: no limit, the paper's
  //! step to -D0 at t = 0).
  double jerk_mps3 = 0;
  //! Staged braking: -stage_decel for the first stage_time seconds (0: no stage), then -D0.
  double stage_decel_mps2 = 0;
  double stage_time_s = 0;
  bool operator==(const LeaderProfileSpec&) const = default;
};

//! The followers' brakes (the cars', when trucks are present: TruckSpec has the trucks' own).
struct BrakeSpec {
  //! theta: the pure delay before the lag, a multiple of h (0: none, the paper).
  double dead_time_s = 0;
  //! Automatic emergency braking: the time-to-collision threshold (0: off). Once a follower's
  //! radar gap g and closing speed c > 0 give g < ttc c, its command is -D_i for good.
  double aeb_ttc_s = 0;
  bool operator==(const BrakeSpec&) const = default;
};

//! Which followers are trucks.
enum class TruckMembers {
  none,       //!< none: one class, the paper's platoon
  positions,  //!< the followers named in TruckSpec::positions (1-based)
  share       //!< each follower independently with probability TruckSpec::share, per sample
};

//! The second class of vehicle: its own deceleration pmf, lag and dead time. Each defaults to the
//! paper's value for every follower, so a truck differs from a car only where it is set.
struct TruckSpec {
  TruckMembers members = TruckMembers::none;
  std::vector<int> positions;  //!< positions: 1..N
  double share = 0;            //!< share: the probability that a follower is a truck
  PmfSpec decel;               //!< the trucks' maximum decelerations D_i
  double tau_s = 0.5;          //!< the trucks' actuator lag
  double dead_time_s = 0;      //!< the trucks' brake dead time, a multiple of h
  bool present() const { return members != TruckMembers::none; }
  bool operator==(const TruckSpec&) const = default;
};

const char* truck_members_name(TruckMembers m);

}  // namespace platoon
