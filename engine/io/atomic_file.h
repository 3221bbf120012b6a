#pragma once
//! Result files that are never half-written: written to a temporary name in the same folder,
//! flushed to disk (unless Durability::unflushed), then renamed over the target (atomic on POSIX
//! file systems).
//!
//! Temporary names say who wrote them: "<target>.tmp.<host>.<pid>.<unique>", so a later run can
//! remove the ones a killed writer left (remove_stale_temporaries) without touching those of a
//! writer still at work, on this machine or another one sharing the folder.

#include <chrono>
#include <filesystem>
#include <string>

namespace platoon {

//! Whether a write waits for the disk: `flushed` (fsync of the file and of its folder) makes it
//! survive a power cut; `unflushed` only guarantees that no reader ever sees a half-written file
//! while the machine stays up (a killed process loses nothing written), for files that are
//! checked when read back or rebuilt by the next run (cache blocks, job files), where an fsync
//! (tens of milliseconds on some disks) would cost more than computing them.
enum class Durability { flushed, unflushed };

//! Writes `content` to `path` atomically; on any failure (disk full, folder not writable) removes
//! the temporary file and throws std::runtime_error naming the path and the system's reason.
void write_file_atomically(const std::string& path, const std::string& content,
                           Durability durability = Durability::flushed);

//! Makes `target` a copy of `source` (never a hard link: the two stay independent), replacing it
//! atomically; throws std::runtime_error naming both on failure.
void publish_file_atomically(const std::filesystem::path& source,
                             const std::filesystem::path& target);

//! Checks, before any work starts, that files can be created in the folder: it must exist, be a
//! folder and accept a new file (a probe is created and removed). Throws ValidationError naming it.
void ensure_writable_directory(const std::string& path);

//! The same check for a folder that may not exist yet, without creating anything: the folder
//! itself when it exists, else its nearest existing ancestor, which must be a writable folder.
void ensure_directory_can_be_made(const std::filesystem::path& path);

//! The folder a file path lies in ("." for a bare name).
std::string parent_directory(const std::string& file_path);

//! Whether a file name is one of write_file_atomically's (or publish's) temporary names.
bool is_temporary_name(const std::string& file_name);

//! Removes the temporary files in `dir` (not below it) whose writer is gone: written on this host
//! by a process that no longer exists, or (another host's, or of an older naming) last modified
//! more than `foreign_age` ago. Returns how many were removed; never throws.
std::size_t remove_stale_temporaries(const std::filesystem::path& dir,
                                     std::chrono::seconds foreign_age = std::chrono::hours(1));

}  // namespace platoon
