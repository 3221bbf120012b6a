#pragma once
//! Reading files that a cache or a shard folder holds, where anything may have been put: only
//! regular files are read (never a FIFO, a device or a folder, whatever a link points to), never
//! more than a size bound, and opening never blocks.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>

namespace platoon {

//! The content of `path` when it is a regular file (after links) of at most `max_bytes`; nullopt
//! otherwise, with the reason in `why` ("missing" when it does not exist, so callers can tell an
//! absent file from a bad one).
std::optional<std::string> read_regular_file(const std::filesystem::path& path,
                                             std::size_t max_bytes, std::string* why);

}  // namespace platoon
