#pragma once
//! The block file: what the cache keeps of samples [first, first + count) of one unit at one D0
//! (cache_layout.h), written by any runner, rank or shard and trusted again only after checks.
//!
//! One line of compact JSON (keys sorted):
//!   {"format": "platoon-block", "layout_version", "schema_version", "model_version",
//!    "unit_id", "unit" (the unit's identity JSON), "D0", "block", "first", "count",
//!    "tally" (io/tally_json.h, histograms included),
//!    "records": {"encoding": "varint-zigzag-base64", "data"} (record_codec.h),
//!    "provenance" (who computed it, when, how long: for people, not checked),
//!    "proposal" (only for a tuned cross-entropy proposal: the fingerprint of the one its samples
//!      were drawn from, proposal_store.h),
//!    "checksum": "fnv1a64:<16 hex digits>"}
//! The checksum is FNV-1a 64 of the compact text of the document without "checksum", so a
//! flipped digit or an edit anywhere (even a consistent one) is seen; it guards against damage,
//! not against someone who recomputes it. A block is trusted only if it parses, has this format
//! and these versions, its checksum matches, its tally is consistent and holds `count` samples,
//! and its records agree with the tally (counts, collisions, squares and the exact severity sum).

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "stats/sample_record.h"
#include "stats/tally.h"
#include "sweep/cache/cache_layout.h"

namespace platoon {

//! Most bytes a block file may have (checked before reading it): ample for a tally of the
//! largest platoons and 500 records, small against memory.
inline constexpr std::size_t kMaxBlockFileBytes = std::size_t{64} << 20;

struct Block {
  std::string unit_id;     //!< sweep/plan/job_id.h
  nlohmann::json unit;     //!< the unit's identity JSON (unit_identity_json)
  double D0_mps2 = 0;      //!< the leader's deceleration
  std::int64_t index = 0;  //!< b: samples from b kBlockSamples
  std::int64_t count = 0;  //!< samples held, 1..kBlockSamples (the first `count` of the block)
  Tally tally;             //!< of those samples
  std::vector<SampleRecord> records;                     //!< one per sample, in sample order
  nlohmann::json provenance = nlohmann::json::object();  //!< who computed it (not checked)
  //! The fingerprint of the tuned proposal that drew its samples (proposal_fingerprint); empty
  //! where the experiment draws from no tuned proposal (the proposal is then part of the unit).
  std::string proposal;

  std::int64_t first() const { return block_first(index); }
};

//! The block file's text (one line, ending in a newline), checksum included.
std::string block_to_text(const Block& b);

//! Reads a block file's text back; nullopt, with the reason in `why`, unless every check above
//! passes. `where` names the file in reasons that need it.
std::optional<Block> block_from_text(const std::string& text, const std::string& where,
                                     std::string* why);

//! "fnv1a64:<hex>" of a document's compact text (the "checksum" member, if any, left out).
std::string document_checksum(const nlohmann::json& doc);

}  // namespace platoon
