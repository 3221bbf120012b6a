#pragma once
//! A folder held open by its descriptor, so that files are made in the folder that was checked,
//! never through a link (issue 36). A results folder is the user's, and may itself be a link;
//! below it nothing is followed: Folder::beneath opens each component under the anchor with
//! O_NOFOLLOW | O_DIRECTORY, so a link planted at <sweep>/jobs, at .cache or at a unit's folder
//! is refused instead of leading the writes elsewhere, whenever it was planted. Writers then work
//! relative to the descriptor (openat, renameat, unlinkat: io/atomic_file.h).

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace platoon {

class Folder {
 public:
  //! `dir` as given: links in its path are followed (the caller's own path, e.g. run --out's or
  //! the results folder itself). Throws std::runtime_error naming it when it cannot be opened as
  //! a folder.
  static Folder open(const std::filesystem::path& dir);

  //! `dir`, which must be `anchor` or lie below it (lexically: anchor / relative, without ".."),
  //! opened from `anchor` one component at a time without following a link: a component that is
  //! a link, or not a folder, throws ValidationError naming it ("... is a link: results are never
  //! written through a link ..."; exit status 2). With `create`, missing components are made
  //! (mode 0777 less the umask); without it a missing one throws std::runtime_error (ENOENT:
  //! exists_beneath tells). Other system errors throw std::runtime_error.
  static Folder beneath(const std::filesystem::path& anchor, const std::filesystem::path& dir,
                        bool create);

  Folder(Folder&& other) noexcept;
  Folder& operator=(Folder&& other) noexcept;
  Folder(const Folder&) = delete;
  Folder& operator=(const Folder&) = delete;
  ~Folder();

  int fd() const { return fd_; }                               //!< O_DIRECTORY descriptor
  const std::filesystem::path& path() const { return path_; }  //!< for messages
  //! path() / name, for messages.
  std::string shown(const std::string& name) const { return (path_ / name).string(); }
  //! The names of the folder's entries ("." and ".." left out), read through the descriptor.
  std::vector<std::string> entries() const;

 private:
  Folder(int fd, std::filesystem::path path) : fd_(fd), path_(std::move(path)) {}
  int fd_ = -1;
  std::filesystem::path path_;
};

//! Folder::beneath(anchor, dir, false), or nullopt when a component of `dir` does not exist (a
//! link or a file in the way still throws, as there).
std::optional<Folder> existing_beneath(const std::filesystem::path& anchor,
                                       const std::filesystem::path& dir);

//! Whether `name` is one plain entry name (not empty, ".", ".." and without '/').
bool is_plain_name(const std::string& name);

}  // namespace platoon
