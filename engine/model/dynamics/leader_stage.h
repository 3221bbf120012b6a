#pragma once
//! The leader stage (docs/MODEL.md, "How vehicles brake"): the leader's command is c[k] = -Ds while
//! k < ts / h (staged braking: a partial deceleration Ds for ts seconds, as a forward-collision
//! warning before full braking), then -D0. With a jerk limit J > 0 its profile moves toward the
//! command by at most J h per step, from the cruise's 0 before step 0:
//!   p[k] = p[k-1] + clamp(c[k] - p[k-1], -J h, +J h),  p[-1] = 0;
//! without one p[k] = c[k]. The leader's acceleration is p[k] while it moves (or, with
//! options.leader_lag, p passes through the lag tau), and once its speed would cross 0 it stays at
//! rest with a = 0, as in the paper. At identity (no stage, no jerk limit, no lag) the leader
//! brakes at exactly -D0 from step 0: the paper.
//!
//! As every stage (model/dynamics/stages.h): its fields, its Params (made once per batch; equal
//! Params mean the same leader), its reference code (kernel/reference.cpp) and its lane code (the
//! kernel's step body), the same function for both where it can be.

#include <cmath>
#include <cstdint>
#include <vector>

#include "core/inline.h"
#include "model/channel/stage_field.h"

namespace platoon {

struct LeaderStage {
  //! The stage's constants for one batch (D0 apart: it is the batch's, not the stage's).
  struct Params {
    std::int64_t stage_steps = 0;  //!< ts / h: the steps of the partial stage (0: none)
    double stage_decel_mps2 = 0;   //!< Ds
    double jerk_step_mps2 = 0;     //!< J h: the most p moves per step (0: no limit)
    bool lag = false;              //!< options.leader_lag
    bool staged() const { return stage_steps > 0; }
    bool jerk_limited() const { return jerk_step_mps2 > 0; }
    //! The command is not -D0 at every step (staged), or p does not follow it at once (jerk).
    bool profiled() const { return staged() || jerk_limited(); }
    bool identity() const { return !profiled() && !lag; }
    bool operator==(const Params&) const = default;
  };
  static Params make(const Scenario& s) {
    Params p;
    if (s.leader.stage_time_s > 0) {
      p.stage_steps = std::llround(s.leader.stage_time_s / s.h_s);
      p.stage_decel_mps2 = s.leader.stage_decel_mps2;
    }
    p.jerk_step_mps2 = s.leader.jerk_mps3 * s.h_s;
    p.lag = s.options.leader_lag;
    return p;
  }

  //! Reference and lane code: the command at a step, from whether the step is still in the
  //! stage (a bool, or a lane mask): -Ds there, -D0 after.
  template <class V, class M, class S>
  static PLATOON_INLINE V command(M in_stage, S stage_decel, S D0) {
    const V zero{};
    return in_stage ? zero - stage_decel : zero - D0;
  }
  //! Reference and lane code: the profile at a step from the one before and the step's command
  //! (Jerk: whether J > 0; jerk_step = J h).
  template <bool Jerk, class V, class S>
  static PLATOON_INLINE V follow(S jerk_step, V before, V command) {
    if constexpr (!Jerk) {
      (void)jerk_step, (void)before;
      return command;
    } else {
      const V zero{};
      const V up = zero + jerk_step, down = zero - jerk_step;
      const V change = command - before;
      const V above = change > down ? change : down;
      return before + (above < up ? above : up);
    }
  }
  //! Reference: the profile p[k] from p[k-1] (p[-1] = 0).
  static double profile(const Params& p, double D0, std::int64_t k, double before) {
    const double c = command<double>(k < p.stage_steps, p.stage_decel_mps2, D0);
    return p.jerk_limited() ? follow<true>(p.jerk_step_mps2, before, c)
                            : follow<false>(p.jerk_step_mps2, before, c);
  }

  //! Its registry entries: the jerk limit, the stage's deceleration and its duration.
  static std::vector<StageField> fields() {
    StageField jerk = stage_number(
        "leader.jerk", "leader-jerk", "leader_jerk", "m/s^3",
        "the most the leader's deceleration changes per second (0 = no limit: a step to the "
        "command at t = 0)",
        [](Scenario& s) -> double& { return s.leader.jerk_mps3; }, StageRange::non_negative);
    StageField decel = stage_number(
        "leader.stage_decel", "leader-stage-decel", "leader_stage_decel", "m/s^2",
        "staged braking: the leader's partial deceleration Ds for the first leader.stage_time "
        "seconds (then D0)",
        [](Scenario& s) -> double& { return s.leader.stage_decel_mps2; },
        StageRange::non_negative);
    decel.moot = [](const Scenario& s) { return !(s.leader.stage_time_s > 0); };
    StageField time = stage_steps(
        "leader.stage_time", "leader-stage-time", "leader_stage_time",
        "staged braking: how long the leader brakes at leader.stage_decel before D0, a multiple "
        "of h; 0 = no stage",
        [](Scenario& s) -> double& { return s.leader.stage_time_s; }, "0 = no stage");
    for (StageField* f : {&jerk, &decel, &time}) f->blank_at_default = true;
    return {jerk, decel, time};
  }
};

}  // namespace platoon
