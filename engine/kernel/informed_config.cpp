#include "kernel/informed_config.h"

#include <cassert>

namespace platoon {

InformedConfig InformedConfig::make(const Scenario& s, std::uint64_t seed) {
  InformedConfig c;
  c.stages = ChannelStages::make(s);
  c.on = s.coordination == Coordination::cacc &&
         (!c.stages.identity() || s.vehicles.lag != LagModel::fixed);
  assert(c.beacon_steps() >= 1 && c.latency_steps() >= 0);
  if (!c.stages.loss.identity())
    c.feed = Feed::lossy;
  else if (!c.stages.exchange.identity() || !c.stages.latency.identity())
    c.feed = Feed::delayed;
  else
    c.feed = Feed::direct;
  // A ring holds the messages a sender still has in flight: at step k the one in use, sent at
  // beacon floor((k - L) / B), up to the newest, floor(k / B): ceil(L / B) + 1 of them (when B
  // does not divide L, the message of the last beacon is in flight beside the one in use). The
  // lossy feed without latency reads a message from its sender's current state, at the step it
  // is sent.
  const bool ring = c.feed == Feed::delayed || (c.feed == Feed::lossy && c.latency_steps() > 0);
  const std::int64_t B = c.beacon_steps(), L = c.latency_steps();
  c.ring_slots = ring ? (L + B - 1) / B + 1 : 0;
  c.key0 = static_cast<std::uint32_t>(seed);
  c.key1 = static_cast<std::uint32_t>(seed >> 32);
  return c;
}

void InformedRows::resize(const InformedConfig& c, int followers, int r, int lanes,
                          bool single_rows) {
  const auto rows = static_cast<std::size_t>(followers + 2);
  const auto L = static_cast<std::size_t>(lanes);
  const auto links = static_cast<std::size_t>(followers) * static_cast<std::size_t>(r > 0 ? r : 1);
  if (!c.on) {
    *this = InformedRows{};
    return;
  }
  connected.assign(c.mixed() ? rows * L : 0, 1.0);
  gain0.assign(rows * L, 0.0);
  gain1.assign(rows * L, 0.0);
  gain2.assign(rows * L, 0.0);
  zeros.assign(L, 0.0);
  sample_lo.assign(L, 0u);
  sample_hi.assign(L, 0u);
  for (AlignedWords* m : {&words0, &words1, &words2, &words3}) m->assign(L, 0u);
  for (AlignedWords* m : {&noise_radius, &noise_angle}) m->assign(c.noise() ? rows * L : 0, 0u);
  for (AlignedFloats* m : {&noise_gap, &noise_rel}) m->assign(c.noise() ? rows * L : 0, 0.0f);
  for (AlignedDoubles* m : {&radar_gap, &radar_rel}) m->assign(c.sampled() ? rows * L : 0, 0.0);
  const std::size_t ring =
      static_cast<std::size_t>(c.ring_slots) * static_cast<std::size_t>(followers + 1) * L;
  for (AlignedDoubles* m : {&ring_x, &ring_v, &ring_a}) m->assign(ring, 0.0);
  const bool advanced = c.feed == Feed::delayed && c.stages.compensation.kinematic;
  const auto senders = static_cast<std::size_t>(followers > 1 ? followers - 1 : 0);  // 0..N-2
  for (AlignedDoubles* m : {&advanced_x, &advanced_v}) m->assign(advanced ? senders * L : 0, 0.0);
  const std::size_t held = c.feed == Feed::lossy ? links * L : 0;
  for (AlignedDoubles* m : {&held_x, &held_v, &held_a, &held_sent, &chain_bad})
    m->assign(held, 0.0);
  single = InformedSingleRows{};
  if (!single_rows) return;
  // The float twins: a block per vehicle, and the other rows sized as the double ones.
  InformedSingleRows& f = single;
  f.vehicles.assign(rows * static_cast<std::size_t>(kSingleRows) * L, 0.0f);
  const auto twin = [](AlignedFloats& m, const AlignedDoubles& d) { m.assign(d.size(), 0.0f); };
  twin(f.ring_x, ring_x), twin(f.ring_v, ring_v), twin(f.ring_a, ring_a);
  twin(f.held_x, held_x), twin(f.held_v, held_v), twin(f.held_a, held_a);
  twin(f.held_sent, held_sent), twin(f.chain_bad, chain_bad);
  twin(f.zeros, zeros);
  f.u.assign(L, 0.0f);
  f.origin.assign(rows, 0.0);
}

}  // namespace platoon
