#pragma once
//! The CACC / CACC+ control law (the paper's eq. 3 and its discretisation, eq. 10-11).
//!
//! u_i = sum over q = 1..min(r, i) of
//!       ka a_{i-q} - kv (v_i - v_{i-q}) - kp (x_i - x_{i-q} + d q + q hw v_i),
//! then saturated: ubar_i = clamp(u_i, -D_i, +D_i) (eq. 6). The sum is built term by term by the
//! caller, so the scalar reference and the vectorised kernel evaluate the same operations in the
//! same order and agree bit for bit.

#include "core/inline.h"

namespace platoon {

//! The gains and spacing policy, with each term's constants precomputed once per batch.
struct ControlLaw {
  double ka, kv, kp;
  double d_m, hw_s;

  //! Term q of follower i's command, from its own state and that of predecessor i - q.
  //! `dq` = d q and `qhw` = q hw are passed in precomputed (spacing_of(q), headway_of(q)).
  static PLATOON_INLINE double term(double ka, double kv, double kp, double dq, double qhw, double x,
                            double v, double x_pred, double v_pred, double a_pred) {
    return ka * a_pred - kv * (v - v_pred) - kp * (x - x_pred + dq + qhw * v);
  }
  double spacing_of(int q) const { return d_m * q; }
  double headway_of(int q) const { return q * hw_s; }
};

//! Actuator saturation at the vehicle's capability D (eq. 6): clamp(u, -D, +D).
//! Written as max then min so that it compiles to two instructions (maxpd, minpd) across lanes.
PLATOON_INLINE double saturate(double u, double D) {
  const double above_floor = u > -D ? u : -D;
  return above_floor < D ? above_floor : D;
}

}  // namespace platoon
