#pragma once
//! The memory of one block of lanes: the state the kernel's step body moves (kernel/step_body.inc).
//!
//! A block is one SIMD vector of lanes (W samples) in the lanes' value type T (double, or float
//! with precision single). Its state is vehicle-major and interleaved: vehicle i's fields are the
//! W-lane vectors at [(i * kFields + field) * W], so that the body addresses every field of a
//! vehicle and of its predecessors as constant offsets from one pointer. Rows 0..N are the
//! vehicles, row N + 1 a sentinel behind the last follower that never collides. Beside the records:
//! the commands the brakes' dead time keeps, the messages in flight and held, the radar's noise,
//! the Philox words of a step and the block's outcomes. A record field a batch does not use is
//! allocated and never touched; a buffer it does not use has size 0 (BlockMemory::resize).

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/aligned_vector.h"

namespace platoon {

struct KernelConfig;

//! A vehicle's fields in a block record, in this order. The state: position (double: absolute;
//! float: travel since t = 0, kept only where a message carries it), speed, acceleration, D_i, CS
//! (the pair with the vehicle ahead has collided); float: the gap to the vehicle ahead and the last
//! step's displacement. The lag's constants (per-lane lags: paper rk4_gain; exact decay, v_gain,
//! x_gain); connected (1 or 0); the radar's kept reading (a radar period); the sender's message
//! advanced by its age (delayed feed, kinematic); the AEB latch; truck (1 or 0); the leader's
//! profile p[k].
// clang-format off
enum class Field : int {
  x, v, a, D, cs, gap, dx,
  gain0, gain1, gain2, connected,
  radar_gap, radar_rel, advanced_x, advanced_v,
  triggered, truck, profile,
  count
};
// clang-format on
inline constexpr int kFields = static_cast<int>(Field::count);

//! The most lanes a block has (a vector of floats at AVX-512); rows of a batch are padded to it.
inline constexpr int kMaxBlockLanes = 16;
//! A held message's fields (lossy feed): position, speed, acceleration, the step it was sent, and
//! the Gilbert-Elliott chain's state of its link (1: Bad).
inline constexpr int kHeldFields = 5;
//! A ring message's fields: the sender's position, speed and acceleration.
inline constexpr int kRingFields = 3;

using AlignedWords = std::vector<std::uint32_t, CacheAligned<std::uint32_t>>;

template <class T>
using AlignedRow = std::vector<T, CacheAligned<T>>;

//! One block's buffers in the value type T, sized once per batch for kMaxBlockLanes lanes.
template <class T>
struct BlockMemory {
  AlignedRow<T> records;  //!< [(vehicle * kFields + field) * W + lane]
  //! The dead time (kernel/step_body.inc): [(slot * (N + 1) + follower) * W + lane], slot = the
  //! step modulo the ring's length, the saturated command of that step.
  AlignedRow<T> delay;
  AlignedRow<T> ring;   //!< [((slot * (N + 1) + sender) * kRingFields + field) * W + lane]
  AlignedRow<T> held;   //!< [(link * kHeldFields + field) * W + lane], link = (i - 1) r + q - 1
  AlignedRow<T> zeros;  //!< W zeros: a stale message's acceleration
  AlignedFloats noise;  //!< [(follower * 2 + {gap, rel}) * W + lane]: the step's normals
  AlignedWords words;   //!< [(row * 4 + word) * W + lane]: the Philox words of a step's draws
  AlignedWords sample_lo, sample_hi;  //!< [lane]: the sample's counter bits 0..31 and 32..39
  AlignedDoubles rv, ct;  //!< [vehicle * W + lane]: RV at impact and the step count of the hit
  AlignedDoubles score;   //!< [vehicle * W + lane]: link l's cross-entropy score (rows 1..N)
  AlignedDoubles steps;   //!< [lane]: the steps the lane's sample has run (the slot queue)
  std::vector<int> sample;  //!< [lane]: the batch lane a slot runs, -1 idle (the slot queue)

  void resize(const KernelConfig& k);
};

}  // namespace platoon
