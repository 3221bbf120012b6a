// Reduction: with every extension of the information model at its default, the kernel gives the
// published reproduction's numbers (results/published/paper_fig5-13/table.csv, committed with the
// repository) to the last bit: P, N, S and S | collision of every row at d = 4 m, r = 1, 2, 3.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "kernel/simulate.h"
#include "stats/metrics.h"

using namespace platoon;

namespace {

//! The published table as rows of column -> text (the file has no quoted cells).
std::vector<std::map<std::string, std::string>> read_table(const std::string& path) {
  std::ifstream in(path);
  REQUIRE(in.good());
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  {
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) header.push_back(cell);
  }
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string cell;
    std::map<std::string, std::string> row;
    for (const std::string& h : header) {
      if (!std::getline(ss, cell, ',')) cell.clear();
      row[h] = cell;
    }
    rows.push_back(row);
  }
  return rows;
}

double number(const std::string& text) {
  return std::strtod(text.c_str(), nullptr);
}

}  // namespace

TEST_CASE("defaults reproduce the published Figs. 5-13 table bit for bit (d = 4)",
          "[kernel][published]") {
  const auto rows =
      read_table(std::string(PLATOON_SOURCE_DIR) + "/results/published/paper_fig5-13/table.csv");
  for (int r = 1; r <= 3; ++r) {
    Experiment e;  // every field at its default: the paper's scenario, d = 6, r = 1
    e.scenario.d_m = 4;
    e.scenario.r = r;
    e.samples = 2000;
    e.seed = 1;
    e.D0_mps2.clear();  // the table's D0 values, in its order
    std::vector<const std::map<std::string, std::string>*> mine;
    for (const auto& row : rows)
      if (number(row.at("d")) == 4 && number(row.at("r")) == r) {
        e.D0_mps2.push_back(number(row.at("D0")));
        mine.push_back(&row);
      }
    REQUIRE(mine.size() == 11);
    const std::vector<Tally> tallies = simulate(e);
    REQUIRE(tallies.size() == mine.size());
    int colliding = 0;
    for (std::size_t k = 0; k < mine.size(); ++k) {
      const auto& row = *mine[k];
      const Metrics m = summarize(tallies[k]);
      INFO("r = " << r << " D0 = " << row.at("D0"));
      CHECK(m.colliding_samples == std::stoll(row.at("colliding_samples")));
      CHECK(m.p_collision.mean == number(row.at("p_collision")));
      CHECK(m.expected_collisions.mean == number(row.at("expected_collisions")));
      CHECK(m.severity.mean == number(row.at("severity")));
      CHECK(m.severity_given_collision.mean == number(row.at("severity_given_collision")));
      colliding += static_cast<int>(m.colliding_samples);
    }
    CHECK(colliding > 0);
  }
}

TEST_CASE("the published rare_events table is reproduced: an importance row and a crude row",
          "[kernel][published]") {
  // results/published/rare_events (sweeps/rare_events.json: N = 10, the paper's setup, D0 = 7.25,
  // n = 20000, seed 1): one importance-sampled row whose pilot stopped after its first round and
  // one crude row behind follower 1, recomputed by simulate() and compared to the last bit. Its
  // importance cells are read with their defaults for the blank ones (crude, event 1).
  const auto rows =
      read_table(std::string(PLATOON_SOURCE_DIR) + "/results/published/rare_events/table.csv");
  REQUIRE(rows.size() == 180);
  const auto find = [&](const char* sigma, const char* event, int r, int d, const char* method) {
    for (const auto& row : rows) {
      const std::string m = row.at("sampling_method").empty() ? "crude" : row.at("sampling_method");
      const std::string k = row.at("event_at_or_behind").empty() ? "1" : row.at("event_at_or_behind");
      if (row.at("pmf_sigma") == sigma && k == event && number(row.at("r")) == r &&
          number(row.at("d")) == d && m == method)
        return &row;
    }
    FAIL("no row");
    return static_cast<const std::map<std::string, std::string>*>(nullptr);
  };
  struct Case {
    const char* sigma;
    const char* event;
    int r, d;
    const char* method;
  };
  for (const Case c : {Case{"1.2", "1", 1, 5, "importance"}, Case{"0.6", "2", 2, 2, "crude"}}) {
    const auto& row = *find(c.sigma, c.event, c.r, c.d, c.method);
    INFO(c.sigma << " " << c.event << " r = " << c.r << " d = " << c.d << " " << c.method);
    Experiment e;
    e.scenario.d_m = c.d;
    e.scenario.r = c.r;
    e.scenario.decel.sigma_mps2 = std::stod(c.sigma);
    e.scenario.event.at_or_behind = std::stoi(c.event);
    if (std::string(c.method) == "importance") {
      e.scenario.sampling.method = SamplingMethod::importance;
      e.scenario.sampling.pilot_samples = 1000;
      e.scenario.sampling.pilot_rounds = 15;
    }
    e.samples = 20000;
    e.seed = 1;
    e.D0_mps2 = {7.25};
    const Metrics m = summarize(simulate(e).at(0));
    CHECK(m.p_collision.mean == number(row.at("p_collision")));
    CHECK(m.p_collision.se == number(row.at("p_collision_se")));
    CHECK(m.expected_collisions.mean == number(row.at("expected_collisions")));
    CHECK(m.severity.mean == number(row.at("severity")));
    CHECK(m.colliding_samples == std::stoll(row.at("colliding_samples")));
    CHECK(m.p_collision.mean > 0);
    if (e.scenario.sampling.importance()) {
      CHECK(number(row.at("is_pilot_samples")) == 1000);
      CHECK(m.importance.pilot_samples == 1000);
      CHECK(m.importance.effective_samples == number(row.at("is_effective_samples")));
    }
  }
}

TEST_CASE("the published real_brakes table is reproduced: a row with every braking stage on",
          "[kernel][published][braking]") {
  // results/published/real_brakes (sweeps/real_brakes.json, issue 33): r = 2, d = 4, a 0.2 s dead
  // time, AEB at 1 s, a leader jerk limit of 10 m/s^3 and 20 % trucks, D0 = 7.25, n = 2000,
  // seed 1, recomputed by simulate() and compared to the last bit; and the row with every stage
  // off, which is the paper's (paper_fig5-13: 0.2700).
  const auto rows =
      read_table(std::string(PLATOON_SOURCE_DIR) + "/results/published/real_brakes/table.csv");
  REQUIRE(rows.size() == 2916);
  const auto cell = [](const std::map<std::string, std::string>& row, const char* k) {
    return row.at(k).empty() ? 0.0 : number(row.at(k));
  };
  for (const bool braking : {true, false}) {
    const std::map<std::string, std::string>* found = nullptr;
    for (const auto& row : rows)
      if (number(row.at("r")) == 2 && number(row.at("d")) == 4 && number(row.at("D0")) == 7.25 &&
          cell(row, "brakes_dead_time") == (braking ? 0.2 : 0) &&
          cell(row, "brakes_aeb_ttc") == (braking ? 1 : 0) &&
          cell(row, "leader_jerk") == (braking ? 10 : 0) &&
          cell(row, "trucks_share") == (braking ? 0.2 : 0))
        found = &row;
    REQUIRE(found);
    const auto& row = *found;
    INFO((braking ? "every stage on" : "every stage off"));
    Experiment e;
    e.scenario.d_m = 4;
    e.scenario.r = 2;
    e.scenario.trucks.members = TruckMembers::share;
    e.scenario.trucks.tau_s = 0.7;
    e.scenario.trucks.dead_time_s = 0.3;
    e.scenario.trucks.decel.lower_mps2 = 3.75;
    e.scenario.trucks.decel.upper_mps2 = 8.75;
    e.scenario.trucks.decel.mean_mps2 = 6;
    if (braking) {
      e.scenario.brakes.dead_time_s = 0.2;
      e.scenario.brakes.aeb_ttc_s = 1;
      e.scenario.leader.jerk_mps3 = 10;
      e.scenario.trucks.share = 0.2;
    }
    e.samples = 2000;
    e.seed = 1;
    e.D0_mps2 = {7.25};
    const Metrics m = summarize(simulate(e).at(0));
    CHECK(m.p_collision.mean == number(row.at("p_collision")));
    CHECK(m.expected_collisions.mean == number(row.at("expected_collisions")));
    CHECK(m.severity.mean == number(row.at("severity")));
    CHECK(m.colliding_samples == std::stoll(row.at("colliding_samples")));
    if (!braking) CHECK(m.p_collision.mean == 0.27);
  }
}
