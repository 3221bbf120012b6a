#include "io/atomic_file.h"

#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>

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
