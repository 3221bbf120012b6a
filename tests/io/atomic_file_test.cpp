#include "io/atomic_file.h"

#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/provenance.h"
#include "model/validation_error.h"

using namespace platoon;
namespace fs = std::filesystem;

namespace {

fs::path temp_dir() {
  std::string t = (fs::temp_directory_path() / "platoon-atomic-XXXXXX").string();
  REQUIRE(mkdtemp(t.data()) != nullptr);
  return t;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST_CASE("atomic file: writes, replaces, leaves no temporary", "[io]") {
  const fs::path dir = temp_dir();
  const fs::path f = dir / "out.json";
  write_file_atomically(f.string(), "first\n");
  CHECK(slurp(f) == "first\n");
  write_file_atomically(f.string(), std::string(100000, 'x'));
  CHECK(slurp(f).size() == 100000);
  int entries = 0;
  for (auto it = fs::directory_iterator(dir); it != fs::directory_iterator(); ++it) ++entries;
  CHECK(entries == 1);
  fs::remove_all(dir);
}

TEST_CASE("atomic file: failures name the path", "[io]") {
  const fs::path dir = temp_dir();
  const std::string missing = (dir / "no" / "such" / "out.json").string();
  try {
    write_file_atomically(missing, "x");
    FAIL("wrote into a missing folder");
  } catch (const std::runtime_error& e) {
    CHECK_THAT(e.what(), Catch::Contains(missing));
  }
  CHECK_THROWS_AS(ensure_writable_directory((dir / "no").string()), ValidationError);
  CHECK_THROWS_WITH(ensure_writable_directory((dir / "no").string()),
                    Catch::Contains((dir / "no").string()));
  std::ofstream((dir / "file").string()) << "x";
  CHECK_THROWS_WITH(ensure_writable_directory((dir / "file").string()),
                    Catch::Contains("not a folder"));
  CHECK_NOTHROW(ensure_writable_directory(dir.string()));
  if (geteuid() != 0) {  // root may write anywhere
    fs::create_directory(dir / "ro");
    fs::permissions(dir / "ro", fs::perms::owner_read | fs::perms::owner_exec);
    CHECK_THROWS_WITH(ensure_writable_directory((dir / "ro").string()),
                      Catch::Contains("not writable"));
    CHECK_THROWS(write_file_atomically((dir / "ro" / "x.json").string(), "x"));
    fs::permissions(dir / "ro", fs::perms::owner_all);
  }
  CHECK_THROWS_WITH(write_file_atomically((dir / "file" / "x.json").string(), "x"),
                    Catch::Contains("file/x.json"));
  CHECK(parent_directory("a/b/c.json") == "a/b");
  CHECK(parent_directory("c.json") == ".");
  CHECK(parent_directory("/c.json") == "/");
  fs::remove_all(dir);
}

TEST_CASE("atomic file: a folder to be made is checked without making it", "[io]") {
  const fs::path dir = temp_dir();
  CHECK_NOTHROW(ensure_directory_can_be_made(dir / "a" / "b" / "c"));
  CHECK_FALSE(fs::exists(dir / "a"));
  std::ofstream((dir / "file").string()) << "x";
  CHECK_THROWS_WITH(ensure_directory_can_be_made(dir / "file" / "sub"),
                    Catch::Contains("is not a folder"));
  CHECK_THROWS_AS(ensure_directory_can_be_made(dir / "file"), ValidationError);
  if (geteuid() != 0) {
    fs::create_directory(dir / "ro");
    fs::permissions(dir / "ro", fs::perms::owner_read | fs::perms::owner_exec);
    CHECK_THROWS_WITH(ensure_directory_can_be_made(dir / "ro" / "x" / "y"),
                      Catch::Contains("not writable"));
    CHECK_FALSE(fs::exists(dir / "ro" / "x"));
    fs::permissions(dir / "ro", fs::perms::owner_all);
  }
  fs::remove_all(dir);
}

TEST_CASE("atomic file: temporaries name their writer, and only a gone writer's are removed", "[io]") {
  const fs::path dir = temp_dir();
  const fs::path target = dir / "0.json";
  write_file_atomically(target.string(), "block\n", Durability::unflushed);
  CHECK(slurp(target) == "block\n");
  // This process's own temporary (a write in progress) stays; a dead writer's goes; an old-style
  // name goes once it is old.
  std::string host = host_name();
  for (char& c : host)
    if (c == '.' || c == '/' || c == ' ') c = '_';
  const fs::path mine = dir / ("0.json.tmp." + host + "." + std::to_string(getpid()) + ".aaaaaa");
  const pid_t child = fork();
  if (child == 0) _exit(0);
  int status = 0;
  REQUIRE(waitpid(child, &status, 0) == child);
  const fs::path dead = dir / ("0.json.tmp." + host + "." + std::to_string(child) + ".bbbbbb");
  const fs::path old_style = dir / "1.json.tmp.cccccc";
  const fs::path other_host = dir / "2.json.tmp.elsewhere.1.dddddd";
  for (const auto& p : {mine, dead, old_style, other_host}) std::ofstream(p.string()) << "partial";
  CHECK(is_temporary_name(dead.filename().string()));
  CHECK_FALSE(is_temporary_name("0.json"));
  CHECK(remove_stale_temporaries(dir) == 1);
  CHECK(fs::exists(mine));
  CHECK_FALSE(fs::exists(dead));
  CHECK(fs::exists(old_style));  // young: its writer may be at work on another machine
  CHECK(fs::exists(other_host));
  fs::last_write_time(old_style, fs::file_time_type::clock::now() - std::chrono::hours(2));
  fs::last_write_time(other_host, fs::file_time_type::clock::now() - std::chrono::hours(2));
  CHECK(remove_stale_temporaries(dir) == 2);
  CHECK(fs::exists(mine));
  CHECK(fs::exists(target));
  fs::remove_all(dir);
}

TEST_CASE("atomic file: publishing copies a file into place, never a hard link", "[io]") {
  const fs::path dir = temp_dir();
  write_file_atomically((dir / "a").string(), "content");
  publish_file_atomically(dir / "a", dir / "b");
  CHECK(slurp(dir / "b") == "content");
  // Issue 21: a hard link shared the bytes, so damage to one file damaged both.
  CHECK_FALSE(fs::equivalent(dir / "a", dir / "b"));
  CHECK(fs::hard_link_count(dir / "b") == 1);
  write_file_atomically((dir / "a").string(), "changed");
  CHECK(slurp(dir / "b") == "content");
  publish_file_atomically(dir / "a", dir / "b");  // replaced by the new bytes
  CHECK(slurp(dir / "b") == "changed");
  publish_file_atomically(dir / "b", dir / "b");  // the same file: nothing to do
  CHECK_THROWS_WITH(publish_file_atomically(dir / "missing", dir / "c"),
                    Catch::Contains("missing"));
  int entries = 0;
  for (auto it = fs::directory_iterator(dir); it != fs::directory_iterator(); ++it) ++entries;
  CHECK(entries == 2);
  fs::remove_all(dir);
}
