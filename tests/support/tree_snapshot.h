#pragma once
//! Everything below a folder, as a set of lines (a file with its content, a link with its target,
//! a folder by its name): what a test compares before and after a run to show that nothing there
//! was written, changed or removed.

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

namespace platoon::test {

inline std::set<std::string> tree_snapshot(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  std::set<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string rel = fs::relative(e.path(), dir).string();
    if (e.is_symlink()) {
      out.insert(rel + " -> " + fs::read_symlink(e.path()).string());
    } else if (e.is_regular_file()) {
      std::ifstream in(e.path(), std::ios::binary);
      std::stringstream ss;
      ss << in.rdbuf();
      out.insert(rel + ": " + ss.str());
    } else {
      out.insert(rel + "/");
    }
  }
  return out;
}

}  // namespace platoon::test
