#pragma once
//! The batch kernel's informed path (kernel/informed_steps.inc): what it needs beyond the fast
//! path when followers do not know their predecessors' true state (docs/MODEL.md, "what a follower
//! knows") or have lags of their own. Chosen once per batch; the fast path (batch_steps.inc)
//! runs whenever every stage of model/channel/stages.h is at identity and every follower has the
//! lag tau. The stages' own constants (ChannelStages) are read as they are; what is here besides
//! is the kernel's layout of them (the feed, the ring).
//!
//! Rows are vehicle-major like BatchState's: [row * stride + lane].

#include <cstdint>
#include <vector>

#include "core/aligned_vector.h"
#include "model/channel/stages.h"
#include "model/scenario.h"

namespace platoon {

//! Where the law's V2V quantities come from, fixed per batch.
enum class Feed {
  direct,   //!< every message arrives at the step it is sent, every step: the true current state
  delayed,  //!< beacons and/or latency, nothing lost: every link holds the same message, one ring
            //!< per sender
  lossy     //!< messages may be lost: each link holds its own newest message
};

//! The informed path's constants, derived once per batch.
struct InformedConfig {
  bool on = false;       //!< false: the fast path runs
  ChannelStages stages;  //!< each stage's constants (model/channel/stages.h)
  Feed feed = Feed::direct;
  std::int64_t ring_slots = 0;  //!< messages kept per sender: ceil(L / B) + 1, 0 without a ring
  std::uint32_t key0 = 0, key1 = 0;  //!< the seed as Philox key words

  bool noise() const { return stages.radar.noisy(); }       //!< radar noise on
  bool sampled() const { return stages.radar.sampled(); }   //!< radar held between steps
  bool mixed() const { return stages.connectivity.mixed; }  //!< some follower unconnected
  std::int64_t beacon_steps() const { return stages.exchange.beacon_steps; }
  std::int64_t latency_steps() const { return stages.latency.latency_steps; }
  const LossParams& loss() const { return stages.loss.process; }

  static InformedConfig make(const Scenario& s, std::uint64_t seed);
};

using AlignedWords = std::vector<std::uint32_t, CacheAligned<std::uint32_t>>;

//! precision single on the informed path: the rows of a vehicle's block (InformedSingleRows), in
//! this order. Each is a row of the tile's lanes; the block of vehicle i is
//! [i * kSingleRows + row][lane], so that every row of a vehicle and of its predecessors is a
//! constant offset from one base (kernel/informed_steps.inc's fixed rows).
//! The state: travel, speed, acceleration, D, CS, gap and displacement; the lag's gains;
//! mixed: 1 or 0; a radar period: the last reading; delayed feed, kinematic: the sender's
//! advanced message.
// clang-format off
enum class SingleRow : int {
  x, v, a, D, cs, gap, dx,
  gain0, gain1, gain2, connected,
  radar_gap, radar_rel,
  advanced_x, advanced_v,
  count
};
// clang-format on
inline constexpr int kSingleRows = static_cast<int>(SingleRow::count);

//! precision single on the informed path: the float rows its step loop moves, in gap form
//! (kernel/informed_steps.inc), filled from the double rows (BatchState's and InformedRows') when a
//! batch starts. Positions are travels, x - origin (the vehicle's position at t = 0, the same in
//! every lane), so that they stay small; gap holds x_{i-1} - x_i and dx the last step's
//! displacement. The rows per vehicle are one block per vehicle (SingleRow); the others are laid
//! out as the double rows.
struct InformedSingleRows {
  AlignedFloats vehicles;  //!< [vehicle * kSingleRows + SingleRow][lane]
  AlignedFloats ring_x, ring_v, ring_a;
  AlignedFloats held_x, held_v, held_a, held_sent, chain_bad;
  AlignedFloats zeros, u;
  AlignedDoubles origin;  //!< [vehicle]: its position at t = 0, the frame of its travel x
};

//! The informed path's rows.
struct InformedRows {
  AlignedDoubles connected;            //!< [vehicle]: 1 or 0 (mixed only); the leader 1
  AlignedDoubles gain0, gain1, gain2;  //!< [vehicle]: paper: rk4_gain; exact: decay, v_gain, x_gain
  AlignedWords sample_lo, sample_hi;   //!< [lane]: the sample's counter bits 0..31 and 32..39
  AlignedDoubles ring_x, ring_v, ring_a;  //!< [slot * (N + 1) + sender]: the last broadcasts
  //! [sender 0..N-2] (delayed feed, kinematic compensation): the message every link holds now,
  //! advanced by its age once per sender (kernel/informed_steps.inc, advance_messages)
  AlignedDoubles advanced_x, advanced_v;
  AlignedDoubles held_x, held_v, held_a,
      held_sent;             //!< [link]: the newest message received (lossy)
  AlignedDoubles chain_bad;  //!< [link]: the Gilbert-Elliott chain is in Bad (1) or Good (0)
  AlignedDoubles zeros;      //!< one row of 0: the acceleration of a stale message (delayed)
  //! [lane]: the words of one Philox draw per lane, the scratch of a row's per-step draws (radar
  //! noise, message loss: kernel/philox_rows.inc)
  AlignedWords words0, words1, words2, words3;
  //! [follower] (noise only): the radar-noise words of a measuring step (radius, angle) and the
  //! normals made from them (gap, relative speed); row N + 1 is spare
  AlignedWords noise_radius, noise_angle;
  AlignedFloats noise_gap, noise_rel;
  //! [follower] (a radar period only): the last radar reading, gap and relative speed
  AlignedDoubles radar_gap, radar_rel;
  //! precision single only: the float rows the step loop moves
  InformedSingleRows single;

  //! single: also sizes the float rows (precision single).
  void resize(const InformedConfig& c, int followers, int r, int lanes, bool single = false);
};

}  // namespace platoon
