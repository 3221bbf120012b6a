#pragma once
//! Counter-based random numbers: every value is a pure function of (seed, sample, vehicle, stream,
//! index), so a sample's platoon does not depend on threads, batch size, schedule or process count,
//! and every grid point of a sweep sees the same platoons (common random numbers).
//!
//! Generator: Random123's Philox4x32-10, key = the 64-bit seed. The counter layout (four 32-bit
//! words) is the one place that decides which draw is which; it keeps the values of the draws
//! made before the layout had an index (D_i: stream 0, index 0), so published tables do not move:
//!
//!   word 0: sample bits 0..31
//!   word 1: sample bits 32..39 (bits 0..7)  | index bits 24..47 (bits 8..31)
//!   word 2: vehicle (the follower, or the receiving follower of a link)
//!   word 3: stream (bits 0..7)              | index bits 0..23  (bits 8..31)
//!
//! so samples < 2^40 (validate.h's kMaxSamples), 2^32 vehicles, 256 streams and a 48-bit index
//! (a step, a message, or a message and a link offset: see each stream below).

#include <Random123/philox.h>

#include <array>
#include <cstdint>

#include "core/inline.h"

namespace platoon {

//! Named streams: one per kind of random quantity, so that adding one never shifts another.
enum class Stream : std::uint32_t {
  max_decel = 0,    //!< D_i of follower i (index 0)
  lag = 1,          //!< tau_i of follower i when drawn (index 0)
  connected = 2,    //!< whether follower i is connected, at a penetration rate (index 0)
  radar_noise = 3,  //!< followers 2p - 1 and 2p's radar noise at step k (vehicle p, index k)
  loss = 4,         //!< link (i - q -> i), message m: vehicle i, index (q << 31) | m
  pilot = 5,        //!< D_i of follower i in cross-entropy pilot round t (index t)
  component = 6,    //!< a mixture proposal's component of the sample (vehicle 0, index 0)
  vehicle_class = 7,  //!< whether follower i is a truck, at a share (index 0)
};

// How each stream's words are used (the one place that says which word is which):
//   max_decel, lag, connected, vehicle_class: uniform01 of words 0, 1 (model/vehicle_draw.h);
//   pilot: uniform01 of words 0, 1 (kernel/cross_entropy.cpp; vehicle 0: a mixture's component);
//   component: uniform01 of words 0, 1 (model/proposal.h, a mixture's component);
//   radar_noise: words 0, 1 follower 2p - 1's Box-Muller radius and angle, words 2, 3 follower
//         2p's (model/radar_noise.h);
//   loss: words 0, 1 the Bernoulli trial or the Gilbert-Elliott chain's transition, words 2, 3
//         the Gilbert-Elliott loss trial given the chain's state (model/loss_process.h).

//! Largest index the layout holds (48 bits).
inline constexpr std::uint64_t kMaxRngIndex = (std::uint64_t{1} << 48) - 1;
//! Bits of the loss stream's index that hold the message number (the link offset q sits above).
inline constexpr int kLossMessageBits = 31;

//! Word 1 of a counter from the sample's bits 32..39 (sample_hi8) and the index: the kernel
//! builds counters a row of lanes at a time from these (kernel/message_lanes.inc, drawn by
//! kernel/philox_lanes.inc), rng_counter from the same functions.
PLATOON_INLINE constexpr std::uint32_t rng_counter_word1(std::uint32_t sample_hi8,
                                                         std::uint64_t index) {
  return (sample_hi8 & 0xffu) | static_cast<std::uint32_t>(((index >> 24) & 0xffffffu) << 8);
}
//! Word 3 of a counter: the stream and the index's low 24 bits.
PLATOON_INLINE constexpr std::uint32_t rng_counter_word3(Stream stream, std::uint64_t index) {
  return static_cast<std::uint32_t>(stream) | static_cast<std::uint32_t>((index & 0xffffffu) << 8);
}

//! The Philox counter of one draw (see the layout above).
inline std::array<std::uint32_t, 4> rng_counter(std::uint64_t sample, std::uint32_t vehicle,
                                                Stream stream, std::uint64_t index = 0) {
  return {static_cast<std::uint32_t>(sample),
          rng_counter_word1(static_cast<std::uint32_t>(sample >> 32), index), vehicle,
          rng_counter_word3(stream, index)};
}

//! The four 32-bit words of one Philox4x32-10 draw.
inline std::array<std::uint32_t, 4> random_words(std::uint64_t seed, std::uint64_t sample,
                                                 std::uint32_t vehicle, Stream stream,
                                                 std::uint64_t index = 0) {
  using Philox = r123::Philox4x32;
  Philox gen;
  const Philox::key_type key = {
      {static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32)}};
  const auto c = rng_counter(sample, vehicle, stream, index);
  const Philox::ctr_type ctr = {{c[0], c[1], c[2], c[3]}};
  const Philox::ctr_type out = gen(ctr, key);
  return {out[0], out[1], out[2], out[3]};
}

//! The double equal to w, through a signed conversion (one instruction on every x86 SIMD level,
//! where unsigned and 64-bit conversions are missing before AVX-512): exact.
PLATOON_INLINE double exact_double_of_u32(std::uint32_t w) {
  return static_cast<double>(static_cast<std::int32_t>(w ^ 0x80000000u)) + 2147483648.0;
}

//! A uniform double in [0, 1) with 53 random bits: (w0 2^21 + (w1 >> 11)) 2^-53, computed as
//! w0 2^-32 + (w1 >> 11) 2^-53 (both parts and their sum exact), so that it vectorises.
PLATOON_INLINE double uniform01_of_words(std::uint32_t w0, std::uint32_t w1) {
  return exact_double_of_u32(w0) * 0x1.0p-32 + exact_double_of_u32(w1 >> 11) * 0x1.0p-53;
}

//! A uniform double in [0, 1) with 53 random bits from words 0 and 1 of a draw.
inline double uniform01_of(const std::array<std::uint32_t, 4>& w) {
  return uniform01_of_words(w[0], w[1]);
}

//! A uniform double in [0, 1) from (seed, sample, vehicle, stream, index), 53 random bits.
inline double uniform01(std::uint64_t seed, std::uint64_t sample, std::uint32_t vehicle,
                        Stream stream, std::uint64_t index = 0) {
  return uniform01_of(random_words(seed, sample, vehicle, stream, index));
}

}  // namespace platoon
