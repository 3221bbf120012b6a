// The closed-form region of Fig. 4 against hand-computed constants (docs/MODEL.md) and its polygon.

#include "stability/string_stability_region.h"

#include <catch2/catch.hpp>

using namespace platoon;

TEST_CASE("region constants for r = 1 at the paper's ka, hw, tau0", "[stability]") {
  const StabilityRegion s = admissible_region(1, 0.2, 0.86, 0.5);
  CHECK(s.kta == Approx(0.2));
  CHECK(s.htw == Approx(0.86));
  CHECK(s.a1 == Approx(0.96));                 // (1 - 0.04) / (2 * 0.5)
  CHECK(s.b1 == Approx(0.96 / 0.86));          // 1.11628
  CHECK(s.a2 == Approx(0.8 / 0.86));           // 0.93023
  CHECK(s.b2 == Approx(1.6 / (0.86 * 0.86)));  // 2.16333
  CHECK(s.nonempty);
}

TEST_CASE("the paper's point is barely inside for r = 1 and outside for r = 2, 3, 4",
          "[stability]") {
  const StabilityRegion s1 = admissible_region(1, 0.2, 0.86, 0.5);
  const RegionMargins m = region_margins(s1, 0.92, 0.03);
  CHECK(m.lhs1 == Approx(0.92 / 0.96 + 0.03 * 0.86 / 0.96).epsilon(1e-12));
  CHECK(m.lhs1 == Approx(0.985).margin(5e-4));  // docs/MODEL.md: 0.985 <= 1
  CHECK(m.lhs2 == Approx(1.003).margin(5e-4));  // docs/MODEL.md: 1.003 >= 1
  CHECK(inside(s1, 0.92, 0.03));
  CHECK(inside_region(1, 0.2, 0.92, 0.03, 0.86, 0.5));
  for (int r : {2, 3, 4}) {
    INFO("r = " << r);
    const StabilityRegion s = admissible_region(r, 0.2, 0.86, 0.5);
    CHECK(s.nonempty);
    CHECK_FALSE(inside(s, 0.92, 0.03));
    CHECK(region_margins(s, 0.92, 0.03).lhs1 > 1.0);  // it is the first line that excludes it
  }
}

TEST_CASE("non-emptiness is htw > 2 tau0 / (1 + kta), i.e. a1 > a2", "[stability]") {
  // r = 1, ka = 0.2, tau0 = 0.5: the bound is hw > 1 / 1.2 = 0.8333 s.
  CHECK(admissible_region(1, 0.2, 0.84, 0.5).nonempty);
  CHECK_FALSE(admissible_region(1, 0.2, 0.83, 0.5).nonempty);
  CHECK(region_polygon(admissible_region(1, 0.2, 0.83, 0.5)).empty());
  CHECK_FALSE(inside_region(1, 0.2, 0.92, 0.03, 0.83, 0.5));
  for (double hw : {0.5, 0.8, 0.8333, 0.834, 0.9, 1.5})
    for (int r : {1, 2, 3, 4}) {
      const StabilityRegion s = admissible_region(r, 0.2, hw, 0.5);
      INFO("r = " << r << ", hw = " << hw);
      CHECK(s.nonempty == (s.a1 > s.a2));
      CHECK(s.nonempty == (s.htw > 4 * 0.5 / ((1 + r) * (1 + r * 0.2))));  // the paper's form
    }
  // kta must lie in (0, 1): r ka = 1 empties the region.
  CHECK_FALSE(admissible_region(5, 0.2, 0.86, 0.5).nonempty);
  CHECK_FALSE(admissible_region(2, 0.6, 0.86, 0.5).nonempty);
}

TEST_CASE("the polygon's vertices satisfy both inequalities and it has area", "[stability]") {
  for (int r : {1, 2, 3, 4}) {
    INFO("r = " << r);
    const StabilityRegion s = admissible_region(r, 0.2, 0.86, 0.5);
    const auto poly = region_polygon(s);
    REQUIRE(poly.size() >= 3);
    double area2 = 0, cx = 0, cy = 0;
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const auto& p = poly[i];
      const auto& q = poly[(i + 1) % poly.size()];
      area2 += p[0] * q[1] - q[0] * p[1];
      cx += p[0] / static_cast<double>(poly.size());
      cy += p[1] / static_cast<double>(poly.size());
      const RegionMargins m = region_margins(s, p[0], p[1]);
      CHECK(p[0] >= 0);
      CHECK(p[1] >= 0);
      CHECK(m.lhs1 <= 1 + 1e-12);
      CHECK(m.lhs2 >= 1 - 1e-12);
    }
    CHECK(area2 > 0);  // counter-clockwise
    CHECK(inside(s, cx, cy));
  }
  // r = 1: the lines cross inside the quadrant, so the region is the triangle
  // (a2, 0), (a1, 0) and the crossing.
  const auto p1 = region_polygon(admissible_region(1, 0.2, 0.86, 0.5));
  REQUIRE(p1.size() == 3);
  CHECK(p1[0][0] == Approx(0.8 / 0.86));
  CHECK(p1[1][0] == Approx(0.96));
}

TEST_CASE("inside rejects negative gains and the exact set contains the region", "[stability]") {
  const StabilityRegion s = admissible_region(1, 0.2, 0.86, 0.5);
  CHECK_FALSE(inside(s, -0.1, 0.03));
  CHECK_FALSE(inside(s, 0.95, -0.001));
  for (int r : {1, 2, 3, 4}) {
    const StabilityRegion t = admissible_region(r, 0.2, 0.86, 0.5);
    for (int i = 1; i < 40; ++i)
      for (int j = 1; j < 40; ++j) {
        const double kv = 1.2 * t.a1 / r * i / 40, kp = 1.2 * t.b2 / r * j / 40;
        if (inside(t, kv, kp)) CHECK(inside_exact(t, kv, kp));
      }
  }
}
