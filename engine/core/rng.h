#pragma once
//! Counter-based random numbers: every value is a pure function of (seed, sample, vehicle, stream).
//!
//! Random123's Philox4x32-10 with key = seed and counter = (sample lo, sample hi, vehicle, stream),
//! so a sample's platoon does not depend on threads, batch size, schedule or process count, and
//! every grid point of a sweep sees the same platoons (common random numbers).

#include <cstdint>

#include <Random123/philox.h>

namespace platoon {

//! Named streams: one per kind of random quantity, so that adding one never shifts another.
enum class Stream : std::uint32_t {
  max_decel = 0,  //!< follower i's maximum deceleration D_i
};

//! A uniform double in [0, 1) from (seed, sample, vehicle, stream), 53 random bits.
inline double uniform01(std::uint64_t seed, std::uint64_t sample, std::uint32_t vehicle,
                        Stream stream) {
  using Philox = r123::Philox4x32;
  Philox gen;
  const Philox::key_type key = {
      {static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32)}};
  const Philox::ctr_type ctr = {{static_cast<std::uint32_t>(sample),
                                 static_cast<std::uint32_t>(sample >> 32), vehicle,
                                 static_cast<std::uint32_t>(stream)}};
  const Philox::ctr_type out = gen(ctr, key);
  const std::uint64_t bits = (static_cast<std::uint64_t>(out[0]) << 21) ^ (out[1] >> 11);
  return static_cast<double>(bits & ((std::uint64_t{1} << 53) - 1)) * 0x1.0p-53;
}

}  // namespace platoon
