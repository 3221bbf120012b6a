// The compile-time choices of one instantiation of the kernel's step body (kernel/step_body.inc)
// and the per-batch constants it reads in its lanes' value type. Included inside the
// kernel_<isa>.cpp files (PLATOON_KERNEL_NS, PLATOON_KERNEL_VECTOR_BYTES).
//
// A Plan fixes what is the same for a whole batch and costs instructions in the lanes: the value
// type, the law (coordination, the number of terms, the feed), the integrator, what a follower
// knows (noise, a mixed platoon, a radar period) and whether the follower stages that keep state
// (model/dynamics/stages.h: the dead time, the overrides) are
// on. The paper's platoon is the Plan with every stage at identity. What is the same for a batch
// but cheap (the leader's profile and lag, the stop option on a measured feed) is a flag in
// Consts, read outside the lanes or as a mask.
#pragma once

#include <cstdint>
#include <type_traits>
#include <vector>

#include "kernel/block_layout.h"
#include "kernel/kernel_config.h"
#include "kernel/lane_vector.inc"

namespace platoon {
namespace PLATOON_KERNEL_NS {
namespace {

//! How the radar term reads its gap and relative speed at a step (model/channel/radar.h): a
//! measurement at every step (live), a measurement kept for the steps until the next (sample),
//! or the kept one (held, between measurements). Fixed per step, so a template parameter.
enum class RadarRead { live, sample, held };

template <class T_, Coordination C_, Integrator I_, int R_, Feed F_, bool Noise_, bool Mixed_,
          bool Sampled_, bool Stop_, bool Brakes_>
struct Plan {
  using T = T_;
  using V = typename Lanes<T>::V;
  using M = typename Lanes<T>::M;
  static constexpr int W = Lanes<T>::width;  //!< the lanes of a block
  static constexpr Coordination C = C_;
  static constexpr Integrator I = I_;
  //! The law's terms for the followers with at least R vehicles ahead: 1..3 unrolled, -1 any
  //! number (r > 3, term by term); 0 without coordination.
  static constexpr int R = R_;
  static constexpr Feed F = F_;
  static constexpr bool noise = Noise_, mixed = Mixed_, sampled = Sampled_;
  //! followers_stop_at_rest as a template parameter (the ideal feed; a measured feed reads it as
  //! a mask, Consts::stop)
  static constexpr bool stop = Stop_;
  static constexpr bool brakes = Brakes_;  //!< the follower stages that keep state are on
  //! float: the gap form (positions as gaps; kernel/step_body.inc)
  static constexpr bool gap_form = std::is_same_v<T, float>;
  static constexpr bool measured = F != Feed::ideal;  //!< the law's measured terms
  static constexpr bool lane_lag = measured;  //!< per-lane lag constants (Field::gain0..2)
  //! float keeps travels where messages carry positions (the delayed and lossy feeds)
  static constexpr bool travel = gap_form && (F == Feed::delayed || F == Feed::lossy);
  static constexpr bool coordinated = C == Coordination::cacc;
  static_assert(coordinated == (R != 0));
  static_assert(!stop || !measured, "a measured feed reads the stop option as a mask");
};

//! A block's vehicle records (kernel/block_layout.h): vehicle i's field f at rec(i) + f * W.
template <class T, int W>
struct Records {
  T* base;
  PLATOON_INLINE T* rec(int i) const { return base + static_cast<std::ptrdiff_t>(i) * kFields * W; }
};

//! A field of a record as a vector, and its store.
template <class T>
PLATOON_INLINE typename Lanes<T>::V get(const T* rec, Field f) {
  return load(rec + static_cast<int>(f) * Lanes<T>::width);
}
template <class T>
PLATOON_INLINE void put(T* rec, Field f, typename Lanes<T>::V v) {
  store(rec + static_cast<int>(f) * Lanes<T>::width, v);
}

//! A comparison's mask set in every lane (b) or none.
template <class M>
PLATOON_INLINE M mask_of(bool b) {
  return b ? ~M{} : M{};
}

//! 1 where a mask is set, else 0, as values.
template <class V, class M>
PLATOON_INLINE V ones_where(M m) {
  return m ? V{} + 1 : V{};
}

//! The per-batch constants of the body in the lanes' value type T.
template <class T>
struct Consts {
  int N = 0, r = 0;
  std::int64_t K = 0;
  T h, half_h2;
  T lag0, lag1, lag2;  //!< the scenario's lag: paper rk4_gain; exact decay, v_gain, x_gain
  T D0;
  T ka, kv, kp;
  std::vector<T> dq, qhw;  //!< [q]: d q and q hw in T (the measured terms)
  //! the regrouped law of M = 1..3 terms (double: the fast path's Law; float: its float twin)
  T v_gain_of[4] = {}, offset_of[4] = {};
  std::vector<T> v_gains, offsets;  //!< float, M = -1: [m] for every m = 0..r
  const double* spacing_m = nullptr;  //!< double, M = -1: [q], term by term
  const double* headway_s = nullptr;
  // What a follower knows.
  T gap_noise_m = 0, rel_speed_noise_mps = 0;
  T max_age = 0, age_scale = 0;
  bool degrade = false, kinematic = false;
  std::int64_t B = 1, Lat = 0, S = 0, P = 1;  //!< beacon, latency (steps), ring slots, radar period
  LossModel loss = LossModel::none;
  T p, p_gb, p_bg, e_good, e_bad, stationary_bad;  //!< the loss process
  std::int64_t max_age_steps = 0;                  //!< degrade: the oldest message used
  std::uint32_t key0 = 0, key1 = 0;
  std::vector<double> origin;  //!< [i]: vehicle i's position at t = 0 (the gap form's travels)
  bool stop = false;           //!< followers_stop_at_rest
  // How vehicles brake.
  bool leader_lag = false, profiled = false, jerk = false;
  T jerk_step = 0, stage_decel = 0;
  std::int64_t stage_steps = 0;
  T p0 = 0;  //!< the leader's profile at step 0
  DynamicsStages dynamics;  //!< every stage's Params, as the stages' lane code reads them
  std::int64_t dead_car = 0, dead_truck = 0, delay_slots = 1;
  int score_from = 0;

  static Consts make(const KernelConfig& k);
};

template <class T>
Consts<T> Consts<T>::make(const KernelConfig& k) {
  Consts c;
  const auto t = [](double x) { return static_cast<T>(x); };
  c.N = k.followers;
  c.r = k.r;
  c.K = k.steps;
  const StepConstants& sc = k.step;
  c.h = t(sc.h), c.half_h2 = t(sc.half_h2);
  c.lag0 = t(k.options.integrator == Integrator::paper ? sc.rk4_gain : sc.decay);
  c.lag1 = t(sc.v_gain), c.lag2 = t(sc.x_gain);
  c.D0 = t(k.D0_mps2);
  c.ka = t(k.ka), c.kv = t(k.kv), c.kp = t(k.kp);
  for (int q = 0; q <= k.r; ++q) {
    c.dq.push_back(t(k.spacing_m[static_cast<std::size_t>(q)]));
    c.qhw.push_back(t(k.headway_s[static_cast<std::size_t>(q)]));
  }
  c.spacing_m = k.spacing_m.data();
  c.headway_s = k.headway_s.data();
  if constexpr (std::is_same_v<T, double>) {
    // u = ka sum a_p + kv sum v_p + kp (sum x_p - M x) - v_gain[M] v - offset[M]: the term-by-term
    // sum in another order (a few ulps from the reference), 9 operations for M = 1 instead of 10
    // and 13 for M = 2 instead of 20.
    for (int m = 1; m <= 3 && m <= k.r; ++m) {
      double v_gain = m * k.kv, offset = 0;
      for (int q = 0; q < m; ++q) {
        v_gain += k.kp * k.headway_s[static_cast<std::size_t>(q + 1)];
        offset += k.kp * k.spacing_m[static_cast<std::size_t>(q + 1)];
      }
      c.v_gain_of[m] = v_gain;
      c.offset_of[m] = offset;
    }
  } else {
    // The float twin: m kv + kp sum q hw and kp sum d q, summed in double, then rounded once.
    const std::size_t n = static_cast<std::size_t>(k.r) + 1;
    c.v_gains.assign(n, 0.0f);
    c.offsets.assign(n, 0.0f);
    double spacing = 0, headway = 0;
    for (std::size_t m = 1; m < n; ++m) {
      spacing += k.spacing_m[m];
      headway += k.headway_s[m];
      c.v_gains[m] = static_cast<float>(static_cast<double>(m) * k.kv + k.kp * headway);
      c.offsets[m] = static_cast<float>(k.kp * spacing);
      if (m <= 3) c.v_gain_of[m] = c.v_gains[m], c.offset_of[m] = c.offsets[m];
    }
  }
  const ChannelStages& ch = k.channel;
  c.gap_noise_m = t(ch.radar.spec.gap_noise_m);
  c.rel_speed_noise_mps = t(ch.radar.spec.rel_speed_noise_mps);
  c.max_age = t(static_cast<double>(ch.hold.max_age_steps));
  c.age_scale = t(ch.compensation.age_scale());
  c.degrade = ch.hold.degrade;
  c.kinematic = ch.compensation.kinematic;
  c.B = k.beacon_steps(), c.Lat = k.latency_steps(), c.S = k.ring_slots;
  c.P = ch.radar.period_steps;
  c.max_age_steps = ch.hold.max_age_steps;
  const LossParams& l = ch.loss.process;
  c.loss = l.model;
  c.p = t(l.p), c.p_gb = t(l.p_gb), c.p_bg = t(l.p_bg), c.e_good = t(l.e_good);
  c.e_bad = t(l.e_bad), c.stationary_bad = t(l.stationary_bad);
  c.key0 = k.key0, c.key1 = k.key1;
  for (int i = 0; i <= k.followers + 1; ++i)
    c.origin.push_back(i <= k.followers ? -i * k.gap0_m : 0.0);
  c.stop = k.options.followers_stop_at_rest;
  const DynamicsStages& d = k.dynamics;
  c.leader_lag = d.leader.lag;
  c.profiled = d.leader.profiled();
  c.jerk = d.leader.jerk_limited();
  c.jerk_step = t(d.leader.jerk_step_mps2);
  c.stage_decel = t(d.leader.stage_decel_mps2);
  c.stage_steps = d.leader.stage_steps;
  c.p0 = t(LeaderStage::profile(d.leader, k.D0_mps2, 0, 0.0));
  c.dynamics = d;
  c.dead_car = d.actuator.dead_steps;
  c.dead_truck = d.actuator.truck_dead_steps;
  c.delay_slots = d.actuator.slots();
  c.score_from = k.score_from;
  return c;
}

}  // namespace
}  // namespace PLATOON_KERNEL_NS
}  // namespace platoon
