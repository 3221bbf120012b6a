#pragma once
//! The layout of the block cache (docs/SWEEPS.md, "The cache"): what a cache unit is, how its
//! samples are cut into blocks, and the version that names both. Changing anything here (the
//! block size, the block file's format, what the unit id hashes) means bumping
//! kCacheLayoutVersion, which gives every unit a new id: old blocks are then never misread.
//!
//! A unit is an experiment without its sample count and D0 list (io/experiment_json.h,
//! unit_identity_json). Its samples at one D0 are cut into fixed blocks: block b holds samples
//! [b kBlockSamples, (b + 1) kBlockSamples). Samples are keyed by their index (core/rng.h) and
//! tallies are exact (stats/tally.h), so the blocks of any n are the blocks of every other n:
//! raising n computes only the blocks (or the end of the last block) that are missing, and adding a
//! D0 computes only that D0.

#include <algorithm>
#include <cstdint>

namespace platoon {

//! Version of the cache layout: block size, block file format and unit id text.
inline constexpr int kCacheLayoutVersion = 1;

//! Samples per block. About 0.03 s of one core for the paper's 10-vehicle, 50 s jobs at one D0:
//! small enough to spread a job over many cores or ranks and to lose little on an interrupt,
//! large enough that a block file (a few KB) costs nothing against its computing.
inline constexpr std::int64_t kBlockSamples = 500;

//! Number of blocks that hold samples [0, n): ceil(n / kBlockSamples).
inline constexpr std::int64_t blocks_for(std::int64_t n) {
  return n <= 0 ? 0 : (n + kBlockSamples - 1) / kBlockSamples;
}

//! First sample of block b.
inline constexpr std::int64_t block_first(std::int64_t b) {
  return b * kBlockSamples;
}

//! Samples of block b that lie in [0, n): kBlockSamples, less for the last block, 0 past it.
inline constexpr std::int64_t block_count_within(std::int64_t b, std::int64_t n) {
  return std::clamp<std::int64_t>(n - block_first(b), 0, kBlockSamples);
}

}  // namespace platoon
