#pragma once
//! Stable job ids: a 64-bit FNV-1a hash of everything that changes a job's numbers, written as
//! 16 hex digits. The job file also echoes the full experiment, so a (most unlikely) collision is
//! caught when a cached file is read back, never taken as a result.

#include <cstdint>
#include <string>
#include <string_view>

#include "model/scenario.h"

namespace platoon {

//! FNV-1a, 64 bits (offset basis 0xcbf29ce484222325, prime 0x100000001b3).
std::uint64_t fnv1a_64(std::string_view bytes);

//! 16 lower-case hex digits, most significant first.
std::string hex64(std::uint64_t x);

//! The text a job id hashes: schema and model versions, then the canonical experiment JSON.
std::string job_identity_text(const Experiment& e);

//! hex64(fnv1a_64(job_identity_text(e))): the job's cache key and file name.
std::string job_id(const Experiment& e);

}  // namespace platoon
