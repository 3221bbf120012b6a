#include "io/atomic_file.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "model/validation_error.h"

namespace platoon {

std::string parent_directory(const std::string& file_path) {
  const auto slash = file_path.rfind('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return file_path.substr(0, slash);
}

namespace {

//! A unique temporary file beside `path` (mkstemp), opened for writing.
int open_temporary(const std::string& path, std::string& tmp_path) {
  std::string name = path + ".tmp.XXXXXX";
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

}  // namespace

void write_file_atomically(const std::string& path, const std::string& content) {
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
  if (fsync(fd) != 0) fail("cannot flush to disk", path, errno, tmp, fd);
  if (close(fd) != 0) fail("cannot close", path, errno, tmp, -1);
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    fail("cannot rename the temporary file into place", path, errno, tmp, -1);
  // Make the rename itself durable: fsync the folder (best effort; some file systems refuse).
  const int dfd = open(parent_directory(path).c_str(), O_RDONLY | O_DIRECTORY);
  if (dfd >= 0) {
    fsync(dfd);
    close(dfd);
  }
}

void ensure_writable_directory(const std::string& path) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0)
    throw ValidationError(fmt::format("output folder {} cannot be used: {} (create it first)", path,
                                      std::strerror(errno)));
  if (!S_ISDIR(st.st_mode))
    throw ValidationError(fmt::format("output folder {} is not a folder", path));
  std::string probe_path = (path == "/" ? std::string() : path) + "/.platoon-write-probe";
  std::string tmp;
  const int fd = open_temporary(probe_path, tmp);
  if (fd < 0)
    throw ValidationError(
        fmt::format("output folder {} is not writable: {}", path, std::strerror(errno)));
  close(fd);
  unlink(tmp.c_str());
}

}  // namespace platoon
