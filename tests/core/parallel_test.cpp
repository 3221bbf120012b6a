#include <atomic>
#include <stdexcept>
#include <vector>

#include <catch2/catch.hpp>

#include "core/parallel.h"

TEST_CASE("parallel_for runs every index once, on any thread count", "[parallel]") {
  for (int threads : {1, 2, 3}) {
    std::vector<std::atomic<int>> hits(1000);
    platoon::parallel_for(1000, threads, [&](std::int64_t i) { hits[i].fetch_add(1); });
    for (auto& h : hits) REQUIRE(h.load() == 1);
  }
}

TEST_CASE("an exception in a worker is rethrown after the loop, not a crash", "[parallel]") {
  std::atomic<int> ran{0};
  CHECK_THROWS_WITH(platoon::parallel_for(100, 2,
                                          [&](std::int64_t i) {
                                            ran.fetch_add(1);
                                            if (i == 10) throw std::runtime_error("boom at 10");
                                          }),
                    "boom at 10");
  CHECK(ran.load() < 100 + 1);
}

TEST_CASE("a set cancel flag stops new indices from starting", "[parallel]") {
  std::atomic<bool> cancel{true};
  std::atomic<int> ran{0};
  platoon::parallel_for(100, 2, [&](std::int64_t) { ran.fetch_add(1); }, &cancel);
  CHECK(ran.load() == 0);
}

TEST_CASE("a cancel flag set mid-loop stops a loop of 10^12 indices at once",
          "[parallel][robust]") {
  // Issue 21: an OpenMP `for` walked past every index left after Ctrl-C (12-17 s for the 10^8
  // chunks of a 2^40-sample run). Claimed one at a time, the loop ends once the flag is seen.
  std::atomic<bool> cancel{false};
  std::atomic<std::int64_t> ran{0};
  platoon::parallel_for(
      std::int64_t{1} << 40, 2,
      [&](std::int64_t) {
        if (ran.fetch_add(1) == 1000) cancel.store(true);
      },
      &cancel);
  CHECK(ran.load() <= 1003);  // the index that set it, and one more per thread at most
}
