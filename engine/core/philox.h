#pragma once
//! Philox4x32-10 (Salmon et al., "Parallel random numbers: as easy as 1, 2, 3", SC 2011) written
//! out on plain 32/64-bit integer arithmetic, branch-free and inline: the rounds and constants
//! that the kernel's explicit-vector copy (kernel/philox_lanes.inc) runs on whole rows of lanes,
//! and it vectorises in a `#pragma omp simd` loop too (one generator per lane). Its output equals
//! Random123's r123::Philox4x32 (10 rounds) bit for bit (tests/core/philox_test.cpp); core/rng.h
//! keeps using Random123 itself, so the kernel's draws are checked against an independent copy.

#include <cstdint>

#include "core/inline.h"

namespace platoon {

//! Four 32-bit words: a Philox counter or one draw.
struct PhiloxWords {
  std::uint32_t w0, w1, w2, w3;
};

//! The multipliers and the Weyl key increments of Philox4x32 (Random123's PHILOX_M4x32_*, _W32_*).
inline constexpr std::uint32_t kPhiloxM0 = 0xD2511F53u, kPhiloxM1 = 0xCD9E8D57u;
inline constexpr std::uint32_t kPhiloxW0 = 0x9E3779B9u, kPhiloxW1 = 0xBB67AE85u;

//! Philox4x32-10 of counter c under the key (k0, k1): ten rounds, the key bumped between rounds.
//! The words travel in 64-bit integers (their high halves kept 0), so that inside a lane loop of
//! doubles every value has the lanes' width: with AVX-512DQ GCC then multiplies with one vpmullq
//! per lane group instead of unpacking 32-bit lanes into even and odd halves (about twice as fast;
//! the bits are the same either way). Without DQ it builds the 64-bit product from shifts and
//! adds, which is why the kernel's rows use kernel/philox_lanes.inc instead.
PLATOON_INLINE PhiloxWords philox4x32_10(PhiloxWords c, std::uint32_t k0, std::uint32_t k1) {
  constexpr std::uint64_t kLow = 0xffffffffULL;
  std::uint64_t w0 = c.w0, w1 = c.w1, w2 = c.w2, w3 = c.w3, key0 = k0, key1 = k1;
#pragma GCC unroll 10
  for (int round = 0; round < 10; ++round) {
    // One round: the 64-bit products of words 0 and 2 with the multipliers; their high halves
    // are mixed with words 1 and 3 and the key, their low halves become words 1 and 3.
    const std::uint64_t p0 = (w0 & kLow) * std::uint64_t{kPhiloxM0};
    const std::uint64_t p1 = (w2 & kLow) * std::uint64_t{kPhiloxM1};
    const std::uint64_t n0 = ((p1 >> 32) ^ w1 ^ key0) & kLow;
    const std::uint64_t n2 = ((p0 >> 32) ^ w3 ^ key1) & kLow;
    w1 = p1 & kLow;
    w3 = p0 & kLow;
    w0 = n0;
    w2 = n2;
    key0 = (key0 + kPhiloxW0) & kLow;  // the bump after the last round is never used
    key1 = (key1 + kPhiloxW1) & kLow;
  }
  return {static_cast<std::uint32_t>(w0), static_cast<std::uint32_t>(w1),
          static_cast<std::uint32_t>(w2), static_cast<std::uint32_t>(w3)};
}

}  // namespace platoon
