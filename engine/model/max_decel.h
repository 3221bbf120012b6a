#pragma once
//! Follower l's maximum deceleration in sample i: D(i, l), a pure function of (seed, i, l).

#include <cstdint>

#include "core/pmf.h"
#include "core/rng.h"

namespace platoon {

inline double max_decel(const Pmf& pmf, std::uint64_t seed, std::uint64_t sample, int vehicle) {
  return pmf.sample(uniform01(seed, sample, static_cast<std::uint32_t>(vehicle), Stream::max_decel));
}

}  // namespace platoon
