#pragma once
//! One time step of a vehicle's dynamics x' = v, v' = a, tau a' = ubar - a (the paper's eq. 1).
//!
//! Two schemes, chosen once per batch:
//!  - paper (eq. 9): x += v h; v += a h; a += h/6 (k1 + 2 k2 + 2 k3 + k4), RK4 on the lag with
//!    ubar held over the step, the position and speed by explicit Euler from the old values;
//!  - exact: the exact solution over one step with ubar held (zero-order hold).
//! A vehicle without lag (the uncoordinated baseline, the paper's leader) has a = ubar.
//! The functions are inline and branch-free so the kernel can run them across SIMD lanes.

#include <cmath>

#include "core/inline.h"
#include "model/scenario.h"

namespace platoon {

//! The constants of one step, computed once per batch from (h, tau).
struct StepConstants {
  double h = 0, half_h = 0, sixth_h = 0, half_h2 = 0;
  double inv_tau = 0;
  double rk4_gain = 0;  //!< z - z^2/2 + z^3/6 - z^4/24, z = h/tau: the paper's RK4 in closed form
  double decay = 0;     //!< e^{-h/tau}
  double v_gain = 0;    //!< tau (1 - e^{-h/tau})
  double x_gain = 0;    //!< tau (h - tau (1 - e^{-h/tau}))

  static StepConstants make(double h_s, double tau_s) {
    StepConstants c;
    c.h = h_s;
    c.half_h = 0.5 * h_s;
    c.sixth_h = h_s / 6.0;
    c.half_h2 = 0.5 * h_s * h_s;
    c.inv_tau = 1.0 / tau_s;
    const double z = h_s / tau_s;
    c.rk4_gain = z * (1.0 - z * (0.5 - z * (1.0 / 6.0 - z / 24.0)));
    const double one_minus_decay = -std::expm1(-h_s / tau_s);
    c.decay = 1.0 - one_minus_decay;
    c.v_gain = tau_s * one_minus_decay;
    c.x_gain = tau_s * (h_s - tau_s * one_minus_decay);
    return c;
  }
};

//! The paper's step of a lagged vehicle under a held command ub.
PLATOON_INLINE void lag_step_paper(const StepConstants& c, double x, double v, double a, double ub,
                           double& x_new, double& v_new, double& a_new) {
  const double k1 = (ub - a) * c.inv_tau;
  const double k2 = (ub - (a + c.half_h * k1)) * c.inv_tau;
  const double k3 = (ub - (a + c.half_h * k2)) * c.inv_tau;
  const double k4 = (ub - (a + c.h * k3)) * c.inv_tau;
  x_new = x + v * c.h;
  v_new = v + a * c.h;
  a_new = a + c.sixth_h * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

//! The same step as lag_step_paper in closed form: RK4 on the linear lag with ub held is
//! a' = a + (ub - a)(z - z^2/2 + z^3/6 - z^4/24). Equal in exact arithmetic, a few ulps apart in
//! floating point, and four operations instead of twenty: what the batch kernel runs. The
//! reference keeps the literal k1..k4, and the tests hold the two together. The first form takes
//! the gain apart (a vehicle's own tau_i, in the kernel's lanes).
PLATOON_INLINE void lag_step_paper_closed_form(double h, double rk4_gain, double x, double v,
                                               double a, double ub, double& x_new, double& v_new,
                                               double& a_new) {
  x_new = x + v * h;
  v_new = v + a * h;
  a_new = a + (ub - a) * rk4_gain;
}
PLATOON_INLINE void lag_step_paper_closed_form(const StepConstants& c, double x, double v, double a,
                                               double ub, double& x_new, double& v_new, double& a_new) {
  lag_step_paper_closed_form(c.h, c.rk4_gain, x, v, a, ub, x_new, v_new, a_new);
}

//! The exact (zero-order-hold) step of a lagged vehicle under a held command ub.
//! The same with the lag's constants given apart (a vehicle's own tau_i, in the kernel's lanes).
PLATOON_INLINE void lag_step_exact(double h, double half_h2, double decay, double v_gain,
                                   double x_gain, double x, double v, double a, double ub,
                                   double& x_new, double& v_new, double& a_new) {
  const double da = a - ub;
  x_new = x + v * h + ub * half_h2 + da * x_gain;
  v_new = v + ub * h + da * v_gain;
  a_new = ub + da * decay;
}
PLATOON_INLINE void lag_step_exact(const StepConstants& c, double x, double v, double a, double ub,
                           double& x_new, double& v_new, double& a_new) {
  lag_step_exact(c.h, c.half_h2, c.decay, c.v_gain, c.x_gain, x, v, a, ub, x_new, v_new, a_new);
}

//! One step of a vehicle without lag whose acceleration is ub over the step.
PLATOON_INLINE void direct_step(Integrator scheme, const StepConstants& c, double x, double v, double ub,
                        double& x_new, double& v_new) {
  x_new = scheme == Integrator::paper ? x + v * c.h : x + v * c.h + ub * c.half_h2;
  v_new = v + ub * c.h;
}

//! Dispatch on the scheme for a lagged vehicle (the kernel instead fixes the scheme at compile time).
PLATOON_INLINE void lag_step(Integrator scheme, const StepConstants& c, double x, double v, double a,
                     double ub, double& x_new, double& v_new, double& a_new) {
  if (scheme == Integrator::paper)
    lag_step_paper(c, x, v, a, ub, x_new, v_new, a_new);
  else
    lag_step_exact(c, x, v, a, ub, x_new, v_new, a_new);
}

}  // namespace platoon
