// The control law in a block's lanes (kernel/step_body.inc calls it for each follower): what the
// follower knows of its predecessors and the command it makes of it. Included inside the
// kernel_<isa>.cpp files after step_plan.inc.
//
// Two forms, chosen by the Plan's feed:
//  - Feed::ideal: the true state of the r predecessors, one lag for all: the law regrouped
//    (lane::regrouped_law: double from the predecessors' positions, float from the sum of the
//    gaps between), a few ulps from the term-by-term sum, fewer operations; r > 3 term by term in
//    double (lane::law_term) and regrouped in float. The radar's reading (an override's) is the true gap
//    and relative speed.
//  - a measured feed: the reference's terms in its order (model/information_channel.h), term 1
//    from the radar (with noise, held between measurements) and the predecessor's acceleration by
//    V2V, terms q >= 2 from the predecessors' messages (current, ringed or held), masked for
//    connectivity and age, each a stage's lane code (model/channel/*.h).
#pragma once

#include "kernel/lane_physics.h"
#include "kernel/step_plan.inc"
#include "model/channel/stages.h"
#include "model/control_law.h"

namespace platoon {
namespace PLATOON_KERNEL_NS {
namespace {

//! What is the same for every follower of one step (a measured feed; the lockstep driver's).
struct StepView {
  std::int64_t k = 0;  //!< the step
  double step_d = 0;   //!< the step as a double (ages of held messages)
  // delayed feed: the slot of the newest message every link holds, its age and whether it is used
  std::int64_t slot = 0;
  double age_s = 0;
  bool fresh = true;
  const float* noise = nullptr;  //!< the step's radar normals (kernel/message_lanes.inc)
};

//! The measured feed's buffers of a block: the ring, the held messages, a row of zeros.
template <class T>
struct Feeds {
  T* ring;
  T* held;
  const T* zeros;
};

//! The command of a follower and the radar's reading it was made from (an override reads it).
template <class V>
struct LawOut {
  V command, radar_gap, radar_rel;
};

//! The ideal feed: the regrouped law of follower i (record p) over its predecessors' current
//! state, Mx terms (1..3), or m term by term (Mx = -1; float: regrouped over m).
template <class P, int Mx>
PLATOON_INLINE LawOut<typename P::V> ideal_law(const Consts<typename P::T>& c,
                                               const Records<typename P::T, P::W>& b, int i, int m,
                                               typename P::V x, typename P::V v,
                                               typename P::V gap) {
  using T = typename P::T;
  using V = typename P::V;
  const T* pred = b.rec(i - 1);
  LawOut<V> o;
  o.radar_rel = get(pred, Field::v) - v;
  if constexpr (!P::gap_form) {
    o.radar_gap = get(pred, Field::x) - x;
    if constexpr (Mx > 0) {
      V sum_a = get(pred, Field::a), sum_v = get(pred, Field::v), sum_x = get(pred, Field::x);
      for (int q = 2; q <= Mx; ++q) {
        const T* p = b.rec(i - q);
        sum_a += get(p, Field::a);
        sum_v += get(p, Field::v);
        sum_x += get(p, Field::x);
      }
      o.command = lane::regrouped_law(c.ka, c.kv, c.kp, sum_a, sum_v,
                                      sum_x - static_cast<double>(Mx) * x, c.v_gain_of[Mx], v,
                                      c.offset_of[Mx]);
    } else {
      o.command = 0.0 + lane::law_term(c.ka, c.kv, c.kp, c.spacing_m[1], c.headway_s[1], x, v,
                                       get(pred, Field::x), get(pred, Field::v),
                                       get(pred, Field::a));
      for (int q = 2; q <= m; ++q) {
        const T* p = b.rec(i - q);
        o.command += lane::law_term(c.ka, c.kv, c.kp, c.spacing_m[q], c.headway_s[q], x, v,
                                    get(p, Field::x), get(p, Field::v), get(p, Field::a));
      }
    }
  } else {
    // x_{i-q} - x_i = g_i + ... + g_{i-q+1}: the law from the gaps (the gap form, step_body.inc).
    o.radar_gap = gap;
    const int terms = Mx > 0 ? Mx : m;
    V sum_a = get(pred, Field::a), sum_v = get(pred, Field::v);
    V to_pred = gap, sum_gap = gap;  // x_{i-q} - x_i, and its sum over q
    for (int q = 2; q <= terms; ++q) {
      to_pred += get(pred, Field::gap);  // pred is vehicle i - q + 1
      pred = b.rec(i - q);
      sum_a += get(pred, Field::a);
      sum_v += get(pred, Field::v);
      sum_gap += to_pred;
    }
    const T v_gain = Mx > 0 ? c.v_gain_of[Mx > 0 ? Mx : 0] : c.v_gains[terms];
    const T offset = Mx > 0 ? c.offset_of[Mx > 0 ? Mx : 0] : c.offsets[terms];
    o.command = lane::regrouped_law(c.ka, c.kv, c.kp, sum_a, sum_v, sum_gap, v_gain, v, offset);
  }
  return o;
}

//! Whether a message of this age (in steps) is used, lane by lane (HoldStage::usable).
template <class V, class M>
PLATOON_INLINE M usable_age(bool degrade, V age_steps, V max_age_steps) {
  return degrade ? M(age_steps <= max_age_steps) : ~M{};
}

//! The link i - q -> i is up in every lane where both are connected (ConnectivityStage::linked).
template <class P>
PLATOON_INLINE typename P::M linked(const typename P::T* receiver, const typename P::T* sender) {
  using V = typename P::V;
  return (get(receiver, Field::connected) != V{}) & (get(sender, Field::connected) != V{});
}

//! A message advanced by its age (CompensationStage::advance, compensate_kinematic's operations
//! in the same order: x + v age + 0.5 a age age, v + a age, with age = age_s age_scale).
template <class V, class S>
PLATOON_INLINE void advance(S age_scale, V age_s, V& x, V& v, V a) {
  using E = std::remove_cv_t<std::remove_reference_t<decltype(a[0])>>;
  const V age = age_s * age_scale;
  x = x + v * age + static_cast<E>(0.5) * a * age * age;
  v = v + a * age;
}

//! The message of sender `sender` term q reads, in the delayed feed: the ring's slot of this
//! step (or for q >= 2 with kinematic compensation, the sender's message advanced once per
//! step: Field::advanced_x, advanced_v), and the acceleration of a fresh message (a stale one:
//! zeros, which leaves the term its radar part).
template <class T>
PLATOON_INLINE const T* ring_message(const Consts<T>& c, const Feeds<T>& f, const StepView& st,
                                     int sender) {
  return f.ring +
         (static_cast<std::size_t>(st.slot) * (c.N + 1) + sender) * kRingFields * Lanes<T>::width;
}
//! The message link (i - q -> i) holds, in the lossy feed.
template <class T>
PLATOON_INLINE const T* held_message(const Consts<T>& c, const Feeds<T>& f, int i, int q) {
  return f.held +
         (static_cast<std::size_t>(i - 1) * c.r + (q - 1)) * kHeldFields * Lanes<T>::width;
}

//! The measured feed: follower i's command, its terms in the reference's order, Mx of them (or m:
//! Mx = -1). x: its position (double) or travel (float, delayed and lossy feeds), gap its own gap
//! (float).
template <class P, RadarRead RR, int Mx>
PLATOON_INLINE LawOut<typename P::V> measured_law(const Consts<typename P::T>& c,
                                                  const StepView& st,
                                                  const Records<typename P::T, P::W>& b,
                                                  const Feeds<typename P::T>& f, int i, int m,
                                                  typename P::V x, typename P::V v,
                                                  typename P::V gap) {
  using T = typename P::T;
  using V = typename P::V;
  using MV = typename P::M;
  constexpr int W = P::W;
  constexpr Feed F = P::F;
  T* own = b.rec(i);
  const T* pred = b.rec(i - 1);
  const T step_d = static_cast<T>(st.step_d);
  LawOut<V> o;
  // Term 1: the radar's gap and relative speed (RadarStage), the predecessor's a by V2V.
  if constexpr (RR == RadarRead::held) {
    o.radar_gap = get(own, Field::radar_gap);
    o.radar_rel = get(own, Field::radar_rel);
  } else {
    if constexpr (P::gap_form)
      o.radar_gap = gap;
    else
      o.radar_gap = get(pred, Field::x) - x;
    o.radar_rel = get(pred, Field::v) - v;
    if constexpr (P::noise) {
      V zg, zr;
      const float* z = st.noise + static_cast<std::size_t>(i) * 2 * W;
      if constexpr (P::gap_form) {
        zg = load(z), zr = load(z + W);
      } else {
        typedef float FW __attribute__((vector_size(W * sizeof(float))));
        FW g, r;
        std::memcpy(&g, z, sizeof g);
        std::memcpy(&r, z + W, sizeof r);
        zg = __builtin_convertvector(g, V), zr = __builtin_convertvector(r, V);
      }
      o.radar_gap = o.radar_gap + c.gap_noise_m * zg;  // RadarStage::with_noise
      o.radar_rel = o.radar_rel + c.rel_speed_noise_mps * zr;
    }
    if constexpr (RR == RadarRead::sample) {
      put(own, Field::radar_gap, o.radar_gap);
      put(own, Field::radar_rel, o.radar_rel);
    }
  }
  MV accel;
  V a1;
  if constexpr (F == Feed::direct) {
    a1 = get(pred, Field::a);
    accel = ~MV{};
  } else if constexpr (F == Feed::delayed) {
    a1 = st.fresh ? load(ring_message<T>(c, f, st, i - 1) + 2 * W) : load(f.zeros);
    accel = ~MV{};
  } else {
    const T* h = held_message<T>(c, f, i, 1);
    a1 = load(h + 2 * W);
    accel = usable_age<V, MV>(c.degrade, step_d - load(h + 3 * W), V{} + c.max_age);
  }
  if constexpr (P::mixed) accel = accel & linked<P>(own, pred);
  V command = V{} + lane::measured_term(c.ka, c.kv, c.kp, c.dq[1], c.qhw[1], v, o.radar_gap,
                                        o.radar_rel, accel ? a1 : V{});
  // Terms q >= 2: everything by V2V.
  const int terms = Mx > 0 ? Mx : m;
  V reach = gap;  // the direct feed's gap form: the gap to term q's sender, term by term
  for (int q = 2; q <= terms; ++q) {
    const int sender = i - q;
    V xm, vm, am;
    MV ok = ~MV{};
    if constexpr (F == Feed::direct) {
      const T* p = b.rec(sender);
      xm = P::gap_form ? V{} : get(p, Field::x);
      vm = get(p, Field::v);
      am = get(p, Field::a);
    } else if constexpr (F == Feed::delayed) {
      const T* msg = ring_message<T>(c, f, st, sender);
      if (c.kinematic) {
        const T* p = b.rec(sender);
        xm = get(p, Field::advanced_x), vm = get(p, Field::advanced_v);
      } else {
        xm = load(msg), vm = load(msg + W);
      }
      am = load(msg + 2 * W);
    } else {
      const T* h = held_message<T>(c, f, i, q);
      xm = load(h), vm = load(h + W), am = load(h + 2 * W);
      const V sent = load(h + 3 * W);
      const V age_s = (step_d - sent) * c.h;
      advance(c.age_scale, age_s, xm, vm, am);
      ok = usable_age<V, MV>(c.degrade, step_d - sent, V{} + c.max_age);
    }
    if constexpr (P::mixed) ok = ok & linked<P>(own, b.rec(sender));
    V to;
    if constexpr (P::gap_form && F == Feed::direct) {
      reach = reach + get(b.rec(sender + 1), Field::gap);
      to = reach;
    } else if constexpr (P::gap_form) {
      to = (xm - x) + static_cast<T>(c.origin[static_cast<std::size_t>(sender)] -
                                     c.origin[static_cast<std::size_t>(i)]);
    } else {
      to = xm - x;
    }
    const V t = lane::measured_term(c.ka, c.kv, c.kp, c.dq[static_cast<std::size_t>(q)],
                                    c.qhw[static_cast<std::size_t>(q)], v, to, vm - v,
                                    ok ? am : V{});
    command += ok ? t : V{};
  }
  o.command = command;
  return o;
}

}  // namespace
}  // namespace PLATOON_KERNEL_NS
}  // namespace platoon
