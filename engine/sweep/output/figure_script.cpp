#include "sweep/output/figure_script.h"

#include <dlfcn.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <thread>

extern char** environ;

namespace platoon {

namespace fs = std::filesystem;

fs::path executable_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe.parent_path();
}

fs::path module_dir() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<const void*>(&module_dir), &info) == 0 || !info.dli_fname) return {};
  std::error_code ec;
  const fs::path object = fs::canonical(info.dli_fname, ec);
  if (ec) return {};
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec && object == fs::canonical(exe, ec)) return {};  // the binary itself
  return object.parent_path();
}

std::vector<fs::path> script_roots(const fs::path& start) {
  std::vector<fs::path> roots;
  if (const char* src = std::getenv("PLATOON_SOURCE_DIR"); src && *src) roots.emplace_back(src);
  if (const fs::path bin = executable_dir(); !bin.empty()) {
    roots.push_back(bin.parent_path() / "share" / "platoon");
    roots.push_back(bin / "share" / "platoon");
  }
  // The Python package (<prefix>/lib/python3.X/dist-packages/platoon/, build/python/platoon/):
  // the share/platoon/ of the nearest folder above it.
  if (fs::path dir = module_dir(); !dir.empty())
    for (int up = 0; up < 5 && !dir.empty() && dir != dir.parent_path(); ++up) {
      dir = dir.parent_path();
      roots.push_back(dir / "share" / "platoon");
    }
  std::error_code ec;
  fs::path dir = fs::absolute(start, ec);
  if (!ec && !start.empty()) {
    if (!fs::is_directory(dir, ec)) dir = dir.parent_path();
    for (int up = 0; up < 8 && !dir.empty(); ++up) {
      roots.push_back(dir);
      if (dir == dir.parent_path()) break;
      dir = dir.parent_path();
    }
  }
  roots.push_back(fs::current_path(ec));
  return roots;
}

std::optional<fs::path> find_source_file(const fs::path& start, const fs::path& relative) {
  std::error_code ec;
  for (const fs::path& root : script_roots(start))
    if (!root.empty() && fs::is_regular_file(root / relative, ec))
      return fs::absolute(root / relative, ec);
  return std::nullopt;
}

namespace {

int status_code(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 1;
}

}  // namespace

int run_program(const std::vector<std::string>& args, const std::atomic<bool>* cancel) {
  if (args.empty()) return 127;
  std::vector<std::string> copy = args;
  std::vector<char*> argv;
  for (auto& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  // The child leads a process group of its own, so that stopping it stops what it started too
  // (the figure script's pool of workers); the command forwards a signal itself (cancel).
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, argv[0], nullptr, &attr, argv.data(), environ);
  posix_spawnattr_destroy(&attr);
  if (spawned != 0) return 127;
  using Clock = std::chrono::steady_clock;
  std::optional<Clock::time_point> terminated;
  for (;;) {
    int status = 0;
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid) {
      if (terminated) ::kill(-pid, SIGKILL);  // whatever of its group is left
      return terminated ? kProgramCancelled : status_code(status);
    }
    if (r < 0 && errno != EINTR) return 127;
    if (cancel && cancel->load()) {
      if (!terminated) {
        ::kill(-pid, SIGTERM);
        terminated = Clock::now();
      } else if (Clock::now() - *terminated > std::chrono::seconds(1)) {
        ::kill(-pid, SIGKILL);
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

}  // namespace platoon
