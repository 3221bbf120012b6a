#pragma once
//! Helpers of the sweep tests: temporary folders, files, and the real `platoon` binary spawned
//! without a shell (posix_spawn), its stderr sent to a file.

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "support/temp_dir.h"

extern char** environ;

namespace sweep_test {

namespace fs = std::filesystem;

//! A fresh folder under the system's temporary folder, removed at the end of the scope.
class TempDir {
 public:
  explicit TempDir(const std::string& tag) : dir_("sweep-test-" + tag) {}
  const fs::path& path() const { return dir_.path; }

 private:
  platoon::test::TempDir dir_;
};

inline std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void write_file(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

//! Starts PLATOON_BINARY with the arguments; stderr (and stdout) go to `log`, standard input
//! comes from `input` when given.
inline pid_t spawn_platoon(const std::vector<std::string>& args, const fs::path& log,
                           const fs::path& input = {}) {
  std::vector<std::string> all = {PLATOON_BINARY};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (!input.empty()) posix_spawn_file_actions_addopen(&actions, 0, input.c_str(), O_RDONLY, 0);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, all[0].c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -1;
}

//! Waits for a child: its exit status, or 128 + the signal that ended it.
inline int wait_for(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

//! Runs the binary to the end; its exit status.
inline int run_platoon(const std::vector<std::string>& args, const fs::path& log,
                       const fs::path& input = {}) {
  const pid_t pid = spawn_platoon(args, log, input);
  return pid < 0 ? -1 : wait_for(pid);
}

//! Block files (<b>.json) anywhere under a results folder's cache.
inline std::vector<fs::path> block_files(const fs::path& results) {
  std::vector<fs::path> out;
  std::error_code ec;
  const fs::path root = results / ".cache" / "blocks";
  if (!fs::is_directory(root, ec)) return out;
  for (fs::recursive_directory_iterator it(root, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (it->is_regular_file(ec) && name.size() > 5 && name.substr(name.size() - 5) == ".json" &&
        name.find(".tmp.") == std::string::npos)
      out.push_back(it->path());
  }
  return out;
}

//! Job result files (<id>.json, not the temporary names) in a jobs folder.
inline std::vector<fs::path> job_files(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.size() == 21 && name.substr(16) == ".json" && name[0] != '.') out.push_back(e.path());
  }
  return out;
}

}  // namespace sweep_test
