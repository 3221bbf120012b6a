#include "model/control_law.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

#include "kernel/reference.h"

using namespace platoon;

TEST_CASE("one term of the law, by hand", "[control_law]") {
  // ka a_p - kv (v - v_p) - kp (x - x_p + d q + q hw v) with q = 2, d = 4, hw = 0.86:
  // 0.2*(-3) - 0.92*(20 - 18) - 0.03*(-50 - (-10) + 8 + 2*0.86*20) = -0.6 - 1.84 - 0.03*2.4 = -2.512
  const double t = ControlLaw::term(0.2, 0.92, 0.03, 4.0 * 2, 2 * 0.86, -50, 20, -10, 18, -3);
  CHECK(t == Approx(-2.512).epsilon(1e-14));
}

TEST_CASE("saturation clamps both ways and passes through inside", "[control_law]") {
  CHECK(saturate(-12.0, 7.25) == -7.25);
  CHECK(saturate(9.0, 7.25) == 7.25);
  CHECK(saturate(-3.5, 7.25) == -3.5);
  CHECK(saturate(7.25, 7.25) == 7.25);
}

TEST_CASE("followers with fewer than r predecessors use all they have", "[control_law]") {
  Scenario s;
  s.r = 3;
  CHECK(s.terms_for(1) == 1);
  CHECK(s.terms_for(2) == 2);
  CHECK(s.terms_for(3) == 3);
  CHECK(s.terms_for(7) == 3);
  s.coordination = Coordination::none;
  CHECK(s.terms_for(5) == 0);
}

TEST_CASE("the first step of the reference applies the law to follower 2 with r = 3", "[control_law]") {
  // At k = 0 every follower is at its spacing with v = v0 and a = 0; the leader has a = -D0.
  // Follower 1: ka*(-D0) - kp*(x1 - x0 + d + hw v0) = ka*(-D0) (spacing error 0), so u1 = -0.2 D0.
  // Follower 2 with r = 3 uses q = 1 (vehicle 1) and q = 2 (the leader): both spacing errors are 0,
  // relative speeds 0, a_1 = 0: u2 = ka * a_0 = -0.2 D0. After one paper step a2 = u2 (1 - e_4(z)).
  Scenario s;
  s.followers = 3;
  s.r = 3;
  s.d_m = 2;
  s.T_s = 0.01;
  const double D0 = 8.0;
  std::vector<double> a_after;
  reference_platoon(s, D0, {9.75, 9.75, 9.75},
                    [&](std::int64_t, const auto&, const auto&, const auto& a) { a_after = a; });
  const double z = s.h_s / s.tau_s;
  const double factor = 1 - (1 - z + z * z / 2 - z * z * z / 6 + z * z * z * z / 24);
  CHECK(a_after[1] == Approx(-0.2 * D0 * factor).epsilon(1e-12));
  CHECK(a_after[2] == Approx(-0.2 * D0 * factor).epsilon(1e-12));
  CHECK(a_after[3] == Approx(-0.2 * D0 * factor).epsilon(1e-12));  // q = 3 reaches the leader
  // With r = 1 only follower 1 hears the leader: 2 and 3 see nothing at the first step.
  s.r = 1;
  reference_platoon(s, D0, {9.75, 9.75, 9.75},
                    [&](std::int64_t, const auto&, const auto&, const auto& a) { a_after = a; });
  CHECK(a_after[1] == Approx(-0.2 * D0 * factor).epsilon(1e-12));
  CHECK(a_after[2] == 0.0);
  CHECK(a_after[3] == 0.0);
}

TEST_CASE("the measured form of a term has the state form's bits when it measures the truth",
          "[control_law]") {
  // gap = x_p - x and rel = v_p - v: their negations are exactly x - x_p and v - v_p.
  double worst = 0;
  for (int n = 0; n < 20000; ++n) {
    const double x = -1000.0 + 0.37 * n, v = 25.0 - 0.0011 * n, x_p = x + 3.0 + 0.013 * (n % 97),
                 v_p = v + 0.5 - 0.01 * (n % 101), a_p = -9.0 + 0.001 * n;
    const double state = ControlLaw::term(0.2, 0.92, 0.03, 4.0 * 2, 2 * 0.86, x, v, x_p, v_p, a_p);
    const double measured =
        ControlLaw::measured_term(0.2, 0.92, 0.03, 4.0 * 2, 2 * 0.86, v, x_p - x, v_p - v, a_p);
    REQUIRE(state == measured);
    worst = std::max(worst, std::abs(state - measured));
  }
  CHECK(worst == 0.0);
}

TEST_CASE("the masked term: the ACC fallback without ka, nothing when unavailable",
          "[control_law]") {
  const double full = ControlLaw::masked_term(0.2, 0.92, 0.03, 8, 1.72, 20, 40, -2, -3, true, true);
  const double acc = ControlLaw::masked_term(0.2, 0.92, 0.03, 8, 1.72, 20, 40, -2, -3, true, false);
  const double none =
      ControlLaw::masked_term(0.2, 0.92, 0.03, 8, 1.72, 20, 40, -2, -3, false, false);
  // 0.2*(-3) - 0.92*2 - 0.03*(-40 + 8 + 34.4) = -0.6 - 1.84 - 0.072
  CHECK(full == Approx(-2.512).epsilon(1e-14));
  CHECK(acc == Approx(-1.912).epsilon(1e-14));
  CHECK(none == 0.0);
}
