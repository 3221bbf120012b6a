#include "io/atomic_file.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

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

std::string temporary_prefix(const std::string& path) {
  return fmt::format("{}{}{}.{}.", path, kTmpMark, host_tag(), ::getpid());
}

//! A unique temporary file beside `path` (mkstemp), opened for writing.
int open_temporary(const std::string& path, std::string& tmp_path) {
  std::string name = temporary_prefix(path) + "XXXXXX";
  std::vector<char> buf(name.begin(), name.end());
  buf.push_back('\0');
  const int fd = mkstemp(buf.data());
  tmp_path.assign(buf.data());
  return fd;
}

[[noreturn]] void fail(const std::string& what, const std::string& path, int err,
                       const std::string& tmp, int fd) {
  if (fd >= 0) close(fd);
  if (!tmp.empty()) unlink(tmp.c_str());
  throw std::runtime_error(fmt::format("{}: {}: {}", path, what, std::strerror(err)));
}

void fsync_directory(const std::string& dir) {
  // Make a rename durable: fsync the folder (best effort; some file systems refuse).
  const int dfd = open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (dfd >= 0) {
    fsync(dfd);
    close(dfd);
  }
}

}  // namespace

void write_file_atomically(const std::string& path, const std::string& content,
                           Durability durability) {
  std::string tmp;
  const int fd = open_temporary(path, tmp);
  if (fd < 0) fail("cannot create a temporary file in its folder", path, errno, "", -1);
  // mkstemp makes the file 0600; results are for sharing (umask is process-wide state: not
  // touched).
  fchmod(fd, 0644);
  const char* p = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("cannot write", path, errno, tmp, fd);
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  const bool flush = durability == Durability::flushed;
  if (flush && fsync(fd) != 0) fail("cannot flush to disk", path, errno, tmp, fd);
  if (close(fd) != 0) fail("cannot close", path, errno, tmp, -1);
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    fail("cannot rename the temporary file into place", path, errno, tmp, -1);
  if (flush) fsync_directory(parent_directory(path));
}

void publish_file_atomically(const fs::path& source, const fs::path& target) {
  std::error_code ec;
  if (fs::exists(target, ec) && fs::equivalent(source, target, ec)) return;
  static std::atomic<unsigned> counter{0};
  const fs::path tmp = temporary_prefix(target.string()) + fmt::format("L{}", counter++);
  fs::remove(tmp, ec);
  // A copy, never a hard link (issue 21): a link shares the bytes, so damage to one file (a shard
  // folder rewritten, a stray editor) would damage the published one too.
  fs::copy_file(source, tmp, fs::copy_options::overwrite_existing, ec);
  if (ec) {
    std::error_code ignore;
    fs::remove(tmp, ignore);
    throw std::runtime_error(
        fmt::format("cannot copy {} to {}: {}", source.string(), tmp.string(), ec.message()));
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    std::error_code ignore;
    fs::remove(tmp, ignore);
    throw std::runtime_error(
        fmt::format("cannot rename {} to {}: {}", tmp.string(), target.string(), ec.message()));
  }
}

void ensure_writable_directory(const std::string& path) {
  const std::string shown = text_excerpt(path);
  struct stat st {};
  if (stat(path.c_str(), &st) != 0)
    throw ValidationError(fmt::format("output folder {} cannot be used: {} (create it first)",
                                      shown, std::strerror(errno)));
  if (!S_ISDIR(st.st_mode))
    throw ValidationError(fmt::format("output folder {} is not a folder", shown));
  std::string probe_path = (path == "/" ? std::string() : path) + "/.platoon-write-probe";
  std::string tmp;
  const int fd = open_temporary(probe_path, tmp);
  if (fd < 0)
    throw ValidationError(
        fmt::format("output folder {} is not writable: {}", shown, std::strerror(errno)));
  close(fd);
  unlink(tmp.c_str());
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

std::size_t remove_stale_temporaries(const fs::path& dir, std::chrono::seconds foreign_age) {
  std::size_t removed = 0;
  std::error_code ec;
  fs::directory_iterator it(dir, ec), end;
  if (ec) return 0;
  const std::string own = host_tag();
  const auto now = fs::file_time_type::clock::now();
  for (; it != end; it.increment(ec)) {
    if (ec) break;
    const std::string name = it->path().filename().string();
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
    if (!stale) {
      std::error_code tec;
      const auto t = fs::last_write_time(it->path(), tec);
      stale = !tec && now - t > foreign_age;
    }
    std::error_code rec;
    if (stale && it->is_regular_file(rec) && fs::remove(it->path(), rec)) ++removed;
  }
  return removed;
}

}  // namespace platoon
