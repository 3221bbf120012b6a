// The informed step loop of the batch kernel (kernel/informed_config.h), included by
// informed_kernel_<isa>.cpp once per instruction set. The includer defines PLATOON_KERNEL_NS (a
// namespace private to that ISA), PLATOON_KERNEL_VECTOR_BYTES (kernel/philox_rows.inc),
// PLATOON_INFORMED_ENTRY and PLATOON_INFORMED_DRAWS_ENTRY (the draws alone, for the benchmark's
// floor: draw_floor at the end).
//
// Each step, in the order of model/information_channel.h (the reference's channel):
//   1. broadcasts: at beacon steps every sender's step-k state goes into its ring slot;
//   2. arrivals (lossy feed): the message due at step k reaches each link, or is lost;
//   3. followers back to front: the measured state (radar + noise for q = 1, the held or ringed
//      message for q >= 2, masks for connectivity and age), the law term by term in the reference's
//      order, saturation, the follower's own lag, stopping, freezing, the collision check;
//   4. the leader;
//   5. on the rare steps where some pair hit, CS, RV and CT of the hit pairs (record_hits).
// The per-step Philox draws of a row (noise, loss) are made first, for the whole row, by
// philox_rows (kernel/philox_rows.inc); the lane loops read their words, or (noise) the normals
// noise_row made from them.
// Lane loops have no lane-dependent branches; what is on (feed, noise, a radar period, mixed
// platoon, integrator, number of terms) is a template parameter, the rest (degrade, kinematic,
// followers_stop_at_rest, leader_lag) is the same for every lane and step and costs a select.
// The per-lane pieces of each stage of what a follower knows (radar, hold or degrade,
// compensation, loss, connectivity) are that stage's lane code (model/channel/*.h).
#include <cstdint>

#include "kernel/batch_kernel.h"
#include "kernel/lane_physics.h"
#include "kernel/philox_rows.inc"
#include "kernel/static_dispatch.h"
#include "model/channel/stages.h"
#include "model/control_law.h"
#include "model/measured_state.h"
#include "model/radar_noise.h"
#include "model/vehicle_dynamics.h"

namespace platoon {
namespace PLATOON_KERNEL_NS {
namespace {

//! floor(a / b) and the non-negative a mod b, for b > 0.
inline std::int64_t floor_div(std::int64_t a, std::int64_t b) {
  return a >= 0 ? a / b : -((-a + b - 1) / b);
}
inline std::int64_t floor_mod(std::int64_t a, std::int64_t b) {
  return a - floor_div(a, b) * b;
}

//! One Philox draw per lane of the batch, counter (the lane's sample, counter word 1 w1, vehicle,
//! word 3 w3) under the seed's key, made a row at a time (kernel/philox_rows.inc) into the batch's
//! scratch rows, which it returns.
inline WordRows draw_row(const KernelConfig& k, BatchState& s, std::uint32_t w1, int vehicle,
                         std::uint32_t w3) {
  const WordRows out{s.info.words0.data(), s.info.words1.data(), s.info.words2.data(),
                     s.info.words3.data()};
  philox_rows(s.info.sample_lo.data(), s.info.sample_hi.data(), w1,
              static_cast<std::uint32_t>(vehicle), w3, k.info.key0, k.info.key1, s.stride, out);
  return out;
}

//! Follower i's two radar-noise words per lane at a step (counter words w1, w3), the radius's and
//! the angle's. Followers 2p - 1 and 2p share one Philox draw (model/radar_noise.h): the step loop
//! reaches 2p first (back to front), or N when N is odd, and draws there; 2p - 1 then reads the
//! other half of the same words (nothing draws in between).
struct NoiseWords {
  const std::uint32_t* radius;
  const std::uint32_t* angle;
};
inline NoiseWords noise_words(const KernelConfig& k, BatchState& s, std::uint32_t w1,
                              std::uint32_t w3, int i) {
  const bool high = radar_noise_high_words(i);
  if (high || i == k.followers) draw_row(k, s, w1, static_cast<int>(radar_noise_draw(i)), w3);
  return high ? NoiseWords{s.info.words2.data(), s.info.words3.data()}
              : NoiseWords{s.info.words0.data(), s.info.words1.data()};
}

//! Follower i's radar-noise normals per lane at a step, into the batch's scratch rows, which it
//! returns (gap, relative speed).
struct NoiseRows {
  const float* gap;
  const float* rel;
};
inline NoiseRows noise_row(const KernelConfig& k, BatchState& s, std::uint32_t w1, std::uint32_t w3,
                           int i) {
  const NoiseWords w = noise_words(k, s, w1, w3, i);
  const std::uint32_t* __restrict wr = w.radius;
  const std::uint32_t* __restrict wa = w.angle;
  float* __restrict gap = s.info.noise_gap.data();
  float* __restrict rel = s.info.noise_rel.data();
  const int L = s.stride;
#pragma omp simd
  for (int j = 0; j < L; ++j) box_muller(wr[j], wa[j], gap[j], rel[j]);
  return {gap, rel};
}

//! What is the same for every follower within one step.
struct StepView {
  std::int64_t step = 0;
  double step_d = 0;  //!< the step as a double (ages of held messages)
  double step1 = 0;   //!< the step count after this step
  // delayed feed: the newest message every link holds, its ring slot and whether it is used.
  std::int64_t slot = 0;
  double age_s = 0;
  bool fresh = true;
  // radar noise: the counter words of this step (word 1 without the sample's bits, word 3).
  std::uint32_t noise_w1 = 0, noise_w3 = 0;
};

//! Where term q of follower i takes its message from.
struct TermSource {
  const double* x;
  const double* v;
  const double* a;
  const double* sent;       //!< lossy: the held message's send step
  const double* connected;  //!< the sender's connectivity row (mixed)
  double dq, qhw;
};

template <Feed F>
TermSource term_source(const KernelConfig& k, BatchState& s, const StepView& view, int i, int q) {
  const int L = s.stride, N = s.followers;
  const int sender = i - q;
  TermSource t{};
  if constexpr (F == Feed::direct) {
    t.x = s.row(s.x, sender);
    t.v = s.row(s.v, sender);
    t.a = s.row(s.a, sender);
  } else if constexpr (F == Feed::delayed) {
    const std::size_t at = (static_cast<std::size_t>(view.slot) * (N + 1) + sender) * L;
    t.x = s.info.ring_x.data() + at;
    t.v = s.info.ring_v.data() + at;
    // A stale message (degrade) leaves q = 1 its radar part only: ka times a zero acceleration,
    // the masked term's own arithmetic (and the step loop drops the terms q >= 2).
    t.a = view.fresh ? s.info.ring_a.data() + at : s.info.zeros.data();
  } else {
    const std::size_t at = (static_cast<std::size_t>(i - 1) * k.r + (q - 1)) * L;
    t.x = s.info.held_x.data() + at;
    t.v = s.info.held_v.data() + at;
    t.a = s.info.held_a.data() + at;
    t.sent = s.info.held_sent.data() + at;
  }
  t.connected = s.info.connected.empty() ? nullptr : s.row(s.info.connected, sender);
  t.dq = k.spacing_m[q];
  t.qhw = k.headway_s[q];
  return t;
}

//! The scalars every lane loop of a row reads, copied out of the config and the step view so that
//! they are plain values in registers (no loads through references the stores might alias).
struct LaneConstants {
  double ka, kv, kp, h;
  double step_d;     //!< the step, for ages of held messages (lossy)
  double max_age;    //!< in steps
  double age_s;      //!< delayed: the age of the message every link holds
  double age_scale;  //!< 1 with compensation kinematic, 0 without (see v2v_term)
  bool degrade;
  double gap_noise_m, rel_speed_noise_mps;
  NoiseRows noise;  //!< the row's radar-noise normals per lane (noise only)

  static LaneConstants make(const KernelConfig& k, const StepView& view, const NoiseRows& noise) {
    const InformedConfig& c = k.info;
    LaneConstants l;
    l.ka = k.ka;
    l.kv = k.kv;
    l.kp = k.kp;
    l.h = k.step.h;
    l.step_d = view.step_d;
    l.max_age = static_cast<double>(c.stages.hold.max_age_steps);
    l.age_s = view.age_s;
    l.age_scale = c.stages.compensation.age_scale();
    l.degrade = c.stages.hold.degrade;
    l.gap_noise_m = c.stages.radar.spec.gap_noise_m;
    l.rel_speed_noise_mps = c.stages.radar.spec.rel_speed_noise_mps;
    l.noise = noise;
    return l;
  }
};

//! Whether lane j's message for a term is young enough (always, with on_loss hold). The delayed
//! feed's message has the same age in every lane: a stale one is handled per row instead (the
//! step loop then gives the row one term and a zero acceleration), since GCC does not vectorise a
//! select on a condition that is the same in every lane.
template <Feed F>
PLATOON_INLINE bool message_fresh(const LaneConstants& c, const TermSource& t, int j) {
  if constexpr (F == Feed::direct || F == Feed::delayed) {
    return true;
  } else {
    const double age = c.step_d - t.sent[j];
    return HoldStage::usable(c.degrade, age, c.max_age);
  }
}

//! How the radar term reads its gap and relative speed at a step (model/channel/radar.h): a
//! measurement at every step (live), a measurement kept for the steps until the next (sample),
//! or the kept one (held, between measurements). Fixed per step, so a template parameter.
enum class RadarRead { live, sample, held };

//! Follower i's kept radar reading (a radar period only): rows of the batch's radar_gap and
//! radar_rel.
struct RadarRows {
  double* gap;
  double* rel;
};

//! Term q = 1 in lane j: radar gap and relative speed (plus noise), the predecessor's a by V2V.
template <Feed F, bool Noise, bool Mixed, RadarRead R>
PLATOON_INLINE double radar_term(const LaneConstants& c, const TermSource& t, const double* xr,
                                 const double* vr, const double* conn_i, RadarRows kept, int j,
                                 double x, double v) {
  double gap, rel;
  if constexpr (R == RadarRead::held) {
    gap = kept.gap[j];
    rel = kept.rel[j];
  } else {
    gap = xr[j] - x;
    rel = vr[j] - v;
    if constexpr (Noise) {
      gap = RadarStage::with_noise(gap, c.gap_noise_m, c.noise.gap[j]);
      rel = RadarStage::with_noise(rel, c.rel_speed_noise_mps, c.noise.rel[j]);
    }
    if constexpr (R == RadarRead::sample) {
      kept.gap[j] = gap;
      kept.rel[j] = rel;
    }
  }
  bool accel = message_fresh<F>(c, t, j);
  if constexpr (Mixed) accel = accel & ConnectivityStage::linked(conn_i[j], t.connected[j]);
  return ControlLaw::masked_term(c.ka, c.kv, c.kp, t.dq, t.qhw, v, gap, rel, t.a[j], true, accel);
}

//! Term q >= 2 in lane j: everything by V2V, advanced by the message's age when kinematic.
template <Feed F, bool Mixed>
PLATOON_INLINE double v2v_term(const LaneConstants& c, const TermSource& t, const double* conn_i,
                               int j, double x, double v) {
  double xm = t.x[j], vm = t.v[j];
  const double am = t.a[j];
  if constexpr (F != Feed::direct) {  // direct: age 0, compensation changes nothing
    // Without compensation the age is taken as 0, which leaves the message as it is (x + 0 + 0,
    // v + 0): a product instead of a select on a flag the same in every lane (see message_fresh).
    const double age_s = F == Feed::delayed ? c.age_s : (c.step_d - t.sent[j]) * c.h;
    CompensationStage::advance(c.age_scale, age_s, xm, vm, am);
  }
  bool ok = message_fresh<F>(c, t, j);
  if constexpr (Mixed) ok = ok & ConnectivityStage::linked(conn_i[j], t.connected[j]);
  return ControlLaw::masked_term(c.ka, c.kv, c.kp, t.dq, t.qhw, v, xm - x, vm - v, am, ok, ok);
}

//! Moves follower i one step. M = 1..3: M terms in one lane loop; M = -1: any number, summed into
//! s.u first (the same sum in the same order).
//! Returns the number of lanes where the pair (i + 1, i) hit. Hits are rare, so CS, RV and CT are
//! written by record_hits() after the step, only on steps where some lane hit, from the same
//! state (nothing moves i or i + 1 again in the step, and CS of i + 1 is read by nobody later in
//! the step: row i + 1 and row i read it before), as the fast path does.
template <Feed F, bool Noise, bool Mixed, Integrator I, RadarRead R, int M>
double informed_row(const KernelConfig& k, BatchState& s, const StepView& view, int i) {
  static_assert(M == -1 || (M >= 1 && M <= 3));
  const int L = s.stride;
  // This row's radar-noise normals, for every lane, before its lane loops (only at a measurement).
  constexpr bool draws = Noise && R != RadarRead::held;
  const NoiseRows noise = draws ? noise_row(k, s, view.noise_w1, view.noise_w3, i) : NoiseRows{};
  const RadarRows kept = R == RadarRead::live
                             ? RadarRows{nullptr, nullptr}
                             : RadarRows{s.row(s.info.radar_gap, i), s.row(s.info.radar_rel, i)};
  const LaneConstants c = LaneConstants::make(k, view, noise);
  const double h = k.step.h, half_h2 = k.step.half_h2;
  const bool stop = k.options.followers_stop_at_rest;
  double* __restrict xi = s.row(s.x, i);
  double* __restrict vi = s.row(s.v, i);
  double* __restrict ai = s.row(s.a, i);
  const double* __restrict Di = s.row(s.D, i);
  const double* __restrict g0 = s.row(s.info.gain0, i);
  const double* __restrict g1 = I == Integrator::exact ? s.row(s.info.gain1, i) : g0;
  const double* __restrict g2 = I == Integrator::exact ? s.row(s.info.gain2, i) : g0;
  const double* __restrict csi = s.row(s.cs, i);
  const double* __restrict csb = s.row(s.cs, i + 1);
  const double* __restrict xb = s.row(s.x, i + 1);
  const double* __restrict xr = s.row(s.x, i - 1);  // the radar's target, at step k
  const double* __restrict vr = s.row(s.v, i - 1);
  const double* __restrict conn_i = Mixed ? s.row(s.info.connected, i) : nullptr;
  double* __restrict u = s.u.data();

  // Three sources as separate values (not an array), so that their pointers stay in registers.
  const TermSource t1 = term_source<F>(k, s, view, i, 1);
  const TermSource t2 = M >= 2 ? term_source<F>(k, s, view, i, 2) : t1;
  const TermSource t3 = M >= 3 ? term_source<F>(k, s, view, i, 3) : t1;
  if constexpr (M < 0) {
    const int m = k.r < i ? k.r : i;
#pragma omp simd
    for (int j = 0; j < L; ++j)
      u[j] = 0.0 + radar_term<F, Noise, Mixed, R>(c, t1, xr, vr, conn_i, kept, j, xi[j], vi[j]);
    for (int q = 2; q <= m; ++q) {
      const TermSource t = term_source<F>(k, s, view, i, q);
#pragma omp simd
      for (int j = 0; j < L; ++j) u[j] += v2v_term<F, Mixed>(c, t, conn_i, j, xi[j], vi[j]);
    }
  }

  double hits = 0;
#pragma omp simd reduction(+ : hits)
  for (int j = 0; j < L; ++j) {
    const double x = xi[j], v = vi[j], a = ai[j], cs_behind = csb[j];
    const bool frozen = (csi[j] != 0.0) | (cs_behind != 0.0);
    double command;
    if constexpr (M > 0) {
      command = 0.0 + radar_term<F, Noise, Mixed, R>(c, t1, xr, vr, conn_i, kept, j, x, v);
      if constexpr (M >= 2) command += v2v_term<F, Mixed>(c, t2, conn_i, j, x, v);
      if constexpr (M >= 3) command += v2v_term<F, Mixed>(c, t3, conn_i, j, x, v);
    } else {
      command = u[j];
    }
    const double ub = lane::saturate(command, Di[j]);
    double xn, vn, an;
    lane::lag_step<I, true>(h, half_h2, g0[j], g1[j], g2[j], x, v, a, ub, xn, vn, an);
    // followers_stop_at_rest: the fast path's selects, switched by a flag the same in every lane.
    lane::stop_follower(stop, x, v, ub, xn, vn, an);
    lane::freeze(frozen, x, xn, vn, an);
    xi[j] = xn;
    vi[j] = vn;
    ai[j] = an;
    hits += lane::hits(cs_behind, xb[j], xn) ? 1.0 : 0.0;
  }
  return hits;
}

//! Moves the leader one step: a = -D0 until at rest (the paper), or -D0 through the lag tau.
//! Returns the number of lanes where the pair (1, 0) hit.
template <Integrator I, bool LeaderLag>
double informed_leader(const KernelConfig& k, BatchState& s) {
  const int L = s.stride;
  const StepConstants c = k.step;
  const double D0 = k.D0_mps2;
  double* __restrict xi = s.row(s.x, 0);
  double* __restrict vi = s.row(s.v, 0);
  double* __restrict ai = s.row(s.a, 0);
  const double* __restrict csb = s.row(s.cs, 1);
  const double* __restrict xb = s.row(s.x, 1);
  double hits = 0;
#pragma omp simd reduction(+ : hits)
  for (int j = 0; j < L; ++j) {
    const double x = xi[j], v = vi[j], cs_behind = csb[j];
    double xn, vn, an;
    lane::leader_step<I, LeaderLag, true>(c.h, c.half_h2,
                                          I == Integrator::paper ? c.rk4_gain : c.decay, c.v_gain,
                                          c.x_gain, D0, x, v, ai[j], xn, vn, an);
    lane::freeze(cs_behind != 0.0, x, xn, vn, an);
    xi[j] = xn;
    vi[j] = vn;
    ai[j] = an;
    hits += lane::hits(cs_behind, xb[j], xn) ? 1.0 : 0.0;
  }
  return hits;
}

//! A first hit of pair l (follower l reaches vehicle l - 1) in the step that ends at step count
//! step1 sets CS, RV and CT from the state after the step (the values the rows' checks saw); RV
//! and CT were 0 until then, so adding is setting.
__attribute__((noinline)) void record_hits(BatchState& s, double step1) {
  const int L = s.stride, N = s.followers;
  for (int l = 1; l <= N; ++l) {
    double* __restrict cs = s.row(s.cs, l);
    double* __restrict rv = s.row(s.rv, l);
    double* __restrict ct = s.row(s.ct, l);
    const double* __restrict x = s.row(s.x, l);
    const double* __restrict v = s.row(s.v, l);
    const double* __restrict xa = s.row(s.x, l - 1);
    const double* __restrict va = s.row(s.v, l - 1);
#pragma omp simd
    for (int j = 0; j < L; ++j)
      lane::record_hit(x[j], xa[j], v[j], va[j], step1, cs[j], rv[j], ct[j]);
  }
}

//! Step 1: every sender's step-k state into its ring slot (senders 0..N-1; N's reach nobody).
void broadcast(BatchState& s, std::int64_t slot) {
  const int L = s.stride, N = s.followers;
  for (int j = 0; j < N; ++j) {
    const std::size_t at = (static_cast<std::size_t>(slot) * (N + 1) + j) * L;
    const double* __restrict x = s.row(s.x, j);
    const double* __restrict v = s.row(s.v, j);
    const double* __restrict a = s.row(s.a, j);
    double* __restrict rx = s.info.ring_x.data() + at;
    double* __restrict rv = s.info.ring_v.data() + at;
    double* __restrict ra = s.info.ring_a.data() + at;
#pragma omp simd
    for (int l = 0; l < L; ++l) {
      rx[l] = x[l];
      rv[l] = v[l];
      ra[l] = a[l];
    }
  }
}

//! Step 2 (lossy feed): message m reaches every link (i - q -> i) unless lost
//! (model/loss_process.h, the same comparisons on the same uniforms). First: m = 0, where the
//! Gilbert-Elliott chain starts in its stationary distribution (a template parameter, not a
//! select on a flag the same in every lane, which GCC does not vectorise).
template <LossModel LM, bool First>
void arrivals(const KernelConfig& k, BatchState& s, std::int64_t m) {
  const InformedConfig& c = k.info;
  const LossParams& p = c.loss();
  const int L = s.stride, N = s.followers;
  const bool from_ring = c.ring_slots > 0;
  const std::int64_t slot = from_ring ? floor_mod(m, c.ring_slots) : 0;
  const double sent_step = static_cast<double>(m * c.beacon_steps());
  for (int i = 1; i <= N; ++i) {
    const int terms = k.r < i ? k.r : i;
    for (int q = 1; q <= terms; ++q) {
      const int sender = i - q;
      const double* __restrict mx;
      const double* __restrict mv;
      const double* __restrict ma;
      if (from_ring) {
        const std::size_t at = (static_cast<std::size_t>(slot) * (N + 1) + sender) * L;
        mx = s.info.ring_x.data() + at;
        mv = s.info.ring_v.data() + at;
        ma = s.info.ring_a.data() + at;
      } else {  // no latency: the message is the sender's state now
        mx = s.row(s.x, sender);
        mv = s.row(s.v, sender);
        ma = s.row(s.a, sender);
      }
      const std::size_t at = (static_cast<std::size_t>(i - 1) * k.r + (q - 1)) * L;
      double* __restrict hx = s.info.held_x.data() + at;
      double* __restrict hv = s.info.held_v.data() + at;
      double* __restrict ha = s.info.held_a.data() + at;
      double* __restrict hs = s.info.held_sent.data() + at;
      double* __restrict bad_row = s.info.chain_bad.data() + at;
      if (m < 0) {  // sent before t = 0: never lost
#pragma omp simd
        for (int j = 0; j < L; ++j) {
          hx[j] = mx[j];
          hv[j] = mv[j];
          ha[j] = ma[j];
          hs[j] = sent_step;
        }
        continue;
      }
      const std::uint64_t index = loss_index(q, m);
      const std::uint32_t w1 = rng_counter_word1(0, index),
                          w3 = rng_counter_word3(Stream::loss, index);
      const WordRows u = draw_row(k, s, w1, i, w3);
#pragma omp simd
      for (int j = 0; j < L; ++j) {
        const double u_chain = uniform01_of_words(u.w0[j], u.w1[j]);
        bool lost;
        if constexpr (LM == LossModel::bernoulli) {
          lost = LossStage::lost_bernoulli(u_chain, p.p);
        } else {
          // The chain in doubles (1 = Bad; selects on double comparisons only: those GCC
          // vectorises).
          const double bad = LossStage::next_bad<First>(p, u_chain, bad_row[j]);
          bad_row[j] = bad;
          lost = LossStage::lost_in_state(p, bad, uniform01_of_words(u.w2[j], u.w3[j]));
        }
        hx[j] = lost ? hx[j] : mx[j];
        hv[j] = lost ? hv[j] : mv[j];
        ha[j] = lost ? ha[j] : ma[j];
        hs[j] = lost ? hs[j] : sent_step;
      }
    }
  }
}

//! Moves follower i one step with its number of terms as a template argument (informed_row).
template <Feed F, bool Noise, bool Mixed, Integrator I, RadarRead R>
double informed_row_of(const KernelConfig& k, BatchState& s, const StepView& view, int i,
                       int terms) {
  switch (terms) {
    case 1:
      return informed_row<F, Noise, Mixed, I, R, 1>(k, s, view, i);
    case 2:
      return informed_row<F, Noise, Mixed, I, R, 2>(k, s, view, i);
    case 3:
      return informed_row<F, Noise, Mixed, I, R, 3>(k, s, view, i);
    default:
      return informed_row<F, Noise, Mixed, I, R, -1>(k, s, view, i);
  }
}

//! Every follower, back to front, as the fast path: follower i reads its predecessors' step-k
//! state in place. A stale delayed message (degrade) leaves every row one term, the same for the
//! whole step.
template <Feed F, bool Noise, bool Mixed, Integrator I, RadarRead R>
double informed_followers(const KernelConfig& k, BatchState& s, const StepView& view) {
  const int max_terms = F == Feed::delayed && !view.fresh ? 1 : k.r;
  double hits = 0;
  for (int i = k.followers; i >= 1; --i)
    hits += informed_row_of<F, Noise, Mixed, I, R>(k, s, view, i, max_terms < i ? max_terms : i);
  return hits;
}

template <Feed F, bool Noise, bool Mixed, bool Sampled, Integrator I>
void informed_loop(const KernelConfig& k, BatchState& s) {
  const InformedConfig& c = k.info;
  const std::int64_t B = c.beacon_steps(), Lat = c.latency_steps();
  const HoldStage::Params& hold = c.stages.hold;
  StepView view;
  for (std::int64_t step = 0; step < k.steps; ++step) {
    if (k.cancel && step % kCancelCheckSteps == 0 && k.cancel->load(std::memory_order_relaxed)) {
      s.cancelled = true;
      return;
    }
    view.step = step;
    view.step_d = static_cast<double>(step);
    view.step1 = static_cast<double>(step + 1);
    if constexpr (Noise) {
      view.noise_w1 = rng_counter_word1(0, static_cast<std::uint64_t>(step));
      view.noise_w3 = rng_counter_word3(Stream::radar_noise, static_cast<std::uint64_t>(step));
    }
    if constexpr (F != Feed::direct) {
      if (c.ring_slots > 0 && step % B == 0) broadcast(s, floor_mod(step / B, c.ring_slots));
    }
    if constexpr (F == Feed::delayed) {
      const std::int64_t m = floor_div(step - Lat, B);  // the newest message arrived by now
      view.slot = floor_mod(m, c.ring_slots);
      const std::int64_t age = step - m * B;
      view.age_s = static_cast<double>(age) * k.step.h;
      view.fresh = HoldStage::usable(hold.degrade, age, hold.max_age_steps);
    }
    if constexpr (F == Feed::lossy) {
      if ((step - Lat) % B == 0) {
        const std::int64_t m = (step - Lat) / B;
        if (c.loss().model == LossModel::bernoulli)
          arrivals<LossModel::bernoulli, false>(k, s, m);
        else if (m == 0)
          arrivals<LossModel::gilbert_elliott, true>(k, s, m);
        else
          arrivals<LossModel::gilbert_elliott, false>(k, s, m);
      }
    }
    double hits;
    if constexpr (!Sampled)
      hits = informed_followers<F, Noise, Mixed, I, RadarRead::live>(k, s, view);
    else if (RadarStage::measures_at(c.stages.radar, step))
      hits = informed_followers<F, Noise, Mixed, I, RadarRead::sample>(k, s, view);
    else
      hits = informed_followers<F, Noise, Mixed, I, RadarRead::held>(k, s, view);
    if (k.options.leader_lag)
      hits += informed_leader<I, true>(k, s);
    else
      hits += informed_leader<I, false>(k, s);
    if (hits > 0) record_hits(s, view.step1);
  }
}

//! The draws of informed_loop alone, for `platoon bench --informed`'s floor rows: for every step
//! and follower, the radar noise of every lane (the counter words of informed_loop, noise_row's
//! draws), as noise_row's normals or only the Philox words it reads (as two uniforms); no state
//! moves. Returns their sum, so that nothing is optimised away.
template <DrawFloor W>
double draw_floor(const KernelConfig& k, BatchState& s) {
  const InformedConfig& c = k.info;
  const int L = s.stride, N = k.followers;
  double sum = 0;
  for (std::int64_t step = 0; step < k.steps; ++step) {
    const auto index = static_cast<std::uint64_t>(step);
    const std::uint32_t w1 = rng_counter_word1(0, index);
    const std::uint32_t w3 = rng_counter_word3(Stream::radar_noise, index);
    for (int i = N; i >= 1; --i) {
      if constexpr (W == DrawFloor::radar_noise) {
        const NoiseRows z = noise_row(k, s, w1, w3, i);
#pragma omp simd reduction(+ : sum)
        for (int j = 0; j < L; ++j)
          sum += c.stages.radar.spec.gap_noise_m * static_cast<double>(z.gap[j]) +
                 c.stages.radar.spec.rel_speed_noise_mps * static_cast<double>(z.rel[j]);
      } else {
        const NoiseWords w = noise_words(k, s, w1, w3, i);
        const std::uint32_t* __restrict wr = w.radius;
        const std::uint32_t* __restrict wa = w.angle;
#pragma omp simd reduction(+ : sum)
        for (int j = 0; j < L; ++j)
          sum += c.stages.radar.spec.gap_noise_m * (exact_double_of_u32(wr[j]) * 0x1.0p-32) +
                 c.stages.radar.spec.rel_speed_noise_mps * (exact_double_of_u32(wa[j]) * 0x1.0p-32);
      }
    }
  }
  return sum;
}

}  // namespace
}  // namespace PLATOON_KERNEL_NS

double PLATOON_INFORMED_DRAWS_ENTRY(const KernelConfig& k, BatchState& s, DrawFloor which) {
  return which == DrawFloor::radar_noise
             ? PLATOON_KERNEL_NS::draw_floor<DrawFloor::radar_noise>(k, s)
             : PLATOON_KERNEL_NS::draw_floor<DrawFloor::philox>(k, s);
}

void PLATOON_INFORMED_ENTRY(const KernelConfig& k, BatchState& s) {
  auto run = [&]<Feed F, bool Noise, bool Mixed, bool Sampled, Integrator I>() {
    PLATOON_KERNEL_NS::informed_loop<F, Noise, Mixed, Sampled, I>(k, s);
  };
  dispatch(run, OneOf<Feed, Feed::direct, Feed::delayed, Feed::lossy>{k.info.feed},
           flag(k.info.noise()), flag(k.info.mixed()), flag(k.info.sampled()),
           integrator_choice(k.options.integrator));
}

}  // namespace platoon
