#include "model/information_channel.h"

#include <cassert>

namespace platoon {

namespace {

//! floor(a / b) for b > 0.
std::int64_t floor_div(std::int64_t a, std::int64_t b) {
  return a >= 0 ? a / b : -((-a + b - 1) / b);
}

}  // namespace

InformationChannel::InformationChannel(const Scenario& s, const std::vector<bool>& connected,
                                       const std::vector<double>& x0_m, std::uint64_t seed,
                                       std::uint64_t sample, LossOverride lost)
    : s_(&s),
      stages_(ChannelStages::make(s)),
      n_(s.followers),
      r_(s.coordination == Coordination::none ? 1 : (s.r > 0 ? s.r : 1)),
      beacon_(s.beacon_steps()),
      latency_(s.latency_steps()),
      max_age_(s.max_age_steps()),
      direct_(stages_.messages_direct() && !lost),
      radar_(static_cast<std::size_t>(n_ + 1)),
      connected_(connected.begin(), connected.end()),
      seed_(seed),
      sample_(sample),
      override_(std::move(lost)),
      sent_(static_cast<std::size_t>(n_ + 1)),
      first_message_(static_cast<std::size_t>(n_ + 1)),
      held_(static_cast<std::size_t>(n_ * r_)),
      loss_(static_cast<std::size_t>(n_ * r_), LinkLoss(LossParams::make(s.comms))) {
  assert(static_cast<int>(connected.size()) == n_ + 1 && static_cast<int>(x0_m.size()) == n_ + 1);
  // The steady past: messages m_first .. -1, m_first the newest that arrived before step 0.
  const std::int64_t m_first = floor_div(-1 - latency_, beacon_);
  for (int j = 0; j <= n_; ++j) {
    first_message_[j] = m_first;
    for (std::int64_t m = m_first; m < 0; ++m) {
      const std::int64_t sent = m * beacon_;
      sent_[j].push_back(
          {x0_m[j] + s.v0_mps * (static_cast<double>(sent) * s.h_s), s.v0_mps, 0.0, sent});
    }
  }
  for (int i = 1; i <= n_; ++i)
    for (int q = 1; q <= r_ && q <= i; ++q) held_[link(i, q)] = sent_[i - q].front();
}

void InformationChannel::exchange(std::int64_t k, const std::vector<double>& x,
                                  const std::vector<double>& v, const std::vector<double>& a) {
  if (RadarStage::measures_at(stages_.radar, k))
    for (int i = 1; i <= n_; ++i)
      radar_[i] =
          RadarStage::read(stages_.radar, seed_, sample_, i, k, x[i - 1] - x[i], v[i - 1] - v[i]);
  if (direct_) return;  // measure() reads the messages of this step from the state
  if (ExchangeStage::sends(stages_.exchange, k))
    for (int j = 0; j < n_; ++j)
      if (connected_[j]) sent_[j].push_back({x[j], v[j], a[j], k});
  if (!LatencyStage::arrives(stages_.latency, beacon_, k)) return;
  const std::int64_t m = (k - latency_) / beacon_;  // the message arriving now, on every link
  for (int i = 1; i <= n_; ++i) {
    if (!connected_[i]) continue;
    for (int q = 1; q <= r_ && q <= i; ++q) {
      const int j = i - q;
      if (!connected_[j]) continue;
      // The link's loss process sees every message m >= 0 in order, whatever the override.
      bool lost = false;
      if (m >= 0 && !stages_.loss.identity())
        lost = loss_[link(i, q)].lost(m, loss_uniforms(seed_, sample_, i, q, m));
      if (m >= 0 && override_) lost = override_(i, q, m);
      if (!lost) held_[link(i, q)] = sent_[j][static_cast<std::size_t>(m - first_message_[j])];
    }
  }
  // Message m has reached every receiver: older ones are no longer needed.
  for (int j = 0; j < n_; ++j)
    while (!sent_[j].empty() && first_message_[j] < m) {
      sent_[j].pop_front();
      ++first_message_[j];
    }
}

}  // namespace platoon
