#pragma once
//! Result files that are never half-written: written to a temporary name in the same folder,
//! flushed to disk, then renamed over the target (atomic on POSIX file systems).

#include <string>

namespace platoon {

//! Writes `content` to `path` atomically; on any failure (disk full, folder not writable) removes
//! the temporary file and throws std::runtime_error naming the path and the system's reason.
void write_file_atomically(const std::string& path, const std::string& content);

//! Checks, before any work starts, that files can be created in the folder: it must exist, be a
//! folder and accept a new file (a probe is created and removed). Throws ValidationError naming it.
void ensure_writable_directory(const std::string& path);

//! The folder a file path lies in ("." for a bare name).
std::string parent_directory(const std::string& file_path);

}  // namespace platoon
