// cli/logging.h: a run prints each warning once per class (numbers, ids and key=value settings set
// aside) and says at the end how many more it held back; through the binary, a sweep whose jobs
// all lie outside the string-stability region prints that warning once, then "(and N more like
// it)".
#include "cli/logging.h"

#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli/platoon_process.h"
#include "support/temp_dir.h"

using platoon::cli::WarningDeduplicator;

namespace {

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

}  // namespace

TEST_CASE("logging: messages that differ in numbers, ids and settings are one class",
          "[cli][logging]") {
  const auto cls = WarningDeduplicator::message_class;
  // The string-stability warning of two jobs.
  CHECK(cls("job 3 (r=2 d=4, 0a1b2c3d4e5f6789): gains (ka, kv, kp) = (0.2, 0.92, 0.03) lie "
            "outside the string-stability region for r = 2 (hw = 0.86 s; 1.2345 <= 1 needed)") ==
        cls("job 17 (r=3 d=6, ffffffffffffffff): gains (ka, kv, kp) = (0.1, 0.5, -1e-3) lie "
            "outside the string-stability region for r = 3 (hw = 1 s; 0.5 <= 1 needed)"));
  // Settings with text values, damaged blocks at different paths.
  CHECK(cls("job 1 (options.integrator=exact): x") == cls("job 2 (options.integrator=paper): x"));
  CHECK(cls("results/.cache/blocks/0123456789abcdef/D0=6.25/3.json fails its checksum") ==
        cls("results/.cache/blocks/fedcba9876543210/D0=7/12.json fails its checksum"));
  // Different sentences stay apart; words with digits in them are words.
  CHECK(cls("h = 0.01 s is close to tau") != cls("tau = 0.3 s exceeds tau0"));
  CHECK(cls("ISA avx2 chosen") != cls("ISA avx512 chosen"));
  CHECK(cls("job 468/42 done") == "job #/# done");
}

TEST_CASE("logging: the first of a class is printed, the others counted and reported once",
          "[cli][logging]") {
  WarningDeduplicator d;
  CHECK(d.admit("job 1 (r=2): outside the region (1.5 <= 1 needed)"));
  CHECK_FALSE(d.admit("job 2 (r=3): outside the region (1.7 <= 1 needed)"));
  CHECK_FALSE(d.admit("job 1 (r=2): outside the region (1.5 <= 1 needed)"));  // the same again
  CHECK(d.admit("few samples: n = 20"));
  CHECK(d.admit("a horizon of 2 s is short"));
  CHECK_FALSE(d.admit("a horizon of 3 s is short"));
  const std::vector<std::string> repeats = d.take_repeats();
  REQUIRE(repeats.size() == 2);  // "few samples" came once: nothing to report for it
  CHECK(repeats[0] == "job 1 (r=2): outside the region (1.5 <= 1 needed) (and 2 more like it)");
  CHECK(repeats[1] == "a horizon of 2 s is short (and 1 more like it)");
  CHECK(d.take_repeats().empty());                                      // reported once
  CHECK(d.admit("job 9 (r=2): outside the region (1.5 <= 1 needed)"));  // a fresh start
}

TEST_CASE("logging: a sweep prints the string-stability warning once, then the count",
          "[cli][logging]") {
  platoon::test::TempDir dir("logging-sweep");
  // The paper's CACC+ gains lie outside the region for r = 2 and 3: six jobs, one warning.
  const nlohmann::json sweep = nlohmann::json::parse(R"({"name": "outside",
    "base": {"coordination": "cacc", "followers": 4, "T": 2, "h": 0.02},
    "axes": [{"field": "r", "values": [2, 3]}, {"field": "d", "values": [2, 4, 6]},
             {"field": "D0", "values": [8.25]}],
    "samples": 30, "seed": 1})");
  std::ofstream(dir.path / "outside.json") << sweep.dump();
  std::string out, err;
  REQUIRE(platoon::test::run_platoon(dir.path, "sweep outside.json --results res --no-figures", out,
                                     err) == 0);
  INFO(err);
  CHECK(count(err, "lie outside the string-stability region") == 2);  // the first, the count
  CHECK(count(err, "(and 5 more like it)") == 1);
  // The count comes after the work: the last warning of the run.
  CHECK(err.rfind("(and 5 more like it)") > err.rfind("sweep outside: "));
}
