#pragma once
//! The per-lane physics of the kernel's step body, written once and templated on the value type:
//! double or float, or a GCC vector of them (kernel/lane_vector.inc), the lanes the one step body
//! moves (kernel/step_body.inc, kernel/law_lanes.inc). Comparisons give a bool or a lane mask, and
//! `mask ? a : b` selects lane by lane, so each function does per lane exactly the operations of
//! the scalar formulas of model/vehicle_dynamics.h and model/control_law.h, in the same order,
//! whatever V is: every Plan and ISA gets the same bits from them (-ffp-contract=off). The scalar
//! reference (kernel/reference.cpp) does not use them: it is the oracle they are tested against.
//!
//! Position: double moves absolute positions, x_new = x + v h + ...; float (the gap form) moves
//! gaps and needs only the displacement, v h + ... (Absolute = false, x unused), so that both get
//! their own formula's exact operations.
//! Constants (h, gains, D0) are S: the scalar of V (the same for every lane) or V itself (a
//! lane's own, e.g. the measured feeds' per-vehicle lag gains).

#include <type_traits>

#include "core/inline.h"
#include "model/scenario.h"

namespace platoon {
namespace lane {

//! A gate that is always open (see stop_follower): on the ideal feed followers_stop_at_rest is a
//! template parameter (Plan::stop), on a measured feed a mask the same in every lane
//! (Consts::stop).
struct Open {};

template <class G, class M>
PLATOON_INLINE auto gated(G gate, M m) {
  if constexpr (std::is_same_v<G, Open>)
    return m;
  else
    return gate & m;
}

//! x + dx (Absolute) or dx alone (the displacement, for the gap form).
template <bool Absolute, class V>
PLATOON_INLINE V moved(V x, V dx) {
  if constexpr (Absolute)
    return x + dx;
  else
    return dx;
}

//! One step of a lagged vehicle under the held command ub (model/vehicle_dynamics.h): paper,
//! lag_step_paper_closed_form (g0 = rk4_gain); exact, lag_step_exact (g0 = decay, g1 = v_gain,
//! g2 = x_gain). xn is the new position (Absolute) or the displacement.
template <Integrator I, bool Absolute, class V, class S, class G>
PLATOON_INLINE void lag_step(S h, S half_h2, G g0, G g1, G g2, V x, V v, V a, V ub, V& xn, V& vn,
                             V& an) {
  if constexpr (I == Integrator::paper) {
    (void)half_h2, (void)g1, (void)g2;
    xn = moved<Absolute>(x, v * h);
    vn = v + a * h;
    an = a + (ub - a) * g0;
  } else {
    const V da = a - ub;
    xn = moved<Absolute>(x, v * h) + ub * half_h2 + da * g2;
    vn = v + ub * h + da * g1;
    an = ub + da * g0;
  }
}

//! One step of a vehicle without lag under the acceleration ub (direct_step).
template <Integrator I, bool Absolute, class V, class S>
PLATOON_INLINE void direct_step(S h, S half_h2, V x, V v, V ub, V& xn, V& vn) {
  if constexpr (I == Integrator::paper) {
    (void)half_h2;
    xn = moved<Absolute>(x, v * h);
  } else {
    xn = moved<Absolute>(x, v * h) + ub * half_h2;
  }
  vn = v + ub * h;
}

//! ControlLaw::term: the law's term for a predecessor at (x_p, v_p, a_p), spacing dq, headway
//! qhw.
template <class V, class S>
PLATOON_INLINE V law_term(S ka, S kv, S kp, S dq, S qhw, V x, V v, V x_p, V v_p, V a_p) {
  return ka * a_p - kv * (v - v_p) - kp * (x - x_p + dq + qhw * v);
}

//! The law with M predecessor terms regrouped (the ideal feed, kernel/law_lanes.inc):
//!   ka sum a_p + kv sum v_p + kp sum (x_p - x) - v_gain v - offset,
//! with v_gain = M kv + kp sum q hw and offset = kp sum d q: the term-by-term sum in another order
//! (a few ulps from it), fewer operations.
template <class V, class S>
PLATOON_INLINE V regrouped_law(S ka, S kv, S kp, V sum_a, V sum_v, V sum_to_pred, S v_gain, V v,
                               S offset) {
  return ka * sum_a + kv * sum_v + kp * sum_to_pred - v_gain * v - offset;
}

//! saturate(): clamp(u, -D, +D) as max then min.
template <class V>
PLATOON_INLINE V saturate(V u, V D) {
  const V floor = -D;
  const V above_floor = u > floor ? u : floor;
  return above_floor < D ? above_floor : D;
}

//! followers_stop_at_rest (where the gate is open): a follower at rest under a braking command
//! stays where it is, and one whose speed would turn negative stops (v = a = 0). x: its position
//! (Absolute) or 0 (the displacement form).
template <class V, class G>
PLATOON_INLINE void stop_follower(G gate, V x, V v, V ub, V& xn, V& vn, V& an) {
  const V zero{};
  const auto at_rest = gated(gate, (v <= zero) & (ub <= zero));
  const auto stops = at_rest | gated(gate, vn < zero);
  xn = at_rest ? x : xn;
  vn = stops ? zero : vn;
  an = stops ? zero : an;
}

//! The leader's step (model/dynamics/leader_stage.h): a = its profile until at rest (the paper:
//! -D0), or the profile through the lag (leader_lag, constants as lag_step's), held at rest once
//! its speed reaches 0. `now` is the profile at this step (the lag's command), `next` at the next
//! (the acceleration after a step without the lag); the paper's are both -D0.
template <Integrator I, bool LeaderLag, bool Absolute, class V, class S>
PLATOON_INLINE void leader_step(S h, S half_h2, S g0, S g1, S g2, V now, V next, V x, V v, V a,
                                V& xn, V& vn, V& an) {
  const V zero{};
  if constexpr (!LeaderLag) {
    (void)g0, (void)g1, (void)g2, (void)now;
    direct_step<I, Absolute>(h, half_h2, x, v, a, xn, vn);
    vn = zero < vn ? vn : zero;  // max(0, v + a h)
    an = vn > zero ? next : zero;
  } else {
    (void)next;
    lag_step<I, Absolute>(h, half_h2, g0, g1, g2, x, v, a, now, xn, vn, an);
    const auto at_rest = v <= zero;
    const auto stops = at_rest | (vn <= zero);
    xn = at_rest ? x : xn;
    vn = stops ? zero : vn;
    an = stops ? zero : an;
  }
}

//! ControlLaw::measured_term: a term from measured quantities, own speed v, gap = x_pred - x,
//! rel = v_pred - v, a_pred.
template <class V, class S>
PLATOON_INLINE V measured_term(S ka, S kv, S kp, S dq, S qhw, V v, V gap, V rel, V a_pred) {
  return ka * a_pred - kv * (-rel) - kp * ((-gap) + dq + qhw * v);
}

//! Freezing: a vehicle in a collision (its own pair or the one behind) keeps its position and
//! stops (x: its position, or 0 in the displacement form).
template <class V, class M>
PLATOON_INLINE void freeze(M frozen, V x, V& xn, V& vn, V& an) {
  const V zero{};
  xn = frozen ? x : xn;
  vn = frozen ? zero : vn;
  an = frozen ? zero : an;
}

//! Whether the pair behind a vehicle hit in this step: the follower behind (not yet in a
//! collision, cs_behind 0) reached the vehicle's new position.
template <class V>
PLATOON_INLINE auto hits(V cs_behind, V x_behind, V x_new) {
  return (cs_behind == V{}) & (x_behind >= x_new);
}

//! A first hit of a pair after the step ending at step count step1: CS, RV (the follower's speed
//! minus its predecessor's) and CT; RV and CT were 0 until then, so adding is setting.
template <class V, class S>
PLATOON_INLINE void record_hit(V x, V x_ahead, V v, V v_ahead, S step1, V& cs, V& rv, V& ct) {
  const V zero{};
  const auto hit = (cs == zero) & (x >= x_ahead);
  cs = cs + (hit ? zero + 1 : zero);
  rv = rv + (hit ? v - v_ahead : zero);
  ct = ct + (hit ? zero + step1 : zero);
}

}  // namespace lane
}  // namespace platoon
