// Proposals that do not miss a mode (issue 34, item 3): events that happen in two or more ways
// (different links colliding, through different followers' brakes), estimated by importance
// sampling with a single product-form cross-entropy proposal and with the mixture of one
// proposal per link (sampling.modes = links), against exact enumeration of every platoon
// (sampling.method exact: the batch kernel over all J^N combinations, itself checked against the
// scalar reference in exact_method_test.cpp). A case fails if an estimate of P, or of a mode's
// link P, misses the exact value by more than 4 standard errors. Fixed seeds.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "kernel/cross_entropy.h"
#include "kernel/reference.h"
#include "kernel/simulate.h"
#include "model/enumeration.h"
#include "model/validate.h"
#include "stats/metrics.h"

using namespace platoon;

namespace {

struct TwoModes {
  int followers, count, r;
  double sigma, d, D0;
  int at_or_behind;
  std::vector<int> modes;  //!< the links that carry the event (each > 10 % of P)
};

Scenario scenario_of(const TwoModes& c) {
  Scenario s;
  s.followers = c.followers;
  s.r = c.r;
  s.d_m = c.d;
  s.T_s = 20;
  s.decel.count = c.count;
  s.decel.sigma_mps2 = c.sigma;
  s.event.at_or_behind = c.at_or_behind;
  return s;
}

Metrics run(Scenario s, double D0, SamplingMethod method, std::int64_t n, std::uint64_t seed) {
  s.sampling.method = method;
  Experiment e;
  e.scenario = s;
  e.D0_mps2 = {D0};
  e.samples = n;
  e.seed = seed;
  resolve_enumeration(e);
  validate(e, "test");
  return summarize(simulate(e).front());
}

}  // namespace

TEST_CASE("events with two modes: single and mixture proposals against exact enumeration",
          "[regression][enumeration][importance][modes]") {
  const TwoModes cases[] = {
      // P = 7.45e-6: links 1 and 3 collide each in about half of it.
      {8, 3, 2, 0.5, 4, 7.25, 1, {1, 3}},
      // P = 1.3e-5 behind follower 1: links 2, 3, 5 and 6 share it.
      {6, 5, 2, 0.5, 2, 9.75, 2, {2, 3, 5, 6}},
  };
  for (const TwoModes& c : cases) {
    const Scenario s = scenario_of(c);
    const Metrics exact = run(s, c.D0, SamplingMethod::exact, 0, 1);
    REQUIRE(exact.exact);
    const double P = exact.p_collision.mean;
    INFO("N " << c.followers << " J " << c.count << " r " << c.r << " d " << c.d << " D0 " << c.D0
              << " event from " << c.at_or_behind << ": exact P " << P);
    REQUIRE(P > 1e-7);
    REQUIRE(P < 1e-3);
    for (int link : c.modes)  // every mode named carries a real part of P
      REQUIRE(exact.link_p.at(static_cast<std::size_t>(link - 1)).mean > 0.1 * P);
    for (ProposalModes modes : {ProposalModes::single, ProposalModes::links}) {
      Scenario is = s;
      is.sampling.modes = modes;
      for (std::uint64_t seed : {1u, 2u, 3u}) {
        const Metrics m = run(is, c.D0, SamplingMethod::importance, 10000, seed);
        INFO("modes " << proposal_modes_name(modes) << ", seed " << seed << ": P "
                      << m.p_collision.mean << " se " << m.p_collision.se << " ESS "
                      << m.importance.effective_samples);
        REQUIRE(m.p_collision.se > 0);
        CHECK(std::abs(m.p_collision.mean - P) <= 4 * m.p_collision.se);
        for (int link : c.modes) {
          const Estimate& l = m.link_p.at(static_cast<std::size_t>(link - 1));
          const double want = exact.link_p.at(static_cast<std::size_t>(link - 1)).mean;
          INFO("link " << link << ": " << l.mean << " +- " << l.se << ", exact " << want);
          CHECK(l.se > 0);  // the mode was sampled at all
          CHECK(std::abs(l.mean - want) <= 4 * l.se);
        }
      }
    }
    // The mixture has the event-wide component and one for each link the pilot reached (at
    // least one here), with positive shares.
    Scenario links = s;
    links.sampling.method = SamplingMethod::importance;
    links.sampling.modes = ProposalModes::links;
    const CrossEntropyResult r = tune_cross_entropy(links, c.D0, 1);
    CHECK(r.reached);
    REQUIRE(r.shares.size() == r.modes.size());
    INFO("mixture of " << r.modes.size() << " component(s), pilot " << r.pilot_samples);
    CHECK(r.modes.size() >= 2);
    CHECK(r.modes.front() == 0);  // the event-wide proposal, always a component
    for (std::size_t k = 0; k < r.modes.size(); ++k) {
      if (k > 0) CHECK(r.modes[k] >= c.at_or_behind);
      CHECK(r.shares[k] > 0);
    }
  }
}

TEST_CASE("a follower that collides in the pilot but stays untilted is named in a warning",
          "[regression][importance][modes]") {
  // Follower 1 of a platoon packed tight behind a hard-braking leader collides whatever its
  // brake: the event is reached in the first round and its proposal stays the pmf itself.
  Scenario s;
  s.followers = 2;
  s.r = 1;
  s.d_m = 0.5;
  s.hw_s = 0.1;
  s.T_s = 10;
  s.sampling.method = SamplingMethod::importance;
  s.sampling.pilot_samples = 200;
  for (ProposalModes modes : {ProposalModes::single, ProposalModes::links}) {
    s.sampling.modes = modes;
    const CrossEntropyResult r = tune_cross_entropy(s, 9.75, 3);
    INFO("modes " << proposal_modes_name(modes));
    REQUIRE_FALSE(r.warnings.empty());
    CHECK(r.warnings.front().find("follower 1") != std::string::npos);
    CHECK(r.warnings.front().find("hardly tilted") != std::string::npos);
  }
  // A tilted proposal (the rare event's) draws no such warning.
  const TwoModes c{8, 3, 2, 0.5, 4, 7.25, 1, {1, 3}};
  Scenario rare = scenario_of(c);
  rare.sampling.method = SamplingMethod::importance;
  CHECK(tune_cross_entropy(rare, c.D0, 1).warnings.empty());
}

TEST_CASE("the pilot's scores: per link, the largest gap closure, the same on any threads",
          "[regression][importance]") {
  Scenario s;
  s.followers = 3;
  s.T_s = 10;
  const Pmf p(s.decel);
  std::vector<int> indices;
  for (int i = 0; i < 40; ++i)
    for (int l = 0; l < 3; ++l) indices.push_back((i * 7 + l * 3) % 11);
  const std::vector<double> one = score_platoons(s, 9.75, 5, indices, 1);
  const std::vector<double> two = score_platoons(s, 9.75, 5, indices, 2);
  CHECK(one == two);
  REQUIRE(one.size() == indices.size());
  // A score is >= 0 exactly where the reference says that link collided.
  for (std::size_t i = 0; i < 40; ++i) {
    std::vector<double> D;
    for (int l = 0; l < 3; ++l)
      D.push_back(p.values()[static_cast<std::size_t>(indices[i * 3 + l])]);
    const SampleOutcome o = reference_platoon(s, 9.75, D);
    for (int l = 0; l < 3; ++l)
      CHECK((one[i * 3 + static_cast<std::size_t>(l)] >= 0) ==
            static_cast<bool>(o.collided[static_cast<std::size_t>(l)]));
  }
  CHECK_THROWS_AS(score_platoons(s, 9.75, 5, {1, 2}, 1), std::invalid_argument);
}
