#include "model/proposal.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "model/vehicle_draw.h"

using namespace platoon;

TEST_CASE("a proposal is the defensive mixture, and its ratios are p / q", "[proposal]") {
  const Pmf p(PmfSpec{});
  const int J = static_cast<int>(p.values().size());
  std::vector<double> g(static_cast<std::size_t>(J), 0.0);
  g[0] = 3;  // all of g on the weakest brake (unnormalised)
  const Proposal q(p, {g}, 0.25, 2);
  for (int l = 1; l <= 2; ++l) {
    double total = 0;
    for (int j = 0; j < J; ++j) {
      const double pj = p.probabilities()[static_cast<std::size_t>(j)];
      const double want = 0.25 * pj + (j == 0 ? 0.75 : 0.0);
      CHECK(q.probability(l, j) == Approx(want).epsilon(1e-14));
      CHECK(q.ratio(l, j) == Approx(pj / want).epsilon(1e-14));
      CHECK(q.ratio(l, j) <= 1 / 0.25 + 1e-12);  // bounded by 1 / alpha
      total += q.probability(l, j);
    }
    CHECK(total == Approx(1).epsilon(1e-14));
  }
  // alpha = 1 is the true pmf: every ratio 1, every draw the crude one.
  const Proposal same(p, {g}, 1.0, 1);
  for (int k = 0; k < 1000; ++k) {
    const double u = (k + 0.5) / 1000;
    CHECK(p.values()[static_cast<std::size_t>(same.index(1, u))] == p.sample(u));
  }
}

TEST_CASE("hand proposals: a tilt or a table of one row or one per follower, and bad ones refused",
          "[proposal]") {
  const Pmf p(PmfSpec{});
  SamplingSpec spec;
  spec.method = SamplingMethod::importance;
  spec.proposal = ProposalKind::tilt;
  spec.tilt_per_mps2 = 2;
  spec.alpha = 0.5;
  const Proposal t = Proposal::from_spec(p, spec, 3);
  // A positive tilt moves mass to weak brakes: the proposal's mean is below the pmf's.
  double mean = 0;
  for (int j = 0; j < t.count(); ++j)
    mean += t.probability(2, j) * p.values()[static_cast<std::size_t>(j)];
  CHECK(mean < p.mean() - 0.3);
  spec.proposal = ProposalKind::table;
  spec.table.assign(11 * 3, 1.0);
  spec.table[11 * 2] = 100;  // follower 3 leans on the first value
  const Proposal rows = Proposal::from_spec(p, spec, 3);
  CHECK(rows.probability(3, 0) > rows.probability(1, 0));
  CHECK(rows.probability(1, 0) == rows.probability(2, 0));
  spec.table.assign(11, 1.0);
  CHECK(Proposal::from_spec(p, spec, 3).probability(3, 5) ==
        Proposal::from_spec(p, spec, 3).probability(1, 5));
  spec.table.assign(7, 1.0);
  CHECK_THROWS_AS(Proposal::from_spec(p, spec, 3), std::invalid_argument);
  spec.table.assign(11, 0.0);
  CHECK_THROWS_AS(Proposal::from_spec(p, spec, 3), std::invalid_argument);
  spec.table.assign(11, 1.0);
  spec.table[4] = -1;
  CHECK_THROWS_AS(Proposal::from_spec(p, spec, 3), std::invalid_argument);
  spec.table.assign(11, 1.0);
  spec.alpha = 0;
  CHECK_THROWS_AS(Proposal::from_spec(p, spec, 3), std::invalid_argument);
  spec.alpha = 0.5;
  spec.proposal = ProposalKind::cross_entropy;
  CHECK_THROWS_AS(Proposal::from_spec(p, spec, 3), std::logic_error);
}

TEST_CASE("importance draws: a pure function of (seed and sample and vehicle) with weights p / q",
          "[proposal][vehicle_draw]") {
  Scenario s;
  s.followers = 4;
  const Pmf p(s.decel);
  SamplingSpec spec;
  spec.method = SamplingMethod::importance;
  spec.proposal = ProposalKind::tilt;
  const Proposal q = Proposal::from_spec(p, spec, s.followers);
  const FollowerDraw a(s, p, 9, q), b(s, p, 9, q), crude(s, p, 9);
  int differ = 0;
  for (std::uint64_t i = 0; i < 2000; ++i)
    for (int l = 1; l <= 4; ++l) {
      const FollowerParams x = a.draw(i, l), y = b.draw(i, l), c = crude.draw(i, l);
      CHECK(x.max_decel_mps2 == y.max_decel_mps2);
      // The same uniform through a CDF shifted to weak brakes: never a stronger brake.
      CHECK(x.max_decel_mps2 <= c.max_decel_mps2);
      differ += x.max_decel_mps2 != c.max_decel_mps2;
      CHECK(c.weight == 1.0);
      int j = 0;
      while (p.values()[static_cast<std::size_t>(j)] != x.max_decel_mps2) ++j;
      CHECK(x.weight == q.ratio(l, j));
    }
  CHECK(differ > 1000);
}
