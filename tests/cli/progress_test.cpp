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

TEST_CASE("progress: the count shown never passes the total, whatever the kind", "[progress]") {
  using platoon::cli::TotalKind;
  for (const TotalKind kind : {TotalKind::exact, TotalKind::at_least, TotalKind::at_most}) {
    Progress p("sweep", 42, "jobs", false);
    p.set_total_kind(kind);
    for (const std::int64_t done : {0, 41, 42, 43, 468}) {
      const std::string line = p.render(done, 2.0, true);
      INFO(line);
      const auto slash = line.find('/');
      REQUIRE(slash != std::string::npos);
      const auto start = line.rfind(' ', slash) + 1;
      const double shown_done = std::stod(line.substr(start, slash - start));
      const double shown_total = std::stod(line.substr(slash + 1));
      CHECK(shown_done <= shown_total);
      CHECK_THAT(line, !Catch::Contains("100.1%") && !Catch::Contains("1114"));
    }
  }
}

TEST_CASE("progress: a total that may grow says so, and a cap gives an upper bound", "[progress]") {
  using platoon::cli::TotalKind;
  // A precision target's sweep: the work known so far, more may follow.
  Progress open("sweep", 1000, "samples", false);
  open.set_total_kind(TotalKind::at_least);
  const std::string line = open.render(500, 10.0, false);
  CHECK_THAT(line, Catch::Contains("500/1.00k+ samples") && Catch::Contains("at least 10s left"));
  CHECK_THAT(line, !Catch::Contains("%"));  // no fraction of a total not known
  // All the known work done: the time left is not known, never "0s left".
  CHECK_THAT(open.render(1000, 10.0, false),
             Catch::Contains("time left unknown") && !Catch::Contains("0s left"));
  CHECK_THAT(open.render(0, 0.0, false), Catch::Contains("time left unknown"));
  open.add_total(500);
  CHECK_THAT(open.render(1000, 10.0, false),
             Catch::Contains("1.00k/1.50k+") && Catch::Contains("at least 5s left"));
  // A run under a target: the total is the cap, the work may end before it.
  Progress capped("run", 100000, "samples", false);
  capped.set_total_kind(TotalKind::at_most);
  CHECK_THAT(capped.render(1000, 1.0, false),
             Catch::Contains("1.00k/100k max samples") && Catch::Contains("at most 1m39s left"));
  // An exact total keeps its percentage and plain time left.
  Progress exact("sweep", 1000, "samples", false);
  CHECK_THAT(exact.render(500, 10.0, false), Catch::Contains("50.0%") &&
                                                 Catch::Contains(" 10s left") &&
                                                 !Catch::Contains("at least"));
}
