#pragma once
//! The scalar reference's channel (docs/MODEL.md, "what a follower knows"): the V2V messages in
//! flight and held, the radar, and the measured state they give each follower. Plain containers
//! and branches, to be read beside docs/MODEL.md; the batch kernel implements the same rules in its
//! own lanes (kernel/law_lanes.inc, kernel/message_lanes.inc) and is tested against this.
//!
//! Choices where docs/MODEL.md is silent:
//!  - Beacon phase: message m of every connected vehicle is sent at step m B (B = beacon_steps),
//!    m = 0 at step 0, carrying (x, v, a) at that step before its update (a frozen vehicle sends
//!    its frozen state; a vehicle that has collided still sends). Follower N's messages reach
//!    nobody. An unconnected follower sends nothing and receives nothing.
//!  - Before t = 0: message m < 0 was sent at step m B with x = x(0) + v0 (m B h), v = v0, a = 0,
//!    and is never lost. At step 0 each link holds the newest such message that arrived before
//!    step 0, m = floor((-1 - L) / B) (L = latency_steps).
//!  - Order within step k: first every sender's step-k message is sent, then every message whose
//!    arrival step m B + L is k arrives (or is lost), then the law reads what is held. So with
//!    L = 0 a message is used at the step it is sent.
//!  - Per link the newest message received is held (messages of a sender arrive in order with a
//!    fixed latency, so that is all the state a link needs); its age at step k is (k - m B) steps.
//!  - degrade: a message is used iff its age in steps <= max_age_steps() (floor(max_age / h));
//!    max_age = 0 therefore uses a message only at the step it is sent (L = 0).
//!  - compensation kinematic: a held message of age a > 0 is advanced by model/measured_state.h's
//!    compensate_kinematic before the gap and relative speed of a q >= 2 term are formed; for q = 1
//!    the radar gives gap and speed and the acceleration is used as received, so it changes
//!    nothing there.
//!  - Radar (model/channel/radar.h): every follower's reading of its predecessor is taken at the
//!    radar's steps 0, P, 2P, ... first thing in exchange(k), from the step-k state (noise drawn
//!    with index k), connected or not, and held until the next one.
//! Each effect is a stage of model/channel/stages.h; this class strings their reference code
//! together.
//! A channel with messages every step, no latency and no loss (and no scripted loss) keeps no
//! messages: the newest one is then always the sender's state at this step, read from the state.

#include <cstdint>
#include <deque>
#include <functional>
#include <vector>

#include "model/channel/stages.h"
#include "model/loss_process.h"
#include "model/measured_state.h"
#include "model/radar_noise.h"
#include "model/scenario.h"

namespace platoon {

//! One broadcast: the sender's state at the step it was sent.
struct Message {
  double x_m = 0, v_mps = 0, a_mps2 = 0;
  std::int64_t sent_step = 0;
};

//! Replaces the loss process in hand-built tests: lost(receiver, q, message m >= 0).
using LossOverride = std::function<bool(int receiver, int q, std::int64_t message)>;

class InformationChannel {
 public:
  //! connected[j], x0_m[j] for vehicles j = 0..N (the leader connected); seed and sample key the
  //! loss and noise draws.
  InformationChannel(const Scenario& s, const std::vector<bool>& connected,
                     const std::vector<double>& x0_m, std::uint64_t seed, std::uint64_t sample,
                     LossOverride lost = {});

  //! Step k, before any vehicle moves: broadcasts of the step-k state, then the arrivals.
  void exchange(std::int64_t k, const std::vector<double>& x_m, const std::vector<double>& v_mps,
                const std::vector<double>& a_mps2);
  //! What follower i knows of vehicle i - q at step k (after exchange(k, ...)), from the step-k
  //! state.
  MeasuredTerm measure(std::int64_t k, int i, int q, const std::vector<double>& x_m,
                       const std::vector<double>& v_mps, const std::vector<double>& a_mps2) const;

 private:
  std::size_t link(int i, int q) const { return static_cast<std::size_t>((i - 1) * r_ + (q - 1)); }

  const Scenario* s_;
  ChannelStages stages_;
  int n_, r_;
  std::int64_t beacon_, latency_, max_age_;
  bool direct_;  //!< every message arrives at the step it is sent, every step (see above)
  std::vector<RadarReading> radar_;  //!< [i]: follower i's last radar reading
  std::vector<char> connected_;      //!< [j]: 1 when vehicle j is connected
  std::uint64_t seed_, sample_;
  LossOverride override_;
  std::vector<std::deque<Message>>
      sent_;  //!< [j]: messages first_message_[j], ... not yet delivered
  std::vector<std::int64_t> first_message_;
  std::vector<Message> held_;   //!< [link(i, q)]
  std::vector<LinkLoss> loss_;  //!< [link(i, q)]
};

// Inline: the reference calls it for every term of every step.
inline MeasuredTerm InformationChannel::measure(std::int64_t k, int i, int q,
                                                const std::vector<double>& x,
                                                const std::vector<double>& v,
                                                const std::vector<double>& a) const {
  const int j = i - q;
  const bool linked = ConnectivityStage::linked(connected_[i], connected_[j]);
  MeasuredTerm t;
  const Message now{x[j], v[j], a[j], k};
  const Message& msg = direct_ ? now : held_[link(i, q)];
  const std::int64_t age = k - msg.sent_step;
  const bool fresh = HoldStage::usable(stages_.hold.degrade, age, max_age_);
  if (q == 1) {  // radar for the gap and the relative speed
    t.gap_m = radar_[i].gap_m;
    t.rel_speed_mps = radar_[i].rel_speed_mps;
    t.available = true;
    t.accel_available = linked && fresh;
    t.a_pred_mps2 = t.accel_available ? msg.a_mps2 : 0.0;
    return t;
  }
  t.available = t.accel_available = linked && fresh;
  if (!t.available) return t;
  double x_msg = msg.x_m, v_msg = msg.v_mps;
  if (stages_.compensation.kinematic)
    compensate_kinematic(static_cast<double>(age) * s_->h_s, msg.x_m, msg.v_mps, msg.a_mps2, x_msg,
                         v_msg);
  t.gap_m = x_msg - x[i];
  t.rel_speed_mps = v_msg - v[i];
  t.a_pred_mps2 = msg.a_mps2;
  return t;
}

}  // namespace platoon
