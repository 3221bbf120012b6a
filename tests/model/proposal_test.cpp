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

namespace {

//! The proposal of one table row (every follower) at alpha.
Proposal of_row(const Pmf& p, const std::vector<double>& row, double alpha = 0.3) {
  SamplingSpec spec;
  spec.method = SamplingMethod::importance;
  spec.proposal = ProposalKind::table;
  spec.table = row;
  spec.alpha = alpha;
  return Proposal::from_spec(p, spec, 2);
}

//! q of follower 1 sums to 1 and every ratio is finite and at most 1 / alpha.
void check_normalised(const Proposal& q, double alpha) {
  double total = 0;
  for (int j = 0; j < q.count(); ++j) {
    total += q.probability(1, j);
    CHECK(std::isfinite(q.ratio(1, j)));
    CHECK(q.ratio(1, j) <= 1 / alpha * (1 + 1e-12));
  }
  CHECK(total == Approx(1).epsilon(1e-14));
}

}  // namespace

TEST_CASE("a table row is normalised without overflow or loss, whatever its scale",
          "[proposal][numerical_domain]") {
  // Issue 36: 1e308 x 11 overflowed the row's sum (q then summed to alpha, P = 35 came out), and
  // subnormal entries passed validation. Now every row that is finite, >= 0 and not all zero
  // gives the pmf it describes: the same q as the row scaled to ordinary numbers.
  const Pmf p(PmfSpec{});
  const Proposal ones = of_row(p, std::vector<double>(11, 1.0));
  const Proposal huge = of_row(p, std::vector<double>(11, 1e308));
  check_normalised(huge, 0.3);
  for (int j = 0; j < 11; ++j)
    CHECK(huge.probability(1, j) == Approx(ones.probability(1, j)).epsilon(1e-15));
  std::vector<double> sub(11, 0.0);
  sub[0] = 4.9e-324;  // the smallest subnormal: all of g on the weakest brake
  const Proposal tiny = of_row(p, sub);
  check_normalised(tiny, 0.3);
  CHECK(tiny.probability(1, 0) == Approx(0.3 * p.probabilities()[0] + 0.7).epsilon(1e-15));
  // Property: a random row scaled by every power of two the doubles hold, subnormals included,
  // gives the same q (the scaling is exact wherever the entries stay representable).
  std::vector<double> row = {3, 0, 1, 7, 2, 0.5, 9, 4, 0, 6, 1};
  const Proposal base = of_row(p, row);
  for (int e = -1074 + 4; e <= 1023 - 4; e += 7) {
    std::vector<double> scaled;
    for (double x : row) scaled.push_back(std::ldexp(x, e));
    const Proposal q = of_row(p, scaled);
    INFO("scale 2^" << e);
    check_normalised(q, 0.3);
    for (int j = 0; j < 11; ++j)
      CHECK(q.probability(1, j) == Approx(base.probability(1, j)).epsilon(1e-15));
  }
}

TEST_CASE("a tilt of any size gives a finite proposal, and moderate tilts keep their bits",
          "[proposal][numerical_domain]") {
  const Pmf p(PmfSpec{});
  SamplingSpec spec;
  spec.method = SamplingMethod::importance;
  spec.proposal = ProposalKind::tilt;
  spec.alpha = 0.2;
  for (double t : {-1e308, -1e6, -800.0, -3.0, 0.0, 1.0, 3.0, 800.0, 1e6, 1e308}) {
    spec.tilt_per_mps2 = t;
    const Proposal q = Proposal::from_spec(p, spec, 3);
    INFO("tilt " << t);
    check_normalised(q, 0.2);
    CHECK(q.max_log2_weight() <= 3 * std::log2(1 / 0.2) + 1e-9);
    // Beyond the exp's range all of g sits on the value the tilt favours.
    if (std::abs(t) >= 800) {
      const int favoured = t > 0 ? 0 : 10;
      CHECK(
          q.probability(1, favoured) ==
          Approx(0.2 * p.probabilities()[static_cast<std::size_t>(favoured)] + 0.8).epsilon(1e-12));
    }
  }
  // Where the plain formula overflows nothing, the row is the plain formula's, bit for bit.
  for (double t : {-5.0, 0.5, 2.0, 7.0}) {
    std::vector<double> plain;
    for (std::size_t j = 0; j < p.values().size(); ++j)
      plain.push_back(p.probabilities()[j] * std::exp(-t * (p.values()[j] - p.mean())));
    CHECK(Proposal::tilt_row(p, t) == plain);
  }
}

TEST_CASE("a mixture proposal: its weight is p / sum_k pi_k q_k, its draws pure functions",
          "[proposal][mixture]") {
  const Pmf p(PmfSpec{});
  std::vector<double> weak(11, 0.0), strong(11, 0.0);
  weak[0] = 1;
  strong[10] = 1;
  const Proposal a(p, {weak}, 0.2, 3), b(p, {strong}, 0.2, 3);
  const Proposal m = Proposal::mixture({a, b}, {3, 1});
  REQUIRE(m.components() == 2);
  CHECK(m.shares()[0] == Approx(0.75));
  // The weight of a platoon against the mixture's density, by hand.
  const int j[3] = {0, 5, 10};
  double qa = 1, qb = 1, pp = 1;
  for (int l = 1; l <= 3; ++l) {
    qa *= a.probability(l, j[l - 1]);
    qb *= b.probability(l, j[l - 1]);
    pp *= p.probabilities()[static_cast<std::size_t>(j[l - 1])];
  }
  CHECK(m.platoon_weight(j) == Approx(pp / (0.75 * qa + 0.25 * qb)).epsilon(1e-12));
  // One component is the product proposal: the same weight as the product of its ratios.
  CHECK(Proposal::mixture({a}, {1}).platoon_weight(j) == a.platoon_weight(j));
  // Draws: follower 1 carries the platoon's weight, the others 1; the same on a second call;
  // both components are drawn in about their shares; E_q[w] = 1 (the weights average to 1).
  double mean_w = 0;
  int first = 0;
  const int n = 20000;
  for (std::uint64_t i = 0; i < static_cast<std::uint64_t>(n); ++i) {
    int idx[3];
    double w = 1;
    for (int l = 1; l <= 3; ++l) {
      const ProposalDraw d = m.draw(11, i, l), again = m.draw(11, i, l);
      CHECK(d.index == again.index);
      if (l > 1) CHECK(d.weight == 1.0);
      idx[l - 1] = d.index;
      w *= d.weight;
    }
    CHECK(w == m.platoon_weight(idx));
    mean_w += w / n;
    first += idx[1] == 0 ? 1 : 0;  // follower 2 on the weakest brake: mostly component a
  }
  CHECK(mean_w == Approx(1).epsilon(0.05));
  CHECK(static_cast<double>(first) / n ==
        Approx(0.75 * (0.2 * p.probabilities()[0] + 0.8) + 0.25 * 0.2 * p.probabilities()[0])
            .epsilon(0.05));
  // The bound on the weights holds for every platoon.
  CHECK(std::log2(m.platoon_weight(j)) <= m.max_log2_weight() + 1e-9);
}
