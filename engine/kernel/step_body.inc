// The kernel's one step body: every vehicle of a block of lanes moved one step, for every Plan
// (kernel/step_plan.inc): the paper's platoon (every stage at identity), what a follower knows
// (kernel/law_lanes.inc) and how vehicles brake (model/dynamics/stages.h), in double or float.
// Included inside the kernel_<isa>.cpp files; the drivers that run it over a batch are
// kernel/block_driver.inc.
//
// One step moves the followers back to front, then the leader, one vector per vehicle: follower i
// reads its predecessors' step-k state, still in place because they move after it (a Jacobi
// update without a copy), and the values it shares with the vehicle behind (its new position or
// gap, displacement and collision flag) stay in registers. Per follower, in the reference's order
// (kernel/reference.cpp): the law's command (law_lanes.inc), saturation, the overrides, the dead
// time and the lag (model/dynamics/actuator_stage.h, the
// lag lane::lag_step), stopping, freezing, the collision check with the vehicle behind. Per lane
// it does exactly the scalar formulas' operations in the same order, with collisions, freezing
// and stopping as selects; every choice of the Plan is a template parameter fixed before the
// loops start.
//
// Positions: double moves absolute positions. Float (precision single) moves gaps, the gap form
// (docs/ARCHITECTURE.md, "Which kernel runs, and why"): follower i keeps its gap
// g_i = x_{i-1} - x_i, updated by the difference of the two displacements over the step, which the
// radar reads and the collision check tests (g <= 0); travels since t = 0 are kept only where a
// message carries a position (Plan::travel), and a V2V term's gap is then
// (x_p - x_i) + (origin_p - origin_i); on the direct feed it is the sum of the gaps between.
//
// Collisions are rare (at most one per pair and lane in K steps), so the step only ORs the hit
// condition into a mask; on the few steps where some lane hit, record_hits() writes CS, RV and CT
// from the state after the step (the same values the check saw).
#pragma once

#include <limits>

#include "kernel/law_lanes.inc"
#include "model/dynamics/stages.h"

namespace platoon {
namespace PLATOON_KERNEL_NS {
namespace {

//! What a vehicle hands to the one ahead of it within a step: its new position (double) or its
//! old gap and its displacement (float), and its CS flag (the pair behind the one ahead).
template <class V>
struct Behind {
  V x;   //!< double: the new position
  V gap; //!< float: the gap before this step
  V dx;  //!< float: the displacement over this step
  V cs;
};

//! Where the step is in each lane: the lockstep driver's one step k for every lane, or the slot
//! queue's per-lane step counts (the steps run before this one).
struct Lockstep {
  std::int64_t k;
  template <class M>
  PLATOON_INLINE M before(std::int64_t s, std::int64_t ahead = 0) const {
    return mask_of<M>(k + ahead < s);
  }
};
template <class V>
struct PerLane {
  V steps;
  template <class M>
  PLATOON_INLINE M before(std::int64_t s, std::int64_t ahead = 0) const {
    return steps + static_cast<double>(ahead) < static_cast<double>(s);
  }
};

//! The commands a dead time keeps for this step's vehicles (kernel/block_layout.h): the slot this
//! step writes and the ones it reads, D_car and D_truck steps ago.
struct DelaySlots {
  std::size_t now = 0, car = 0, truck = 0;
  static DelaySlots at(std::int64_t k, std::int64_t car_steps, std::int64_t truck_steps,
                       std::int64_t slots) {
    const auto mod = [slots](std::int64_t x) {
      return static_cast<std::size_t>(((x % slots) + slots) % slots);
    };
    return {mod(k), mod(k - car_steps), mod(k - truck_steps)};
  }
  //! The slots of the next step: each one on, modulo `slots` by a compare (the step's three
  //! divisions cost as much as the rest of a block's braking stages).
  void advance(std::int64_t slots) {
    const auto n = static_cast<std::size_t>(slots);
    now = now + 1 == n ? 0 : now + 1;
    car = car + 1 == n ? 0 : car + 1;
    truck = truck + 1 == n ? 0 : truck + 1;
  }
};

//! The block's buffers the body reads beside the records.
template <class T>
struct BodyBuffers {
  Feeds<T> feeds;
  T* delay;  //!< the dead time's commands [(slot * (N + 1) + i) * W]
  DelaySlots slots;
};

//! Moves follower i (record own) one step and checks the pair (i + 1, i) behind it. Mx > 0: the
//! law's terms, unrolled; Mx = -1: m terms; coordination none: Mx = 0.
template <class P, RadarRead RR, int Mx, class Clock>
PLATOON_INLINE void move_follower(const Consts<typename P::T>& c, const StepView& st,
                                  const Clock& clock, const Records<typename P::T, P::W>& b,
                                  const BodyBuffers<typename P::T>& buf, int i, int m,
                                  Behind<typename P::V>& behind, typename P::M& any) {
  using T = typename P::T;
  using V = typename P::V;
  using MV = typename P::M;
  constexpr bool G = P::gap_form;
  constexpr int W = P::W;
  T* own = b.rec(i);
  const V zero{};
  const V v = get(own, Field::v), cs = get(own, Field::cs);
  const V x = G ? (P::travel ? get(own, Field::x) : zero) : get(own, Field::x);
  const V gap = G ? get(own, Field::gap) : zero;
  const MV frozen = (cs != zero) | (behind.cs != zero);
  // x_moved: the position the step starts from, or (the gap form) 0, whose xn is the displacement.
  const V x_moved = G ? zero : x;
  V ub, xn, vn, an;
  MV triggered{};
  if constexpr (!P::coordinated) {
    // Full braking, no lag: from the end of the dead time on (the brakes stage), else at once.
    if constexpr (P::brakes) {
      const V truck = get(own, Field::truck);
      const MV braking = (truck != zero) ? ~clock.template before<MV>(c.dead_truck)
                                         : ~clock.template before<MV>(c.dead_car);
      ub = ActuatorStage::uncoordinated(braking, get(own, Field::D));
    } else {
      ub = -get(own, Field::D);
    }
    lane::direct_step<P::I, !G>(c.h, c.half_h2, x_moved, v, ub, xn, vn);
    an = ub;
  } else {
    LawOut<V> o;
    if constexpr (P::measured)
      o = measured_law<P, RR, Mx>(c, st, b, buf.feeds, i, m, x, v, gap);
    else
      o = ideal_law<P, Mx>(c, b, i, m, x, v, gap);
    ub = lane::saturate(o.command, get(own, Field::D));
    if constexpr (P::brakes) {
      // The override, latched (AebStage), then the dead time: the brakes act on the command of
      // D_i steps ago (0 before t = 0), this step's kept for later.
      triggered = get(own, Field::triggered) != zero;
      if (c.dynamics.aeb.on()) {
        const T ttc = static_cast<T>(c.dynamics.aeb.ttc_s);
        triggered = triggered | AebStage::triggers(ttc, o.radar_gap, o.radar_rel);
        put(own, Field::triggered, ones_where<V>(triggered));
      }
      ub = AebStage::command(triggered, ub, get(own, Field::D));
      const std::size_t N1 = static_cast<std::size_t>(c.N + 1);
      T* now = buf.delay + (buf.slots.now * N1 + static_cast<std::size_t>(i)) * W;
      store(now, ub);
      const V car = load(buf.delay + (buf.slots.car * N1 + static_cast<std::size_t>(i)) * W);
      if (c.dead_truck != c.dead_car) {
        const V truck = load(buf.delay + (buf.slots.truck * N1 + static_cast<std::size_t>(i)) * W);
        ub = get(own, Field::truck) != zero ? truck : car;
      } else {
        ub = car;
      }
    }
    const V a = get(own, Field::a);
    if constexpr (P::lane_lag) {
      const V g0 = get(own, Field::gain0);
      const V g1 = P::I == Integrator::exact ? get(own, Field::gain1) : g0;
      const V g2 = P::I == Integrator::exact ? get(own, Field::gain2) : g0;
      lane::lag_step<P::I, !G>(c.h, c.half_h2, g0, g1, g2, x_moved, v, a, ub, xn, vn, an);
    } else {
      lane::lag_step<P::I, !G>(c.h, c.half_h2, c.lag0, c.lag1, c.lag2, x_moved, v, a, ub, xn, vn,
                               an);
    }
  }
  if constexpr (P::stop)
    lane::stop_follower(lane::Open{}, x_moved, v, ub, xn, vn, an);
  else if constexpr (P::measured)
    lane::stop_follower(mask_of<MV>(c.stop), x_moved, v, ub, xn, vn, an);
  if constexpr (P::brakes && P::coordinated) AebStage::rest(triggered, x_moved, v, xn, vn, an);
  lane::freeze(frozen, x_moved, xn, vn, an);
  put(own, Field::v, vn);
  // Without coordination nobody reads a follower's acceleration (a = -D_i, no lag): not stored.
  if constexpr (P::coordinated) put(own, Field::a, an);
  if constexpr (!G) {
    put(own, Field::x, xn);
    any |= lane::hits(behind.cs, behind.x, xn);
    behind.x = xn;
  } else {
    if constexpr (P::travel) put(own, Field::x, x + xn);
    // The gap behind closes by this displacement less the one behind's: g += dx_i - dx_{i+1}.
    const V gap_behind = behind.gap + (xn - behind.dx);
    put(b.rec(i + 1), Field::gap, gap_behind);
    any |= lane::hits(behind.cs, zero, gap_behind);
    behind.gap = gap;
    behind.dx = xn;
  }
  behind.cs = cs;
}

//! Moves the leader one step (model/dynamics/leader_stage.h: its profile, through the lag with
//! leader_lag) and checks the pair (1, 0).
template <class P, bool LeaderLag, class Clock>
PLATOON_INLINE void move_leader(const Consts<typename P::T>& c, const Clock& clock,
                                const Records<typename P::T, P::W>& b,
                                const Behind<typename P::V>& behind, typename P::M& any) {
  using T = typename P::T;
  using V = typename P::V;
  using MV = typename P::M;
  constexpr bool G = P::gap_form;
  T* own = b.rec(0);
  const V zero{};
  const V v = get(own, Field::v), a = get(own, Field::a);
  const V x = G ? (P::travel ? get(own, Field::x) : zero) : get(own, Field::x);
  const V x_moved = G ? zero : x;
  // The profile now and at the next step: the paper's is -D0 throughout.
  V now = zero - c.D0, next = now;
  if (c.profiled) {
    now = get(own, Field::profile);
    const V command = LeaderStage::command<V>(clock.template before<MV>(c.stage_steps, 1),
                                              c.stage_decel, c.D0);
    next = c.jerk ? LeaderStage::follow<true>(c.jerk_step, now, command)
                  : LeaderStage::follow<false>(c.jerk_step, now, command);
    put(own, Field::profile, next);
  }
  V xn, vn, an;
  lane::leader_step<P::I, LeaderLag, !G>(c.h, c.half_h2, c.lag0, c.lag1, c.lag2, now, next,
                                         x_moved, v, a, xn, vn, an);
  lane::freeze(behind.cs != zero, x_moved, xn, vn, an);
  put(own, Field::v, vn);
  put(own, Field::a, an);
  if constexpr (!G) {
    put(own, Field::x, xn);
    any |= lane::hits(behind.cs, behind.x, xn);
  } else {
    if constexpr (P::travel) put(own, Field::x, x + xn);
    const V gap_behind = behind.gap + (xn - behind.dx);
    put(b.rec(1), Field::gap, gap_behind);
    any |= lane::hits(behind.cs, zero, gap_behind);
  }
}

//! One step of every vehicle of a block, Mx terms for the followers with at least Mx vehicles
//! ahead (the first ones have fewer: min(r, i) = i); returns the lanes where some pair hit.
template <class P, RadarRead RR, int Mx, class Clock>
PLATOON_INLINE typename P::M step_vehicles(const Consts<typename P::T>& c, const StepView& st,
                                           const Clock& clock,
                                           const Records<typename P::T, P::W>& b,
                                           const BodyBuffers<typename P::T>& buf) {
  using V = typename P::V;
  using MV = typename P::M;
  const int N = c.N;
  // Behind N: the sentinel, at -inf (double) or +inf of gap (float), never in a collision.
  Behind<V> behind{};
  if constexpr (P::gap_form)
    behind.gap = get(b.rec(N + 1), Field::gap);
  else
    behind.x = get(b.rec(N + 1), Field::x);
  MV any{};
  int i = N;
  if constexpr (!P::coordinated) {
    for (; i >= 1; --i) move_follower<P, RR, 0>(c, st, clock, b, buf, i, 0, behind, any);
  } else {
    if constexpr (Mx > 0) {
      for (; i >= Mx; --i) move_follower<P, RR, Mx>(c, st, clock, b, buf, i, Mx, behind, any);
    } else {
      for (; i > 3; --i)
        move_follower<P, RR, -1>(c, st, clock, b, buf, i, c.r < i ? c.r : i, behind, any);
    }
    // The first followers have fewer than Mx vehicles ahead: min(r, i) = i terms. The measured
    // terms are summed one by one whatever their number, so the front followers take the loop
    // over their min(r, i) terms (R = -1 also serves r = 2, 3 there); the ideal feed regroups
    // each number of terms its own way (a few ulps apart), so they keep theirs.
    for (; i >= 1; --i) {
      if constexpr (P::measured)
        move_follower<P, RR, -1>(c, st, clock, b, buf, i, c.r < i ? c.r : i, behind, any);
      else if (i == 3)
        move_follower<P, RR, 3>(c, st, clock, b, buf, i, 3, behind, any);
      else if (i == 2)
        move_follower<P, RR, 2>(c, st, clock, b, buf, i, 2, behind, any);
      else
        move_follower<P, RR, 1>(c, st, clock, b, buf, i, 1, behind, any);
    }
  }
  if (c.leader_lag)
    move_leader<P, true>(c, clock, b, behind, any);
  else
    move_leader<P, false>(c, clock, b, behind, any);
  return any;
}

//! A first hit of pair l (follower l reaches vehicle l - 1) after the step that ends at step count
//! step1 (per lane) sets CS, RV and CT: in double from the positions (lane::record_hit), in float
//! where the gap reached 0, RV in double from the float speeds. RV and CT were 0 until then.
//! step1: the lanes' step counts as a vector (double) or the block's one count (float, lockstep).
template <class T, class S>
__attribute__((noinline)) void record_hits(const Consts<T>& c, const Records<T, Lanes<T>::width>& b,
                                           double* rv, double* ct, S step1) {
  constexpr int W = Lanes<T>::width;
  if constexpr (std::is_same_v<T, double>) {
    for (int l = 1; l <= c.N; ++l) {
      double* own = b.rec(l);
      const double* ahead = b.rec(l - 1);
      typename Lanes<double>::V cs = get(own, Field::cs), r = load(rv + l * W),
                                t = load(ct + l * W);
      lane::record_hit(get(own, Field::x), get(ahead, Field::x), get(own, Field::v),
                       get(ahead, Field::v), step1, cs, r, t);
      put(own, Field::cs, cs);
      store(rv + l * W, r);
      store(ct + l * W, t);
    }
  } else {
    for (int l = 1; l <= c.N; ++l) {
      float* own = b.rec(l);
      const float* ahead = b.rec(l - 1);
      float* cs = own + static_cast<int>(Field::cs) * W;
      const float* gap = own + static_cast<int>(Field::gap) * W;
      const float* v = own + static_cast<int>(Field::v) * W;
      const float* va = ahead + static_cast<int>(Field::v) * W;
      for (int j = 0; j < W; ++j)
        if (cs[j] == 0.0f && gap[j] <= 0.0f) {
          cs[j] = 1.0f;
          rv[l * W + j] = static_cast<double>(v[j]) - static_cast<double>(va[j]);
          ct[l * W + j] = step1;
        }
    }
  }
}

//! The cross-entropy scores (kernel/cross_entropy.h) after a step: per link l >= score_from, the
//! largest x_l - x_{l-1} so far, as the reference's observer takes it (double positions), in
//! score[l * W + lane].
template <class T>
void keep_score(const Consts<T>& c, const Records<T, Lanes<T>::width>& b, double* score) {
  if constexpr (std::is_same_v<T, double>) {
    using V = typename Lanes<T>::V;
    constexpr int W = Lanes<T>::width;
    for (int l = c.score_from; l <= c.N; ++l) {
      const V d = get(b.rec(l), Field::x) - get(b.rec(l - 1), Field::x);
      const V s = load(score + l * W);
      store(score + l * W, s < d ? d : s);  // std::max(s, d)
    }
  }
}

}  // namespace
}  // namespace PLATOON_KERNEL_NS
}  // namespace platoon
