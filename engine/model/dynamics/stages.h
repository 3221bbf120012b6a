#pragma once
//! How vehicles brake, as a row of stages (docs/MODEL.md, "How vehicles brake"), the way
//! model/channel/stages.h is what a follower knows: the leader (its profile), the law, the brake
//! actuation (dead time, then the lag), the overrides and the vehicle classes. As a channel
//! stage, each is one file in model/dynamics/ that owns
//!  - its registry entries (`fields()`: io/field_registry.cpp makes the flags, JSON and CSV of them,
//!    model/validate.cpp checks their ranges and modes);
//!  - its constants for one batch (`Params`, made once from the Scenario, with `operator==`: what
//!    is keyed on the dynamics, the horizon bound's cache, compares them, so that no field list is
//!    written by hand) and its own answer to "am I the identity?";
//!  - its reference code (kernel/reference.cpp) and its lane code (the kernel's step body,
//!    kernel/step_body.inc), one templated function for both wherever the arithmetic allows.
//! The paper's platoon is every stage at identity, and the kernel's fast instantiation of its one
//! step body is exactly that (kernel/step_plan.inc).
//!
//! How to add a stage or a field of one: docs/ARCHITECTURE.md, "How to add a model feature".

#include <vector>

#include "model/dynamics/actuator_stage.h"
#include "model/dynamics/aeb_stage.h"
#include "model/dynamics/class_stage.h"
#include "model/dynamics/law_stage.h"
#include "model/dynamics/leader_stage.h"

namespace platoon {

//! Every dynamics stage's constants for one batch: the row of stages.
struct DynamicsStages {
  LeaderStage::Params leader;
  LawStage::Params law;
  ActuatorStage::Params actuator;
  AebStage::Params aeb;
  ClassStage::Params classes;

  static DynamicsStages make(const Scenario& s) {
    return {LeaderStage::make(s), LawStage::make(s), ActuatorStage::make(s), AebStage::make(s),
            ClassStage::make(s)};
  }
  //! The stages beyond the paper at identity: the paper's leader, no dead time, no override, one
  //! class (the law and the lag are the paper's whatever their constants).
  bool identity() const {
    return leader.identity() && actuator.identity() && aeb.identity() && classes.identity();
  }
  //! The stages a follower's step keeps state for at identity: no dead time (its commands' ring),
  //! no override (its latch). The kernel's Plan has them or not as one choice (Plan::brakes).
  bool follower_stages_identity() const { return actuator.identity() && aeb.identity(); }
  bool operator==(const DynamicsStages&) const = default;
};

//! Every dynamics stage's fields, in the registry's order.
inline const std::vector<StageField>& dynamics_fields() {
  static const std::vector<StageField> fields =
      stage_fields<LeaderStage, ActuatorStage, AebStage, ClassStage>();
  return fields;
}

}  // namespace platoon
