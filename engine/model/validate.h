#pragma once
//! Always-on checks of an experiment before any work starts (issue 4): errors throw, legal but
//! unwise values become warnings. Gains outside the string-stability region are stability/'s job.

#include <string>
#include <vector>

#include "model/scenario.h"
#include "model/validation_error.h"

namespace platoon {

//! A ValidationError about one field: what() is "<where>: <detail>", and the parts stay readable so
//! a caller can re-point the message (add a line number, say which flag gave the value).
class FieldError : public ValidationError {
 public:
  FieldError(std::string field, std::string where, std::string detail)
      : ValidationError(where + ": " + detail),
        field_(std::move(field)),
        where_(std::move(where)),
        detail_(std::move(detail)) {}
  //! The dotted path of the field, e.g. "pmf.sigma" or "D0[2]".
  const std::string& field() const { return field_; }
  const std::string& where() const { return where_; }
  //! The message without its origin, e.g. "tau = -1 is not allowed: tau must be > 0 (s)".
  const std::string& detail() const { return detail_; }

 private:
  std::string field_, where_, detail_;
};

//! Largest n: the generator's sample counter and the tallies' integer sums stay exact below it.
inline constexpr std::int64_t kMaxSamples = std::int64_t{1} << 40;
//! Largest number of steps K = T/h a run may take.
inline constexpr double kMaxSteps = 1e9;
//! Largest platoon.
inline constexpr int kMaxFollowers = 100000;
//! Largest number of values a pmf may have (the sampler searches them linearly).
inline constexpr int kMaxPmfValues = 100000;
//! Largest bound on relative speeds: with every acceleration saturated at Dmax = max(D0, the pmf's
//! values), |v| <= v0 + Dmax T, so |RV| <= 2 (v0 + Dmax T); that must not exceed this, so that a
//! severity, its square and their sums stay inside ExactSum's terms (core/exact_sum.h).
inline constexpr double kMaxSpeedBound_mps = 4e6;
//! Largest extent of the platoon: N (d + hw v0) + (v0 + Dmax T) T must not exceed this, so that
//! positions keep a spacing resolution far below a millimetre.
inline constexpr double kMaxPosition_m = 1e12;
//! Largest standard deviation of the radar's noise (m and m/s).
inline constexpr double kMaxNoiseSigma = 1e6;
//! Largest number of commands the brakes' dead time keeps, (theta / h + 1) per vehicle and lane
//! of a batch (model/dynamics/actuator_stage.h): 2^20, so that a lane's ring is at most 8 MB.
inline constexpr double kMaxDeadTimeCells = 1 << 20;
//! Largest bound on a follower's command before saturation, so that it stays finite.
inline constexpr double kMaxCommandBound_mps2 = 1e300;

//! Whether the common lag `tau` enters the simulation: as the leader's lag (options.leader_lag) or
//! as every follower's (coordination cacc with vehicles.tau fixed). Otherwise tau is unused: any
//! value is accepted, no rule reads it, and it is written as tau0 (io/field_registry.h).
bool tau_is_used(const Scenario& s);
//! Whether the followers' control law (r, ka, kv, kp) and what feeds it (comms, sensors,
//! vehicles) enter the simulation: coordination cacc. With coordination none they are unused.
bool law_is_used(const Scenario& s);

//! Throws FieldError for the first rule the experiment breaks; `where` names its origin. Besides
//! each field's range it bounds what the kernel derives from them (speeds, positions, commands:
//! see the constants above), so no NaN or infinity can reach a result.
void validate(const Experiment& e, const std::string& where);

//! Legal but unwise choices, one readable sentence each (empty when there is nothing to say).
std::vector<std::string> warnings(const Experiment& e);

}  // namespace platoon
