#include <cmath>

#include <catch2/catch.hpp>

#include "model/vehicle_dynamics.h"

using namespace platoon;

TEST_CASE("the paper's RK4 lag step equals its closed form, the Taylor polynomial of e^{-z}", "[dynamics]") {
  const double h = 0.01, tau = 0.5, z = h / tau;
  const StepConstants c = StepConstants::make(h, tau);
  for (double a : {0.0, -3.0, 2.5})
    for (double ub : {-7.25, 0.0, 4.0}) {
      double xn, vn, an;
      lag_step_paper(c, 10.0, 25.0, a, ub, xn, vn, an);
      const double poly = 1 - z + z * z / 2 - z * z * z / 6 + z * z * z * z / 24;
      CHECK(an == Approx(ub + (a - ub) * poly).margin(1e-14));
      CHECK(xn == 10.0 + 25.0 * h);  // Euler from the old speed
      CHECK(vn == 25.0 + a * h);     // Euler from the old acceleration
    }
}

TEST_CASE("the exact step composes to the analytic solution of the lag under a held command", "[dynamics]") {
  const double h = 0.01, tau = 0.5, ub = -6.0;
  const double x0 = -30.0, v0 = 25.0, a0 = 1.0;
  const StepConstants c = StepConstants::make(h, tau);
  double x = x0, v = v0, a = a0;
  const int K = 300;
  for (int k = 0; k < K; ++k) {
    double xn, vn, an;
    lag_step_exact(c, x, v, a, ub, xn, vn, an);
    x = xn;
    v = vn;
    a = an;
  }
  const double t = K * h, e = std::exp(-t / tau);
  const double a_exact = ub + (a0 - ub) * e;
  const double v_exact = v0 + ub * t + (a0 - ub) * tau * (1 - e);
  const double x_exact = x0 + v0 * t + ub * t * t / 2 + (a0 - ub) * tau * (t - tau * (1 - e));
  CHECK(a == Approx(a_exact).epsilon(1e-11));
  CHECK(v == Approx(v_exact).epsilon(1e-11));
  CHECK(x == Approx(x_exact).epsilon(1e-11));
}

TEST_CASE("a vehicle without lag: Euler under the paper scheme, exact under the exact one", "[dynamics]") {
  const StepConstants c = StepConstants::make(0.1, 0.5);
  double xn, vn;
  direct_step(Integrator::paper, c, 0.0, 10.0, -5.0, xn, vn);
  CHECK(xn == Approx(1.0));
  CHECK(vn == Approx(9.5));
  direct_step(Integrator::exact, c, 0.0, 10.0, -5.0, xn, vn);
  CHECK(xn == Approx(1.0 - 0.025));
  CHECK(vn == Approx(9.5));
}
