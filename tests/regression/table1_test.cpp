// Table I of the paper: no coordination, d = 6, n = 2000, paper semantics, a fixed seed.
#include <cmath>
#include <fstream>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "kernel/simulate.h"
#include "stats/metrics.h"

using namespace platoon;

TEST_CASE("Table I is reproduced within 4 combined standard errors at every D0", "[regression][table1]") {
  // The paper's Table I as committed beside the sweep files.
  std::ifstream in(PLATOON_SOURCE_DIR "/sweeps/reference/paper_table1.json");
  REQUIRE(in.good());
  const nlohmann::json paper = nlohmann::json::parse(in);

  Experiment e;
  e.scenario.coordination = Coordination::none;
  e.scenario.d_m = paper.at("d").get<double>();
  e.D0_mps2 = paper.at("D0").get<std::vector<double>>();
  e.samples = 2000;
  e.seed = 1;
  const std::vector<Tally> tallies = simulate(e);
  for (std::size_t i = 0; i < e.D0_mps2.size(); ++i) {
    const Metrics m = summarize(tallies[i]);
    // The paper's numbers carry their own sampling error at n = 2000, estimated from our spread.
    const double paper_n = 2000;
    const double se_n = std::sqrt(m.expected_collisions.se * m.expected_collisions.se * (1 + static_cast<double>(e.samples) / paper_n));
    const double se_s = std::sqrt(m.severity.se * m.severity.se * (1 + static_cast<double>(e.samples) / paper_n));
    const double N_paper = paper.at("N")[i].get<double>(), S_paper = paper.at("S")[i].get<double>();
    INFO("D0 = " << e.D0_mps2[i] << ": N = " << m.expected_collisions.mean << " (paper " << N_paper
                 << "), S = " << m.severity.mean << " (paper " << S_paper << ")");
    CHECK(m.p_collision.mean >= 0.995);
    CHECK(std::abs(m.expected_collisions.mean - N_paper) <= 4 * se_n);
    CHECK(std::abs(m.severity.mean - S_paper) <= 4 * se_s);
  }
}
