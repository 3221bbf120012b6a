#pragma once
//! What a follower knows, as a row of small named stages (docs/MODEL.md, "what a follower
//! knows"), in the order the information flows: the radar (sampling and noise), the V2V exchange
//! (beacons), the latency, the loss, hold or degrade, compensation, and connectivity (which links
//! exist at all). As Celeritas's along-step actions, each stage is one file in model/channel/ that
//! owns
//!  - its registry entries and their rules (`fields()`: io/field_registry.cpp makes the flags,
//!    JSON and CSV of them, model/validate.cpp checks their ranges and modes),
//!  - its constants for one batch (`Params`, made once from the Scenario) and its own answer to
//!    "am I the identity?" (`Params::identity()`),
//!  - its reference code (model/information_channel.h calls it) and its lane code, which the
//!    kernel's vector code (kernel/law_lanes.inc, kernel/message_lanes.inc) follows operation for
//!    operation, each piece named after the stage function it mirrors.
//! The kernel's ideal feed is every stage at identity (ChannelStages::identity()) with one lag;
//! the translations of the Scenario (kernel/kernel_config.h, kernel/horizon_bound.h, the
//! reference's channel) read the stages' Params instead of deriving the predicates again.
//!
//! How to add a stage or a field of one: docs/ARCHITECTURE.md, "How to add a model feature".

#include <vector>

#include "model/channel/compensation.h"
#include "model/channel/connectivity.h"
#include "model/channel/delivery.h"
#include "model/channel/exchange.h"
#include "model/channel/hold.h"
#include "model/channel/latency.h"
#include "model/channel/loss.h"
#include "model/channel/radar.h"

namespace platoon {

//! Every stage's constants for one batch: the row of stages.
struct ChannelStages {
  RadarStage::Params radar;
  ExchangeStage::Params exchange;
  LatencyStage::Params latency;
  LossStage::Params loss;
  HoldStage::Params hold;
  CompensationStage::Params compensation;
  ConnectivityStage::Params connectivity;

  static ChannelStages make(const Scenario& s) {
    return {RadarStage::make(s),       ExchangeStage::make(s), LatencyStage::make(s),
            LossStage::make(s),        HoldStage::make(s),     CompensationStage::make(s),
            ConnectivityStage::make(s)};
  }
  //! The message stages at identity: every message arrives at the step it is sent (delivery.h).
  bool messages_direct() const {
    return exchange.identity() && latency.identity() && loss.identity();
  }
  //! Every stage at identity: each follower knows its predecessors' true state at every step.
  bool identity() const {
    return radar.identity() && messages_direct() && hold.identity() && compensation.identity() &&
           connectivity.identity();
  }
};

//! Every channel stage's fields, in the registry's order.
inline const std::vector<StageField>& channel_fields() {
  static const std::vector<StageField> fields =
      stage_fields<ExchangeStage, LatencyStage, LossStage, HoldStage, CompensationStage, RadarStage,
                   ConnectivityStage>();
  return fields;
}

}  // namespace platoon
