#include "sweep/cache/regular_file.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace platoon {

namespace {

std::string kind_of(mode_t m) {
  if (S_ISREG(m)) return "a regular file";
  if (S_ISDIR(m)) return "a folder";
  if (S_ISFIFO(m)) return "a FIFO";
  if (S_ISCHR(m)) return "a character device";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISSOCK(m)) return "a socket";
  return "not a regular file";
}

}  // namespace

std::optional<std::string> read_regular_file(const std::filesystem::path& path,
                                             std::size_t max_bytes, std::string* why) {
  const auto fail = [&](std::string reason) -> std::optional<std::string> {
    if (why) *why = std::move(reason);
    return std::nullopt;
  };
  // O_NONBLOCK: opening a FIFO without a writer would otherwise wait forever. The type is checked
  // on the open descriptor, so a file swapped in between cannot slip through.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) {
    if (errno == ENOENT) return fail("missing");
    return fail(fmt::format("cannot be opened: {}", std::strerror(errno)));
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int err = errno;
    ::close(fd);
    return fail(fmt::format("cannot be examined: {}", std::strerror(err)));
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    return fail(fmt::format("is {}, not a regular file", kind_of(st.st_mode)));
  }
  if (static_cast<std::uintmax_t>(st.st_size) > max_bytes) {
    ::close(fd);
    return fail(fmt::format("is {} bytes, more than the {} a file of this kind may have",
                            static_cast<std::uintmax_t>(st.st_size), max_bytes));
  }
  std::string out(static_cast<std::size_t>(st.st_size), '\0');
  std::size_t got = 0;
  // Read one byte past the size seen, to notice a file that grew meanwhile.
  char extra = 0;
  for (;;) {
    char* dst = got < out.size() ? out.data() + got : &extra;
    const std::size_t want = got < out.size() ? out.size() - got : 1;
    const ssize_t n = ::read(fd, dst, want);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      return fail(fmt::format("cannot be read: {}", std::strerror(err)));
    }
    if (n == 0) break;
    if (got >= out.size()) {
      ::close(fd);
      return fail("changed size while it was read");
    }
    got += static_cast<std::size_t>(n);
  }
  ::close(fd);
  if (got != out.size()) return fail("changed size while it was read");
  return out;
}

}  // namespace platoon
