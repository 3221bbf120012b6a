// A results folder cannot be turned against the user (issue 36), through the real binary: a link
// planted anywhere below the results folder where a folder belongs (<sweep>, <sweep>/jobs,
// .cache, .cache/blocks, a unit's folder, a D0's folder) is refused before any work, exit 2,
// naming it; a link where a file belongs (the table, the summary, a job file, a block file) is
// replaced by the file, never written through; and only files this tool
// wrote are deleted (a 16-hex *.json in jobs/ that is not a job file of ours stays).

#include "sweep/output/result_layout.h"

#include <catch2/catch.hpp>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "support/tree_snapshot.h"
#include "sweep/sweep_test_util.h"

using namespace platoon;
namespace fs = std::filesystem;
using sweep_test::read_file;
using sweep_test::write_file;

namespace {

const char* kSweep = R"({"name": "links", "base": {"coordination": "cacc", "followers": 3,
  "T": 4, "h": 0.02, "D0": [6.25, 7.25]}, "axes": [{"field": "d", "values": [3, 5]}],
  "samples": 600, "seed": 2})";

struct Folders {
  sweep_test::TempDir tmp{"links"};
  fs::path sweep = tmp.path() / "links.json";
  fs::path results = tmp.path() / "res";
  fs::path outside = tmp.path() / "outside";
  fs::path log = tmp.path() / "log.txt";
  Folders() {
    write_file(sweep, kSweep);
    fs::create_directories(outside);
    write_file(outside / "theirs.json", "{\"theirs\": true}\n");
    write_file(outside / "0123456789abcdef.json", "{\"job_id\": \"0123456789abcdef\"}\n");
  }
  int run() {
    return sweep_test::run_platoon({"--log-level", "info", "sweep", sweep.string(), "--results",
                                    results.string(), "--no-figures"},
                                   log);
  }
};

//! The first folder of each kind the sweep writes below `results`.
std::vector<fs::path> folders_of(const fs::path& results) {
  std::vector<fs::path> out = {results / "links", results / "links" / "jobs", results / ".cache",
                               results / ".cache" / "blocks"};
  for (const auto& e : fs::directory_iterator(results / ".cache" / "blocks")) {
    out.push_back(e.path());
    for (const auto& d : fs::directory_iterator(e.path())) {
      out.push_back(d.path());
      break;
    }
    break;
  }
  return out;
}

}  // namespace

TEST_CASE(
    "a link where a results folder belongs is refused, exit 2, and nothing is written "
    "through it",
    "[sweep][output][links]") {
  std::vector<fs::path> places;
  {
    Folders f;
    REQUIRE(f.run() == 0);
    for (const fs::path& p : folders_of(f.results)) places.push_back(fs::relative(p, f.results));
  }
  REQUIRE(places.size() == 6);
  for (const fs::path& place : places) {
    INFO("a link at " << place.string());
    Folders f;
    REQUIRE(f.run() == 0);
    // The folder's content moved outside, a link left in its place: a run that followed it would
    // write its files (and delete stale ones) there.
    const fs::path at = f.results / place;
    const fs::path moved = f.outside / "moved";
    fs::rename(at, moved);
    fs::create_directory_symlink(moved, at);
    // Make the run want to write: one more D0 (new blocks, new job files).
    write_file(f.sweep, std::string(kSweep).replace(std::string(kSweep).find("[6.25, 7.25]"), 12,
                                                    "[6.25, 7.25, 8.25]"));
    const auto before = platoon::test::tree_snapshot(f.outside);
    CHECK(f.run() == 2);
    CHECK_THAT(read_file(f.log), Catch::Contains(at.string() + ": is a link"));
    CHECK(platoon::test::tree_snapshot(f.outside) == before);
    CHECK(fs::is_symlink(at));
  }
}

TEST_CASE("a link where a results file belongs is replaced by the file, its target untouched",
          "[sweep][output][links]") {
  Folders f;
  REQUIRE(f.run() == 0);
  // (owner.json is read before anything is written: a link there to a file that is not an owner
  // record is refused, as a damaged one is.)
  std::vector<fs::path> files = {f.results / "links" / "table.csv",
                                 f.results / "links" / "summary.json"};
  for (const auto& e : fs::directory_iterator(f.results / "links" / "jobs")) {
    files.push_back(e.path());
    break;
  }
  for (const fs::path& b : sweep_test::block_files(f.results)) {
    files.push_back(b);
    break;
  }
  REQUIRE(files.size() == 4);
  std::vector<std::string> contents;
  for (const fs::path& p : files) {
    contents.push_back(read_file(p));
    fs::remove(p);
    fs::create_symlink(f.outside / "theirs.json", p);
  }
  // The block file is read through its link (a block is trusted by its checks, wherever it
  // points): damaged there, it is computed again and written in place of the link.
  const auto before = platoon::test::tree_snapshot(f.outside);
  REQUIRE(f.run() == 0);
  CHECK(platoon::test::tree_snapshot(f.outside) == before);
  for (std::size_t k = 0; k < files.size(); ++k) {
    INFO(files[k].string());
    CHECK_FALSE(fs::is_symlink(files[k]));
    CHECK(fs::is_regular_file(files[k]));
    if (files[k].filename() != "summary.json" && files[k].extension() != ".json")
      CHECK(read_file(files[k]) == contents[k]);  // the table, byte for byte
  }
}

TEST_CASE("jobs/ loses only job files this tool wrote: by name and content",
          "[sweep][output][links]") {
  Folders f;
  REQUIRE(f.run() == 0);
  const fs::path jobs = f.results / "links" / "jobs";
  std::vector<fs::path> ours;
  for (const auto& e : fs::directory_iterator(jobs)) ours.push_back(e.path());
  REQUIRE(ours.size() == 2);
  // A job file of ours that the plan no longer has (its id changed), one of the same name form
  // whose content is not ours, a link of that form, and a job file of ours behind a second link.
  const std::string text = read_file(ours[0]);
  const std::string id = ours[0].stem().string();
  std::string stale = text;
  stale.replace(stale.find("\"job_id\": \"" + id + "\""), 28, "\"job_id\": \"aaaaaaaaaaaaaaaa\"");
  write_file(jobs / "aaaaaaaaaaaaaaaa.json", stale);
  write_file(jobs / "bbbbbbbbbbbbbbbb.json", "{\"job_id\": \"bbbbbbbbbbbbbbbb\"}\n");
  write_file(jobs / "cccccccccccccccc.json", text);  // ours in form, but another job's id inside
  fs::create_symlink(f.outside / "0123456789abcdef.json", jobs / "0123456789abcdef.json");
  const auto before = platoon::test::tree_snapshot(f.outside);
  REQUIRE(f.run() == 0);
  CHECK_FALSE(fs::exists(jobs / "aaaaaaaaaaaaaaaa.json"));
  CHECK(fs::exists(jobs / "bbbbbbbbbbbbbbbb.json"));
  CHECK(fs::exists(jobs / "cccccccccccccccc.json"));
  CHECK(fs::is_symlink(jobs / "0123456789abcdef.json"));
  CHECK(platoon::test::tree_snapshot(f.outside) == before);
  CHECK_THAT(read_file(f.log), Catch::Contains("removed 1 job file(s)"));
  for (const fs::path& p : ours) CHECK(fs::is_regular_file(p));
}
