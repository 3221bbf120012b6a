#pragma once
//! Whether the message stages (exchange, latency, loss) are all at identity: every message
//! arrives at the step it is sent, every step. The stages downstream of them (hold or degrade,
//! compensation) then see messages of age 0 only, and are at identity whatever their fields say.

#include "model/channel/exchange.h"
#include "model/channel/latency.h"
#include "model/channel/loss.h"

namespace platoon {

//! Every message arrives at once and whole (a beacon every step, no latency, no loss).
inline bool messages_direct(const Scenario& s) {
  return ExchangeStage::make(s).identity() && LatencyStage::make(s).identity() &&
         LossStage::make(s).identity();
}

}  // namespace platoon
