#include "cli/progress.h"

#include <catch2/catch.hpp>
#include <thread>
#include <vector>

using platoon::cli::Progress;

TEST_CASE("progress: short counts and durations", "[progress]") {
  CHECK(Progress::short_count(0) == "0");
  CHECK(Progress::short_count(999) == "999");
  CHECK(Progress::short_count(1500) == "1.50k");
  CHECK(Progress::short_count(22000) == "22.0k");
  CHECK(Progress::short_count(3.4e6) == "3.40M");
  CHECK(Progress::short_duration(42) == "42s");
  CHECK(Progress::short_duration(185) == "3m05s");
  CHECK(Progress::short_duration(7800) == "2h10m");
  CHECK(Progress::short_duration(-1) == "?");
}

TEST_CASE("progress: the line shows label, percent, counts, rate and time left", "[progress]") {
  Progress p("sweep", 200, "jobs", false);
  const std::string line = p.render(50, 10.0, true);
  CHECK_THAT(line, Catch::StartsWith("sweep: [#######.....................] "));  // 7 of 28
  // Work found on the way (a precision target's later rounds) raises the total.
  Progress more("sweep", 100, "samples", false);
  more.add_total(100);
  CHECK_THAT(more.render(50, 10.0, false), Catch::Contains("25.0%") && Catch::Contains("50/200"));
  more.finish();
  CHECK_THAT(line, Catch::Contains("25.0%") && Catch::Contains("50/200 jobs") &&
                       Catch::Contains("5/s") && Catch::Contains("30s left"));
  CHECK_THAT(p.render(200, 10.0, false), Catch::Contains("100.0%") && Catch::Contains("0s left"));
  CHECK_THAT(p.render(0, 0.0, false), Catch::Contains("? left"));
  p.finish();
  p.finish();  // idempotent
}

TEST_CASE("progress: add is thread-safe", "[progress]") {
  Progress p("run", 8 * 10000, "samples", false, std::chrono::milliseconds(0));
  std::vector<std::thread> threads;
  for (int t = 0; t < 8; ++t)
    threads.emplace_back([&p] {
      for (int i = 0; i < 10000; ++i) p.add(1);
    });
  for (auto& t : threads) t.join();
  CHECK(p.done() == 80000);
}
