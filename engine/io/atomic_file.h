#pragma once
//! Result files that are never half-written: written to a temporary name in the same folder,
//! flushed to disk (unless Durability::unflushed), then renamed over the target (atomic on POSIX
//! file systems).
//!
//! Temporary names say who wrote them: "<target>.tmp.<host>.<pid>.<16 random hex digits>", so a
//! later run can remove the ones a killed writer left (remove_stale_temporaries) without touching
//! those of a writer still at work, on this machine or another one sharing the folder. The random
//! part comes from the kernel (getrandom), so a name cannot be guessed ahead, and the file is
//! created exclusively (O_CREAT | O_EXCL | O_NOFOLLOW) in the destination's own folder, then
//! renamed: a link planted at a temporary name or at the target is never written through (the
//! rename replaces a link at the target; it never follows it). Writers into a results folder open
//! that folder beneath the results folder (io/folder.h), so no link below it is followed either.

#include <chrono>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>

#include "io/folder.h"

namespace platoon {

//! Whether a write waits for the disk: `flushed` (fsync of the file and of its folder) makes it
//! survive a power cut; `unflushed` only guarantees that no reader ever sees a half-written file
//! while the machine stays up (a killed process loses nothing written), for files that are
//! checked when read back or rebuilt by the next run (cache blocks, job files), where an fsync
//! (tens of milliseconds on some disks) would cost more than computing them.
enum class Durability { flushed, unflushed };

//! Writes `content` to `path` atomically; on any failure (disk full, folder not writable) removes
//! the temporary file and throws std::runtime_error naming the path and the system's reason. The
//! folder of `path` is opened as given (Folder::open); a results folder's files go through the
//! overload below, with the folder opened beneath the results folder.
void write_file_atomically(const std::string& path, const std::string& content,
                           Durability durability = Durability::flushed);

//! Writes `content` to the entry `name` (a plain name) of `dir` atomically, as above.
void write_file_atomically(const Folder& dir, const std::string& name, const std::string& content,
                           Durability durability = Durability::flushed);

//! Makes `target` a copy of `source` (never a hard link: the two stay independent), replacing it
//! atomically; throws std::runtime_error naming both on failure.
void publish_file_atomically(const std::filesystem::path& source,
                             const std::filesystem::path& target);
//! The same into the entry `name` of `dir`. Unflushed (a cache block's copy, checked when read).
void publish_file_atomically(const std::filesystem::path& source, const Folder& dir,
                             const std::string& name);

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

//! Whether a temporary file could be one of this tool's: `target` is the name it was to become
//! (the part before ".tmp."), `head` its first bytes (at most 4096).
using TemporaryCheck = std::function<bool(const std::string& target, const std::string& head)>;

//! The check for a folder of text files (every file this tool writes is text: JSON, CSV,
//! Markdown): a target name, and a head that is empty (killed before writing) or starts as text
//! does (a printable character) and holds no NUL byte.
bool looks_like_own_text(const std::string& target, const std::string& head);

//! Removes the temporary files in `dir` (not below it) whose writer is gone: written on this host
//! by a process that no longer exists, or (another host's, or of an older naming) last modified
//! more than `foreign_age` ago. Only what this tool could have written goes (issue 36): a name of
//! the temporary form, a regular file (never a link, a folder or a FIFO), owned by this user,
//! with no other hard link, whose content passes `ours`. Returns how many were removed; never
//! throws.
std::size_t remove_stale_temporaries(const Folder& dir, const TemporaryCheck& ours,
                                     std::chrono::seconds foreign_age = std::chrono::hours(1));
//! The same for the folder `dir` as given (Folder::open), text files (looks_like_own_text); 0 when
//! it cannot be opened.
std::size_t remove_stale_temporaries(const std::filesystem::path& dir,
                                     std::chrono::seconds foreign_age = std::chrono::hours(1));

//! Removes the entry `name` of `dir` only if this tool wrote it (issue 36): a regular file (not a
//! link: a link is left, whatever it points to), owned by this user, with no other hard link, of
//! at most `max_bytes`, whose whole content passes `ours` (a format marker and the name it must
//! carry, say). Returns whether it was removed; never throws.
bool remove_own_file(const Folder& dir, const std::string& name, std::size_t max_bytes,
                     const std::function<bool(const std::string& content)>& ours);

}  // namespace platoon
