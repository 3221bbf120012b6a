#pragma once
//! One emergency-braking experiment's parameters: a plain struct whose defaults are the paper's.
//!
//! Symbols follow the paper (Section IV) and docs/MODEL.md; units are in the member names. JSON
//! lives in io/experiment_json.h, validation in model/validate.h: this header knows neither.

#include <cstdint>
#include <string>
#include <vector>

#include "core/pmf.h"
#include "model/braking.h"
#include "model/comms.h"
#include "model/sampling.h"
#include "model/sensors.h"
#include "model/vehicles.h"

namespace platoon {

//! How followers brake: not at all coordinated (Table I), or with the CACC / CACC+ law over r predecessors.
enum class Coordination { none, cacc };
//! How the lag dynamics are stepped: the paper's scheme (eq. 9) or the exact zero-order-hold solution.
enum class Integrator { paper, exact };

//! Options beyond the paper's semantics (docs/MODEL.md); all off in the paper's sweeps.
struct ModelOptions {
  Integrator integrator = Integrator::paper;
  bool followers_stop_at_rest = false;  //!< brakes never drive a follower backwards
  bool leader_lag = false;              //!< the leader's command -D0 passes through the lag tau
};

//! The arithmetic of the kernel: double (the default, bit-identical to the scalar reference) or
//! single (float lanes, validated statistically against double; see kernel/).
enum class Precision { double_precision, single_precision };

//! The platoon, its controller and the numerics: everything but D0, the samples and the seed.
struct Scenario {
  int followers = 10;  //!< N: vehicles 1..N follow the leader 0
  Coordination coordination = Coordination::cacc;
  int r = 1;  //!< predecessors each follower listens to (1 = CACC, >= 2 = CACC+)
  double tau_s = 0.5;   //!< actuator lag of every follower
  double tau0_s = 0.5;  //!< lag bound of the string-stability region (Fig. 4)
  double ka = 0.2;      //!< gain on each predecessor's acceleration
  double kv = 0.92;     //!< gain on each relative velocity, 1/s
  double kp = 0.03;     //!< gain on each spacing error, 1/s^2
  double hw_s = 0.86;   //!< time headway
  double d_m = 6.0;     //!< standstill spacing
  double v0_mps = 25.0; //!< initial speed of every vehicle
  double T_s = 50.0;    //!< horizon
  double h_s = 0.01;    //!< time step
  PmfSpec decel;        //!< distribution of the followers' maximum decelerations D_i
  ModelOptions options;
  CommsSpec comms;       //!< the V2V channel (ideal by default)
  SensorSpec sensors;    //!< the radar's noise and period (none, every step by default)
  VehicleSpec vehicles;  //!< per-vehicle lag and connectivity (tau and all connected by default)
  Precision precision = Precision::double_precision;
  SamplingSpec sampling;  //!< crude Monte Carlo (default) or importance sampling of the D_l
  EventSpec event;        //!< the event P counts (default: any collision)
  LeaderProfileSpec leader;  //!< the leader's braking profile (the paper's step to -D0 by default)
  BrakeSpec brakes;          //!< the followers' brakes: dead time, overrides (none by default)
  TruckSpec trucks;          //!< a second class of vehicle (none by default)

  //! K = T/h, rounded to the nearest integer (validation insists T/h is whole).
  std::int64_t steps() const;
  //! Predecessors follower i uses: min(r, i), or 0 without coordination.
  int terms_for(int i) const { return coordination == Coordination::none ? 0 : (r < i ? r : i); }
  //! Steps between beacons (beacon / h, at least 1) and of latency (latency / h).
  std::int64_t beacon_steps() const;
  std::int64_t latency_steps() const;
  //! The largest message age in whole steps that `degrade` still uses: floor(max_age / h), with a
  //! tolerance of 1e-9 step so that decimal inputs such as 0.5 s / 0.01 s give 50.
  std::int64_t max_age_steps() const;
  //! True when every follower knows its predecessors' true state at every step: coordination
  //! none, or every stage of what a follower knows at identity (model/channel/stages.h). The
  //! kernel then runs its fast path, which gives the paper's numbers bit for bit. (The lag model
  //! does not matter here.)
  bool ideal_information() const;
};

//! The paper's 11 leader decelerations, 4.75 .. 9.75 in steps of 0.5 m/s^2.
std::vector<double> paper_D0_values();

//! A scenario run over a list of leader decelerations with n samples each: one job of a sweep.
struct Experiment {
  Scenario scenario;
  std::vector<double> D0_mps2 = paper_D0_values();  //!< the leader's maximum decelerations
  std::int64_t samples = 2000;                       //!< n, Monte Carlo samples per D0
  std::uint64_t seed = 1;                            //!< key of the counter-based generator
};

const char* coordination_name(Coordination c);
const char* integrator_name(Integrator i);
//! One line naming the semantics, e.g. "paper" or "exact+followers_stop_at_rest+leader_lag".
std::string semantics_name(const ModelOptions& o);

}  // namespace platoon
