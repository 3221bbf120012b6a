#include "io/atomic_file.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <system_error>
#include <vector>

#include "io/json_fields.h"
#include "io/provenance.h"
#include "model/validation_error.h"

namespace platoon {

namespace fs = std::filesystem;

std::string parent_directory(const std::string& file_path) {
  const auto slash = file_path.rfind('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return file_path.substr(0, slash);
}

namespace {

constexpr const char* kTmpMark = ".tmp.";

//! This host's name as it goes into temporary names: dots and slashes replaced, so that the pid
//! after it can be found again.
const std::string& host_tag() {
  static const std::string tag = [] {
    std::string h = host_name();
    for (char& c : h)
      if (c == '.' || c == '/' || c == ' ') c = '_';
    return h;
  }();
  return tag;
}

std::string temporary_prefix(const std::string& name) {
  return fmt::format("{}{}{}.{}.", name, kTmpMark, host_tag(), ::getpid());
}

//! 16 hex digits from the kernel's random source: a temporary name no one can guess ahead.
std::string random_hex() {
  std::uint64_t x = 0;
  auto* p = reinterpret_cast<unsigned char*>(&x);
  std::size_t got = 0;
  while (got < sizeof x) {
    const ssize_t n = ::getrandom(p + got, sizeof x - got, 0);
    if (n < 0) {
      if (errno == EINTR) continue;
      // No getrandom (an old kernel): the clock and a counter, still never reused in a process.
      static std::atomic<std::uint64_t> counter{0};
      x ^= static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count()) *
               0x9e3779b97f4a7c15ULL +
           counter++;
      break;
    }
    got += static_cast<std::size_t>(n);
  }
  return fmt::format("{:016x}", x);
}

//! A new temporary file for `name` in `dir`, created exclusively and never through a link
//! (O_CREAT | O_EXCL | O_NOFOLLOW), opened for writing; -1 with errno on failure.
int open_temporary(const Folder& dir, const std::string& name, std::string& tmp_name) {
  for (int attempt = 0;; ++attempt) {
    tmp_name = temporary_prefix(name) + random_hex();
    const int fd = ::openat(dir.fd(), tmp_name.c_str(),
                            O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd >= 0 || errno != EEXIST || attempt >= 8) return fd;
  }
}

[[noreturn]] void fail(const std::string& what, const std::string& shown, int err,
                       const Folder* dir, const std::string& tmp, int fd) {
  if (fd >= 0) close(fd);
  if (dir && !tmp.empty()) ::unlinkat(dir->fd(), tmp.c_str(), 0);
  throw std::runtime_error(fmt::format("{}: {}: {}", shown, what, std::strerror(err)));
}

//! The name part of a path ("a/b.json" -> "b.json").
std::string base_name(const std::string& path) {
  const auto slash = path.rfind('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

//! The folder of a file's path as given, or std::runtime_error naming the file.
Folder folder_of(const std::string& path) {
  try {
    return Folder::open(parent_directory(path));
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(
        fmt::format("{}: cannot create a temporary file in its folder: {}", path, e.what()));
  }
}

}  // namespace

void write_file_atomically(const std::string& path, const std::string& content,
                           Durability durability) {
  write_file_atomically(folder_of(path), base_name(path), content, durability);
}

void write_file_atomically(const Folder& dir, const std::string& name, const std::string& content,
                           Durability durability) {
  const std::string shown = dir.shown(name);
  if (!is_plain_name(name))
    throw std::invalid_argument(fmt::format("{}: not a file name", text_excerpt(shown)));
  std::string tmp;
  const int fd = open_temporary(dir, name, tmp);
  if (fd < 0) fail("cannot create a temporary file in its folder", shown, errno, nullptr, "", -1);
  // Results are for sharing whatever the umask (umask is process-wide state: not touched).
  fchmod(fd, 0644);
  const char* p = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("cannot write", shown, errno, &dir, tmp, fd);
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  const bool flush = durability == Durability::flushed;
  if (flush && fsync(fd) != 0) fail("cannot flush to disk", shown, errno, &dir, tmp, fd);
  if (close(fd) != 0) fail("cannot close", shown, errno, &dir, tmp, -1);
  // renameat replaces whatever entry holds the name (a link included) and never follows it.
  if (::renameat(dir.fd(), tmp.c_str(), dir.fd(), name.c_str()) != 0)
    fail("cannot rename the temporary file into place", shown, errno, &dir, tmp, -1);
  if (flush) fsync(dir.fd());  // make the rename durable (best effort: some file systems refuse)
}

namespace {

//! The whole content of `source` (a regular file, read through its own path).
std::string read_source(const fs::path& source, const std::string& target) {
  const int fd = ::open(source.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  struct stat st {};
  if (fd < 0 || ::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    const int err = fd < 0 ? errno : EINVAL;
    if (fd >= 0) ::close(fd);
    throw std::runtime_error(
        fmt::format("cannot copy {} to {}: {}", source.string(), target, std::strerror(err)));
  }
  std::string out;
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      throw std::runtime_error(
          fmt::format("cannot copy {} to {}: {}", source.string(), target, std::strerror(err)));
    }
    if (n == 0) break;
    out.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return out;
}

}  // namespace

void publish_file_atomically(const fs::path& source, const fs::path& target) {
  std::error_code ec;
  if (fs::exists(target, ec) && fs::equivalent(source, target, ec)) return;
  publish_file_atomically(source, folder_of(target.string()), base_name(target.string()));
}

void publish_file_atomically(const fs::path& source, const Folder& dir, const std::string& name) {
  // A copy, never a hard link (issue 21): a link shares the bytes, so damage to one file (a shard
  // folder rewritten, a stray editor) would damage the published one too.
  struct stat a {};
  struct stat b {};
  if (::stat(source.c_str(), &a) == 0 && ::fstatat(dir.fd(), name.c_str(), &b, 0) == 0 &&
      a.st_dev == b.st_dev && a.st_ino == b.st_ino)
    return;  // the same file
  write_file_atomically(dir, name, read_source(source, dir.shown(name)), Durability::unflushed);
}

void ensure_writable_directory(const std::string& path) {
  const std::string shown = text_excerpt(path);
  struct stat st {};
  if (stat(path.c_str(), &st) != 0)
    throw ValidationError(fmt::format("output folder {} cannot be used: {} (create it first)",
                                      shown, std::strerror(errno)));
  if (!S_ISDIR(st.st_mode))
    throw ValidationError(fmt::format("output folder {} is not a folder", shown));
  std::string tmp;
  int fd = -1;
  try {
    const Folder dir = Folder::open(path);
    fd = open_temporary(dir, ".platoon-write-probe", tmp);
    if (fd >= 0) {
      close(fd);
      ::unlinkat(dir.fd(), tmp.c_str(), 0);
    }
  } catch (const std::runtime_error&) {
    fd = -1;
    errno = EACCES;
  }
  if (fd < 0)
    throw ValidationError(
        fmt::format("output folder {} is not writable: {}", shown, std::strerror(errno)));
}

void ensure_directory_can_be_made(const fs::path& path) {
  fs::path p = path.empty() ? fs::path(".") : path;
  for (;;) {
    struct stat st {};
    if (::stat(p.c_str(), &st) == 0) {
      if (!S_ISDIR(st.st_mode))
        throw ValidationError(fmt::format("output folder {} cannot be made: {} is not a folder",
                                          text_excerpt(path.string()), text_excerpt(p.string())));
      try {
        ensure_writable_directory(p.string());
      } catch (const ValidationError& e) {
        if (p == path) throw;
        throw ValidationError(fmt::format("output folder {} cannot be made: {}",
                                          text_excerpt(path.string()), e.what()));
      }
      return;
    }
    if (errno != ENOENT && errno != ENOTDIR)  // ENOTDIR: a file above it, found further up
      throw ValidationError(fmt::format("output folder {} cannot be used: {}: {}",
                                        text_excerpt(path.string()), text_excerpt(p.string()),
                                        std::strerror(errno)));
    const fs::path parent = p.has_relative_path() ? p.parent_path() : p;
    if (parent == p || parent.empty()) {
      p = ".";
      continue;
    }
    p = parent;
  }
}

bool is_temporary_name(const std::string& file_name) {
  return file_name.find(kTmpMark) != std::string::npos;
}

bool looks_like_own_text(const std::string& target, const std::string& head) {
  if (target.empty()) return false;
  if (head.find('\0') != std::string::npos) return false;
  if (head.empty()) return true;
  const auto c = static_cast<unsigned char>(head[0]);
  return c >= 0x20 && c < 0x7f;
}

namespace {

//! The entry `name` of `dir` when this tool could have written it: a regular file, not a link,
//! owned by this user, with one link; opened (O_NOFOLLOW) and checked to be that same file.
int open_own_entry(const Folder& dir, const std::string& name, struct stat& st) {
  if (::fstatat(dir.fd(), name.c_str(), &st, AT_SYMLINK_NOFOLLOW) != 0) return -1;
  if (!S_ISREG(st.st_mode) || st.st_nlink != 1 || st.st_uid != ::geteuid()) return -1;
  const int fd =
      ::openat(dir.fd(), name.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) return -1;
  struct stat now {};
  if (::fstat(fd, &now) != 0 || now.st_dev != st.st_dev || now.st_ino != st.st_ino) {
    ::close(fd);
    return -1;
  }
  return fd;
}

//! Up to `max` bytes of an open file from its start; false on a read error.
bool read_up_to(int fd, std::size_t max, std::string& out) {
  out.clear();
  char buf[1 << 16];
  while (out.size() < max) {
    const ssize_t n = ::read(fd, buf, std::min(sizeof buf, max - out.size()));
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    if (n == 0) break;
    out.append(buf, static_cast<std::size_t>(n));
  }
  return true;
}

}  // namespace

std::size_t remove_stale_temporaries(const Folder& dir, const TemporaryCheck& ours,
                                     std::chrono::seconds foreign_age) {
  std::size_t removed = 0;
  const std::string own = host_tag();
  const auto now = std::chrono::system_clock::now();
  for (const std::string& name : dir.entries()) {
    const auto mark = name.rfind(kTmpMark);
    if (mark == std::string::npos) continue;
    // "<host>.<pid>.<unique>" after the mark; older names had only "<unique>".
    const std::string tail = name.substr(mark + std::strlen(kTmpMark));
    const auto last = tail.rfind('.');
    const auto before = last == std::string::npos ? std::string::npos : tail.rfind('.', last - 1);
    bool stale = false;
    if (before != std::string::npos && last != std::string::npos) {
      const std::string host = tail.substr(0, before);
      const std::string pid_text = tail.substr(before + 1, last - before - 1);
      char* stop = nullptr;
      const long pid = std::strtol(pid_text.c_str(), &stop, 10);
      if (host == own && !pid_text.empty() && *stop == '\0' && pid > 0)
        stale = ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
    }
    struct stat st {};
    const int fd = open_own_entry(dir, name, st);
    if (fd < 0) continue;
    if (!stale) {
      const auto modified = std::chrono::system_clock::from_time_t(st.st_mtim.tv_sec);
      stale = now - modified > foreign_age;
    }
    std::string head;
    const bool read = stale && read_up_to(fd, 4096, head);
    ::close(fd);
    if (read && ours(name.substr(0, mark), head) && ::unlinkat(dir.fd(), name.c_str(), 0) == 0)
      ++removed;
  }
  return removed;
}

std::size_t remove_stale_temporaries(const fs::path& dir, std::chrono::seconds foreign_age) {
  try {
    return remove_stale_temporaries(Folder::open(dir), looks_like_own_text, foreign_age);
  } catch (const std::exception&) {
    return 0;
  }
}

bool remove_own_file(const Folder& dir, const std::string& name, std::size_t max_bytes,
                     const std::function<bool(const std::string& content)>& ours) {
  if (!is_plain_name(name)) return false;
  struct stat st {};
  const int fd = open_own_entry(dir, name, st);
  if (fd < 0) return false;
  std::string content;
  const bool read = static_cast<std::uintmax_t>(st.st_size) <= max_bytes &&
                    read_up_to(fd, max_bytes + 1, content) && content.size() <= max_bytes;
  ::close(fd);
  try {
    return read && ours(content) && ::unlinkat(dir.fd(), name.c_str(), 0) == 0;
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace platoon
