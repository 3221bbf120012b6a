#pragma once
//! Running the real `platoon` binary from a test: through a shell, with its output captured.

#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace platoon::test {

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

//! Runs `platoon <args>` in a shell from folder `dir`; returns the exit status, fills out/err.
inline int run_platoon(const std::filesystem::path& dir, const std::string& args, std::string& out,
                       std::string& err) {
  const auto o = dir / "stdout.txt", e = dir / "stderr.txt";
  const std::string cmd = "cd '" + dir.string() + "' && '" + std::string(PLATOON_BINARY) + "' " +
                          args + " >'" + o.string() + "' 2>'" + e.string() + "'";
  const int status = std::system(cmd.c_str());
  out = slurp(o);
  err = slurp(e);
  std::filesystem::remove(o);
  std::filesystem::remove(e);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

//! Whether process `pid` has a SIGINT handler installed (SigCgt in /proc/<pid>/status): after
//! its exec, so a signal sent then reaches the binary's own handler (the forked child first has
//! the test's, Catch2 catches SIGINT).
inline bool catches_sigint(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("SigCgt:", 0) == 0)
      return (std::stoull(line.substr(7), nullptr, 16) & (1ull << (SIGINT - 1))) != 0;
  return false;
}

}  // namespace platoon::test
