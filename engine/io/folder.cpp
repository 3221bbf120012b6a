#include "io/folder.h"

#include <dirent.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <system_error>

#include "io/json_fields.h"
#include "model/validation_error.h"

namespace platoon {

namespace fs = std::filesystem;

namespace {

constexpr int kDirFlags = O_RDONLY | O_DIRECTORY | O_CLOEXEC;

[[noreturn]] void refuse(const fs::path& p, const std::string& why) {
  throw std::runtime_error(fmt::format("{}: {}", text_excerpt(p.string()), why));
}

//! A missing component of a walk without `create`: told apart by existing_beneath.
struct MissingComponent : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace

bool is_plain_name(const std::string& name) {
  return !name.empty() && name != "." && name != ".." && name.find('/') == std::string::npos &&
         name.find('\0') == std::string::npos;
}

Folder Folder::open(const fs::path& dir) {
  const fs::path p = dir.empty() ? fs::path(".") : dir;
  const int fd = ::open(p.c_str(), kDirFlags);
  if (fd < 0) refuse(p, fmt::format("cannot be opened as a folder: {}", std::strerror(errno)));
  return Folder(fd, p);
}

Folder Folder::beneath(const fs::path& anchor, const fs::path& dir, bool create) {
  const fs::path a = (anchor.empty() ? fs::path(".") : anchor).lexically_normal();
  const fs::path d = (dir.empty() ? fs::path(".") : dir).lexically_normal();
  const fs::path rel = d.lexically_relative(a);
  if (rel.empty() || *rel.begin() == "..")
    throw std::invalid_argument(
        fmt::format("{} does not lie in {}", text_excerpt(d.string()), text_excerpt(a.string())));
  if (create) {
    // The anchor is the caller's own path (a results folder given by the user, links and all):
    // made as given when missing.
    std::error_code ec;
    fs::create_directories(a, ec);
  }
  if (!create && ::access(a.c_str(), F_OK) != 0 && errno == ENOENT)
    throw MissingComponent(fmt::format("{}: does not exist", text_excerpt(a.string())));
  Folder at = open(a);
  fs::path shown = a, below;
  // In messages: the anchor (the user's path) cut to an excerpt, the part below it whole (the
  // tool's own names, a few components).
  const auto named = [&] {
    return a.string().size() <= kExcerptChars ? shown.string()
                                              : text_excerpt(a.string()) + "/" + below.string();
  };
  for (const fs::path& part : rel) {
    const std::string name = part.string();
    if (name == "." || name.empty()) continue;
    shown /= part;
    below /= part;
    int fd = ::openat(at.fd_, name.c_str(), kDirFlags | O_NOFOLLOW);
    if (fd < 0 && errno == ENOENT && create) {
      if (::mkdirat(at.fd_, name.c_str(), 0777) != 0 && errno != EEXIST)
        throw std::runtime_error(
            fmt::format("{}: cannot create the folder: {}", named(), std::strerror(errno)));
      fd = ::openat(at.fd_, name.c_str(), kDirFlags | O_NOFOLLOW);
    }
    if (fd < 0) {
      const int err = errno;
      struct stat st {};
      if (::fstatat(at.fd_, name.c_str(), &st, AT_SYMLINK_NOFOLLOW) == 0) {
        if (S_ISLNK(st.st_mode))
          throw ValidationError(
              fmt::format("{}: is a link: results are never written through a link (it could lead "
                          "anywhere); remove it, or give its target as the results folder",
                          named()));
        if (!S_ISDIR(st.st_mode))
          throw ValidationError(
              fmt::format("{}: is not a folder, where a folder belongs", named()));
      }
      if (err == ENOENT) throw MissingComponent(fmt::format("{}: does not exist", named()));
      throw std::runtime_error(
          fmt::format("{}: cannot be opened as a folder: {}", named(), std::strerror(err)));
    }
    at = Folder(fd, shown);
  }
  at.path_ = d;
  return at;
}

std::optional<Folder> existing_beneath(const fs::path& anchor, const fs::path& dir) {
  try {
    return Folder::beneath(anchor, dir, false);
  } catch (const MissingComponent&) {
    return std::nullopt;
  }
}

std::vector<std::string> Folder::entries() const {
  std::vector<std::string> out;
  const int fd = ::dup(fd_);
  if (fd < 0) return out;
  DIR* d = ::fdopendir(fd);
  if (!d) {
    ::close(fd);
    return out;
  }
  ::rewinddir(d);
  while (const dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name != "." && name != "..") out.push_back(name);
  }
  ::closedir(d);
  return out;
}

Folder::Folder(Folder&& other) noexcept : fd_(other.fd_), path_(std::move(other.path_)) {
  other.fd_ = -1;
}

Folder& Folder::operator=(Folder&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = other.fd_;
    path_ = std::move(other.path_);
    other.fd_ = -1;
  }
  return *this;
}

Folder::~Folder() {
  if (fd_ >= 0) ::close(fd_);
}

}  // namespace platoon
