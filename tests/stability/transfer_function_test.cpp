// The closed form of Fig. 4 against the numerical sup of |r H(jw)| over w and tau in (0, tau0].
//
// What holds (and is asserted): the region is SUFFICIENT (inside => max |rH| <= 1); its second
// inequality is also NECESSARY (it is the low-frequency limit: violating it gives |rH| > 1 at
// small w), while its first is NOT necessary: many points beyond the first line pass. The exact
// condition (inside_exact) matches the numerical verdict.

#include "stability/transfer_function.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

#include "stability/string_stability_region.h"

using namespace platoon;

namespace {
constexpr double kKa = 0.2, kHw = 0.86, kTau0 = 0.5, kTol = 1e-9;
RhGrid test_grid() {
  RhGrid g;
  g.n_w = 1500;
  g.n_tau = 10;
  return g;
}
bool numeric_pass(const RhPeak& p) {
  return p.hurwitz && p.max_rh <= 1 + kTol;
}
}  // namespace

TEST_CASE("r H(0) = 1 and H matches its definition at one frequency", "[stability]") {
  const ControllerGains g{2, kKa, 0.5, 0.1, kHw};
  CHECK(std::abs(rh_at(g, 0.5, 0.0)) == Approx(1.0).epsilon(1e-15));
  const std::complex<double> s(0, 1.3);
  const double gamma = 2 * 0.5 + 2 * 0.1 * 3 * kHw / 2;
  const auto h = (kKa * s * s + 0.5 * s + 0.1) / (0.5 * s * s * s + s * s + gamma * s + 2 * 0.1);
  CHECK(std::abs(rh_at(g, 0.5, 1.3) - 2.0 * h) < 1e-14);
  CHECK(dh_hurwitz(g, 0.5));
  CHECK_FALSE(dh_hurwitz(ControllerGains{1, kKa, 0.0, 1.0, 0.0}, 0.5));  // gamma = 0
}

TEST_CASE("the paper's point: |rH| <= 1 for r = 1, > 1 for r = 2, 3, 4", "[stability]") {
  const RhPeak p1 = max_rh(1, kKa, 0.92, 0.03, kHw, kTau0);
  CHECK(p1.hurwitz);
  CHECK(p1.max_rh <= 1 + kTol);
  CHECK(p1.max_rh >= 1 - 1e-15);  // the supremum is attained at w -> 0
  for (int r : {2, 3, 4}) {
    INFO("r = " << r);
    const RhPeak p = max_rh(r, kKa, 0.92, 0.03, kHw, kTau0);
    CHECK(p.max_rh > 1.1);            // 1.159, 1.388, 1.613: well outside
    CHECK(p.tau_s == Approx(kTau0));  // the worst lag is the largest one
  }
}

TEST_CASE("closed form vs numerical check on a grid per r", "[stability]") {
  const RhGrid grid = test_grid();
  for (int r : {1, 2, 3, 4}) {
    INFO("r = " << r);
    const StabilityRegion s = admissible_region(r, kKa, kHw, kTau0);
    REQUIRE(s.nonempty);
    // Two boxes: one from the origin to 1.3 times the lines' largest intercepts, and the
    // region's bounding box padded by half its size (the r = 1 region is a thin sliver).
    const auto poly = region_polygon(s);
    REQUIRE(poly.size() >= 3);
    double bv0 = poly[0][0], bv1 = bv0, bp0 = poly[0][1], bp1 = bp0;
    for (const auto& v : poly) {
      bv0 = std::min(bv0, v[0]);
      bv1 = std::max(bv1, v[0]);
      bp0 = std::min(bp0, v[1]);
      bp1 = std::max(bp1, v[1]);
    }
    const double pv = (bv1 - bv0) / 2, pp = (bp1 - bp0) / 2;
    struct Box {
      double kv0, kv1, kp0, kp1;
    };
    const Box boxes[] = {{0, 1.3 * s.a1 / r, 0, 1.3 * std::max(s.b1, s.b2) / r},
                         {std::max(0.0, bv0 - pv), bv1 + pv, std::max(0.0, bp0 - pp), bp1 + pp}};
    int n_inside = 0, n_beyond_line1_pass = 0, n_below_line2 = 0;
    const int n = 24;
    for (const Box& b : boxes)
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          const double kv = b.kv0 + (b.kv1 - b.kv0) * (i + 0.5) / n;
          const double kp = b.kp0 + (b.kp1 - b.kp0) * (j + 0.5) / n;
          const RegionMargins m = region_margins(s, kv, kp);
          const RhPeak pk = max_rh(ControllerGains{r, kKa, kv, kp, kHw}, kTau0, grid);
          INFO("kv = " << kv << ", kp = " << kp << ", lhs1 = " << m.lhs1 << ", lhs2 = " << m.lhs2
                       << ", max|rH| = " << pk.max_rh);
          if (inside(s, kv, kp)) {  // sufficiency
            ++n_inside;
            CHECK(pk.hurwitz);
            CHECK(pk.max_rh <= 1 + kTol);
          }
          if (m.lhs2 < 1 - 1e-3) {  // necessity of the second inequality
            ++n_below_line2;
            CHECK(pk.max_rh > 1 + kTol);
          }
          if (m.lhs1 > 1 + 1e-3 && m.lhs2 >= 1 && numeric_pass(pk)) ++n_beyond_line1_pass;
          // The exact condition agrees with the numerical verdict everywhere on these grids.
          CHECK(inside_exact(s, kv, kp) == numeric_pass(pk));
        }
    CHECK(n_inside > 0);
    CHECK(n_below_line2 > 0);
    // The first inequality is only sufficient: points beyond it still have ||rH|| <= 1.
    CHECK(n_beyond_line1_pass > 0);
  }
}

TEST_CASE("beyond the first line by a margin along the second line, |rH| > 1", "[stability]") {
  // On the second line C = 0, so there the exact condition reduces to the first inequality:
  // the corner where the two lines meet is sharp.
  for (int r : {1, 2}) {
    INFO("r = " << r);
    const StabilityRegion s = admissible_region(r, kKa, kHw, kTau0);
    const auto poly = region_polygon(s);
    REQUIRE(poly.size() == 3);  // (a2/r, 0), (a1/r, 0) and the crossing of the two lines
    // From the crossing, move along the second line away from the region by 5% of its length.
    const auto& c = poly[2];
    const double dir_kv = c[0] - poly[0][0], dir_kp = c[1] - poly[0][1];
    const double kv = c[0] + 0.05 * dir_kv, kp = c[1] + 0.05 * dir_kp;
    const RegionMargins m = region_margins(s, kv, kp);
    CHECK(m.lhs2 == Approx(1.0).epsilon(1e-9));
    CHECK(m.lhs1 > 1.0);
    CHECK(max_rh(r, kKa, kv, kp, kHw, kTau0).max_rh > 1 + kTol);  // 1 + 4.7e-7 for r = 1
    // and 5% back inside along the same line passes.
    const double kv_in = c[0] - 0.05 * dir_kv, kp_in = c[1] - 0.05 * dir_kp;
    CHECK(max_rh(r, kKa, kv_in, kp_in, kHw, kTau0).max_rh <= 1 + kTol);
  }
}
