#pragma once
//! The brake actuation stage (docs/MODEL.md, "How vehicles brake"): a follower's saturated command
//! ubar[k] reaches its brakes after a pure delay, the dead time theta_i (a whole number of steps
//! D_i = theta_i / h), and then goes through the first-order lag tau_i (model/vehicle_dynamics.h):
//! the lag integrates ubar[k - D_i], and 0 (the steady cruise) before t = 0. Without coordination a
//! follower brakes at -D_i from step D_i on and cruises (a = 0) before. theta_i and tau_i are those
//! of the follower's class (model/dynamics/class_stage.h: cars, or trucks). With
//! options.followers_stop_at_rest the brakes cannot drive a follower backwards (kernel/reference.cpp
//! applies it to the delayed command, the one the brakes act on). At identity (no dead time) the
//! lag integrates ubar[k]: the paper.

#include <cmath>
#include <cstdint>
#include <vector>

#include "core/inline.h"
#include "model/channel/stage_field.h"

namespace platoon {

struct ActuatorStage {
  //! The stage's constants for one batch.
  struct Params {
    Integrator integrator = Integrator::paper;
    double tau_s = 0;                   //!< the cars' lag, when fixed
    LagModel lag = LagModel::fixed;     //!< the cars' lag model
    double tau_min_s = 0, tau_max_s = 0;
    bool stop_at_rest = false;          //!< options.followers_stop_at_rest
    std::int64_t dead_steps = 0;        //!< the cars' theta / h
    std::int64_t truck_dead_steps = 0;  //!< the trucks' (0 when there are none)
    bool delayed() const { return dead_steps > 0 || truck_dead_steps > 0; }
    //! The two classes' dead times differ (a lane's class picks its own).
    bool per_class() const { return dead_steps != truck_dead_steps; }
    //! Commands a ring must keep: the longest dead time plus the current step.
    std::int64_t slots() const {
      return (dead_steps > truck_dead_steps ? dead_steps : truck_dead_steps) + 1;
    }
    //! No dead time (the lag and the stop option are the paper's semantics and its options).
    bool identity() const { return !delayed(); }
    bool operator==(const Params&) const = default;
  };
  //! theta / h rounded to the nearest whole step (validation insists it is whole).
  static std::int64_t steps_of(double seconds, double h_s) {
    return seconds > 0 ? std::llround(seconds / h_s) : 0;
  }
  static Params make(const Scenario& s) {
    Params p;
    p.integrator = s.options.integrator;
    p.tau_s = s.tau_s;
    p.lag = s.vehicles.lag;
    if (p.lag == LagModel::uniform) p.tau_min_s = s.vehicles.tau_min_s, p.tau_max_s = s.vehicles.tau_max_s;
    p.stop_at_rest = s.options.followers_stop_at_rest;
    p.dead_steps = steps_of(s.brakes.dead_time_s, s.h_s);
    p.truck_dead_steps = s.trucks.present() ? steps_of(s.trucks.dead_time_s, s.h_s) : p.dead_steps;
    return p;
  }

  //! Reference: one follower's dead time, the commands of its last D steps.
  class Delay {
   public:
    explicit Delay(std::int64_t steps) : past_(static_cast<std::size_t>(steps), 0.0) {}
    //! The command the brakes act on at this step, given this step's saturated command: the one
    //! of D steps ago (0 before t = 0), or this one when D = 0.
    double push(double command) {
      if (past_.empty()) return command;
      const double out = past_[next_];
      past_[next_] = command;
      next_ = next_ + 1 == past_.size() ? 0 : next_ + 1;
      return out;
    }

   private:
    std::vector<double> past_;
    std::size_t next_ = 0;
  };

  //! Reference and lane code, without coordination: the brakes act from step D on (the lane's
  //! `braking`: its step is D or later), -D_i then, 0 (the cruise) before.
  template <class V, class M>
  static PLATOON_INLINE V uncoordinated(M braking, V D) {
    const V zero{};
    return braking ? zero - D : zero;
  }

  //! Its registry entry: the cars' dead time (the trucks' is model/dynamics/class_stage.h's).
  static std::vector<StageField> fields() {
    StageField dead = stage_steps(
        "brakes.dead_time", "dead-time", "brakes_dead_time",
        "every follower's brake dead time (a pure delay before the lag; the cars' when trucks "
        "are present), a multiple of h; 0 = none",
        [](Scenario& s) -> double& { return s.brakes.dead_time_s; }, "0 = none");
    dead.blank_at_default = true;
    return {dead};
  }
};

}  // namespace platoon
