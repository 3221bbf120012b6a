#pragma once
//! Per-sample records (stats/sample_record.h) in a few bytes each, for block files and MPI
//! messages. Per sample, in sample order: the unsigned LEB128 varint of N(j) (the collisions),
//! then, only when N(j) > 0, the varint of the zigzag-mapped severity in 2^-40 m/s units (a sample
//! without collisions has severity 0 by definition). A sample without a collision takes 1 byte, one
//! with a collision about 8 (a severity of a few m/s is ~2^42 units); the bytes travel as base64
//! (RFC 4648, with padding), 4 characters per 3 bytes.

#include <cstdint>
#include <string>
#include <vector>

#include "stats/sample_record.h"

namespace platoon {

//! The records as raw bytes (the varints above).
std::string pack_sample_records(const std::vector<SampleRecord>& records);
//! Reads `count` records back from raw bytes; throws std::invalid_argument when the bytes do not
//! hold exactly `count` well-formed records (truncated, trailing bytes, overlong varints, a
//! negative collision count, a severity given for a sample without collisions).
std::vector<SampleRecord> unpack_sample_records(const std::string& bytes, std::size_t count);

//! RFC 4648 base64 with padding.
std::string base64_encode(const std::string& bytes);
//! Throws std::invalid_argument on anything but canonical padded base64.
std::string base64_decode(const std::string& text);

//! base64_encode(pack_sample_records(records)).
std::string encode_sample_records(const std::vector<SampleRecord>& records);
//! unpack_sample_records(base64_decode(text), count).
std::vector<SampleRecord> decode_sample_records(const std::string& text, std::size_t count);

}  // namespace platoon
