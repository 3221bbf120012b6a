// Results folders that cannot be turned against the user (issue 36): a folder opened beneath its
// anchor follows no link (io/folder.h); a file is written through no link, at its name or at a
// temporary name, whose names cannot be guessed (io/atomic_file.h); and only files this tool
// wrote are removed, by name and by content.

#include "io/folder.h"

#include <sys/stat.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "io/atomic_file.h"
#include "model/validation_error.h"
#include "support/temp_dir.h"
#include "support/tree_snapshot.h"

using namespace platoon;
namespace fs = std::filesystem;
using platoon::test::TempDir;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void put(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

}  // namespace

TEST_CASE("a folder opened beneath its anchor follows no link below it, at any depth",
          "[io][folder][links]") {
  TempDir tmp("folder");
  const fs::path results = tmp.path / "results", outside = tmp.path / "outside";
  fs::create_directories(outside);
  put(outside / "theirs.txt", "theirs");
  const auto before = platoon::test::tree_snapshot(outside);
  // The anchor itself may be a link (the user's own choice): it is followed.
  fs::create_directories(tmp.path / "real");
  fs::create_directory_symlink(tmp.path / "real", results);
  const std::vector<fs::path> chain = {".cache", ".cache/blocks", ".cache/blocks/0123456789abcdef",
                                       ".cache/blocks/0123456789abcdef/D0=7.25"};
  for (std::size_t depth = 0; depth < chain.size(); ++depth) {
    INFO("a link at " << chain[depth]);
    fs::remove_all(tmp.path / "real");
    fs::create_directories(tmp.path / "real");
    for (std::size_t k = 0; k < depth; ++k) fs::create_directory(results / chain[k]);
    fs::create_directory_symlink(outside, results / chain[depth]);
    const fs::path target = results / chain.back();
    try {
      Folder::beneath(results, target, true);
      FAIL("opened through a link");
    } catch (const ValidationError& e) {
      CHECK_THAT(e.what(), Catch::Contains((results / chain[depth]).string() + ": is a link"));
    }
    CHECK_THROWS_AS(existing_beneath(results, target), ValidationError);
    CHECK(platoon::test::tree_snapshot(outside) == before);
  }
  // A file where a folder belongs is refused too; a missing folder is made, or reported missing.
  fs::remove_all(tmp.path / "real");
  fs::create_directories(tmp.path / "real");
  put(results / ".cache", "a file");
  CHECK_THROWS_AS(Folder::beneath(results, results / ".cache" / "blocks", true), ValidationError);
  fs::remove(results / ".cache");
  CHECK_FALSE(existing_beneath(results, results / ".cache" / "blocks").has_value());
  const Folder made = Folder::beneath(results, results / ".cache" / "blocks", true);
  CHECK(fs::is_directory(tmp.path / "real" / ".cache" / "blocks"));
  CHECK(existing_beneath(results, results / ".cache" / "blocks").has_value());
  CHECK_THROWS_AS(Folder::beneath(results, tmp.path / "elsewhere", true), std::invalid_argument);
}

TEST_CASE("a file is never written through a link, at its name or at a temporary name",
          "[io][folder][links]") {
  TempDir tmp("folder-write");
  const fs::path dir = tmp.path / "dir", outside = tmp.path / "outside";
  fs::create_directories(dir);
  fs::create_directories(outside);
  put(outside / "theirs.txt", "theirs");
  const Folder f = Folder::open(dir);
  // A link at the name: replaced by the file, its target untouched.
  fs::create_symlink(outside / "theirs.txt", dir / "table.csv");
  write_file_atomically(f, "table.csv", "a,b\n");
  CHECK_FALSE(fs::is_symlink(dir / "table.csv"));
  CHECK(slurp(dir / "table.csv") == "a,b\n");
  CHECK(slurp(outside / "theirs.txt") == "theirs");
  // The path overload behaves the same.
  fs::remove(dir / "table.csv");
  fs::create_symlink(outside / "theirs.txt", dir / "table.csv");
  write_file_atomically((dir / "table.csv").string(), "c,d\n");
  CHECK(slurp(dir / "table.csv") == "c,d\n");
  CHECK(slurp(outside / "theirs.txt") == "theirs");
  // Temporary names: the target's, this host and process, and 16 hex digits nobody can guess,
  // each created exclusively: links planted at any name of the old, guessable form are never
  // opened, and no two writes share a name.
  for (int k = 0; k < 20; ++k) {
    const std::string planted = "summary.json.tmp.host.1." + std::to_string(k);
    fs::create_symlink(outside / "theirs.txt", dir / planted);
  }
  for (int k = 0; k < 50; ++k) {
    write_file_atomically(f, "summary.json", "{}\n");
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string name = e.path().filename().string();
      CHECK((e.is_symlink() || !is_temporary_name(name)));  // none left behind
    }
  }
  CHECK(slurp(outside / "theirs.txt") == "theirs");
  CHECK(slurp(dir / "summary.json") == "{}\n");
  // publish (a copy into place) likewise.
  put(tmp.path / "source.json", "{\"block\": 1}\n");
  fs::create_symlink(outside / "theirs.txt", dir / "3.json");
  publish_file_atomically(tmp.path / "source.json", f, "3.json");
  CHECK_FALSE(fs::is_symlink(dir / "3.json"));
  CHECK(slurp(dir / "3.json") == "{\"block\": 1}\n");
  CHECK(slurp(outside / "theirs.txt") == "theirs");
}

TEST_CASE("only files this tool wrote are removed: by name and by content", "[io][folder][links]") {
  TempDir tmp("folder-remove");
  const fs::path dir = tmp.path / "dir", outside = tmp.path / "outside";
  fs::create_directories(dir);
  fs::create_directories(outside);
  put(outside / "theirs.json", "{\"theirs\": true}");
  const Folder f = Folder::open(dir);
  const auto ours = [](const std::string& content) { return content.rfind("{\"ours\"", 0) == 0; };
  put(dir / "a.json", "{\"ours\": 1}");
  put(dir / "b.json", "{\"theirs\": 1}");
  fs::create_symlink(outside / "theirs.json", dir / "c.json");
  put(dir / "d.json", "{\"ours\": 2}");
  fs::create_hard_link(dir / "d.json", outside / "second-link.json");
  fs::create_directory(dir / "e.json");
  CHECK(remove_own_file(f, "a.json", 1 << 20, ours));
  CHECK_FALSE(fs::exists(dir / "a.json"));
  CHECK_FALSE(remove_own_file(f, "b.json", 1 << 20, ours));  // another content
  CHECK_FALSE(remove_own_file(f, "c.json", 1 << 20, ours));  // a link, whatever it points to
  CHECK_FALSE(remove_own_file(f, "d.json", 1 << 20, ours));  // a second hard link elsewhere
  CHECK_FALSE(remove_own_file(f, "e.json", 1 << 20, ours));  // a folder
  CHECK_FALSE(remove_own_file(f, "../outside/theirs.json", 1 << 20, ours));
  put(dir / "big.json", "{\"ours\": \"" + std::string(2000, 'x') + "\"}");
  CHECK_FALSE(remove_own_file(f, "big.json", 1000, ours));  // beyond the size bound
  for (const char* kept : {"b.json", "c.json", "d.json", "e.json", "big.json"})
    CHECK((fs::exists(dir / kept) || fs::is_symlink(dir / kept)));
  CHECK(slurp(outside / "theirs.json") == "{\"theirs\": true}");

  // Stale temporaries (a writer long gone: another host's naming, two hours old) go only when
  // they pass the check of the folder's kind, are regular, single-linked files of this user.
  const std::string stamp = ".tmp.otherhost.1.0123456789abcdef";
  put(dir / ("t1.json" + stamp), "{\"partial");
  put(dir / ("t2.json" + stamp), std::string("\0\1\2binary", 9));
  fs::create_symlink(outside / "theirs.json", dir / ("t3.json" + stamp));
  put(dir / ("t4.json" + stamp), "{\"partial");
  fs::create_hard_link(dir / ("t4.json" + stamp), outside / "t4-link");
  for (const char* n : {"t1.json", "t2.json", "t4.json"}) {
    const std::string p = (dir / (n + stamp)).string();
    CHECK(::system(("touch -h -d '2 hours ago' '" + p + "'").c_str()) == 0);
  }
  CHECK(remove_stale_temporaries(f, looks_like_own_text) == 1);
  CHECK_FALSE(fs::exists(dir / ("t1.json" + stamp)));
  CHECK(fs::exists(dir / ("t2.json" + stamp)));
  CHECK(fs::is_symlink(dir / ("t3.json" + stamp)));
  CHECK(fs::exists(dir / ("t4.json" + stamp)));
  CHECK(slurp(outside / "theirs.json") == "{\"theirs\": true}");
}
