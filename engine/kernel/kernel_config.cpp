#include "kernel/kernel_config.h"

#include <cassert>

#include "model/control_law.h"

namespace platoon {

bool KernelConfig::lane_lags() const {
  const ActuatorStage::Params& a = dynamics.actuator;
  return a.lag != LagModel::fixed || (dynamics.classes.mixed() && dynamics.classes.tau_s != a.tau_s);
}

KernelConfig KernelConfig::make(const Scenario& s, double D0_mps2, std::uint64_t seed) {
  KernelConfig k;
  k.followers = s.followers;
  k.r = s.coordination == Coordination::none ? 0 : s.r;
  k.coordination = s.coordination;
  k.options = s.options;
  k.steps = s.steps();
  k.step = StepConstants::make(s.h_s, s.tau_s);
  k.ka = s.ka;
  k.kv = s.kv;
  k.kp = s.kp;
  const ControlLaw law{s.ka, s.kv, s.kp, s.d_m, s.hw_s};
  for (int q = 0; q <= k.r; ++q) {
    k.spacing_m.push_back(law.spacing_of(q));
    k.headway_s.push_back(law.headway_of(q));
  }
  k.D0_mps2 = D0_mps2;
  k.tau_s = s.tau_s;
  k.v0_mps = s.v0_mps;
  k.gap0_m = s.d_m + s.hw_s * s.v0_mps;
  k.channel = ChannelStages::make(s);
  k.dynamics = DynamicsStages::make(s);
  assert(k.beacon_steps() >= 1 && k.latency_steps() >= 0);
  if (s.coordination == Coordination::none || (k.channel.identity() && !k.lane_lags()))
    k.feed = Feed::ideal;
  else if (!k.channel.loss.identity())
    k.feed = Feed::lossy;
  else if (!k.channel.exchange.identity() || !k.channel.latency.identity())
    k.feed = Feed::delayed;
  else
    k.feed = Feed::direct;
  // A ring holds the messages a sender still has in flight: at step k the one in use, sent at
  // beacon floor((k - L) / B), up to the newest, floor(k / B): ceil(L / B) + 1 of them (when B
  // does not divide L, the message of the last beacon is in flight beside the one in use). The
  // lossy feed without latency reads a message from its sender's current state, at the step it
  // is sent.
  const bool ring = k.feed == Feed::delayed || (k.feed == Feed::lossy && k.latency_steps() > 0);
  const std::int64_t B = k.beacon_steps(), L = k.latency_steps();
  k.ring_slots = ring ? (L + B - 1) / B + 1 : 0;
  k.key0 = static_cast<std::uint32_t>(seed);
  k.key1 = static_cast<std::uint32_t>(seed >> 32);
  return k;
}

}  // namespace platoon
