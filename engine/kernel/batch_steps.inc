// The double-precision step loop of the batch kernel, included by batch_kernel_<isa>.cpp once per
// instruction set. The includer defines PLATOON_KERNEL_NS (a namespace private to that ISA),
// PLATOON_KERNEL_ENTRY and PLATOON_KERNEL_VECTOR_BYTES (kernel/lane_vector.inc).
//
// Shape: one native vector of lanes (W slots, BatchState::slots) runs the batch's samples, each
// slot taking the next sample when its own is done: after K steps, or as soon as the horizon bound
// proves the rest changes nothing (kernel/horizon_bound.h; the slot's CS, RV and CT are then final
// and handed to the batch's rows). One step moves the followers back to front and then the leader,
// one vector per vehicle: the slots' state (a few KB) stays in L1, the carried values (the follower
// behind: its new position and its collision flag) stay in registers, and nothing is set up per
// row. A sample's outcome depends on nothing but the sample, whichever slot and step it starts at.
// Per lane it does exactly the operations of the scalar formulas of model/vehicle_dynamics.h and
// model/control_law.h, in the same order, with collisions, freezing and stopping as selects; the
// controller, the number of predecessor terms, the integrator and the options are template
// parameters fixed before the loops start.
//
// Collisions are rare (at most one per pair and lane in K steps), so the loop only ORs the hit
// condition into a mask; on the few steps where some slot hit, record_hits() writes CS, RV and CT
// for the vector from the state after the step (the same values the check saw).
// Freezing reads CS as it was before the step, as the reference does.
#include <cstdint>
#include <limits>
#include <vector>

#include "kernel/batch_kernel.h"
#include "kernel/lane_physics.h"
#include "kernel/lane_vector.inc"
#include "kernel/static_dispatch.h"
#include "model/vehicle_dynamics.h"

namespace platoon {
namespace PLATOON_KERNEL_NS {
namespace {

using VD = Lanes<double>::V;
using MD = Lanes<double>::M;

//! The rows of a vector of lanes: each pointer at its first lane, vehicle i at [i * stride].
struct BlockRows {
  double* x;
  double* v;
  double* a;
  double* D;
  double* cs;
  double* rv;
  double* ct;
  std::ptrdiff_t stride;
};

//! The law with its M = 1..3 regrouped terms' constants, computed once per batch:
//!   u = ka sum a_p + kv sum v_p + kp (sum x_p - M x) - v_gain[M] v - offset[M],
//! the term-by-term sum in another order (a few ulps from the reference), 9 operations for M = 1
//! instead of 10 and 13 for M = 2 instead of 20.
struct Law {
  double ka, kv, kp;
  double v_gain[4], offset[4];

  static Law make(const KernelConfig& k) {
    Law law{k.ka, k.kv, k.kp, {}, {}};
    for (int m = 1; m <= 3 && m <= k.r; ++m) {
      double v_gain = m * k.kv, offset = 0;
      for (int q = 0; q < m; ++q) {
        v_gain += k.kp * k.headway_s[q + 1];
        offset += k.kp * k.spacing_m[q + 1];
      }
      law.v_gain[m] = v_gain;
      law.offset[m] = offset;
    }
    return law;
  }
};

//! The lag step of the batch's tau (lane::lag_step with the batch's constants).
template <Integrator I>
PLATOON_INLINE void lagged(const StepConstants& c, VD x, VD v, VD a, VD ub, VD& xn, VD& vn,
                           VD& an) {
  lane::lag_step<I, true>(c.h, c.half_h2, I == Integrator::paper ? c.rk4_gain : c.decay, c.v_gain,
                          c.x_gain, x, v, a, ub, xn, vn, an);
}

//! Moves follower i of a block one step and checks the pair (i + 1, i) behind it. M > 0: the law
//! has M regrouped predecessor terms; M = -1: m terms summed one by one (ControlLaw::term, any m);
//! coordination none: M = 0. xb, csb: the new position and the CS flag of the vehicle behind (its
//! pair), replaced by i's own for the next call; any collects the lanes where the pair hit.
template <Coordination C, Integrator I, bool Stop, int M>
PLATOON_INLINE void move_follower(const KernelConfig& k, const StepConstants& c, const Law& law,
                                  const BlockRows& r, int i, int m, VD& xb, VD& csb, MD& any) {
  const std::ptrdiff_t o = i * r.stride;
  const VD x = load(r.x + o), v = load(r.v + o), cs = load(r.cs + o);
  const MD frozen = (cs != 0.0) | (csb != 0.0);
  VD ub, xn, vn, an;
  if constexpr (C == Coordination::none) {
    ub = -load(r.D + o);  // full braking, no lag
    lane::direct_step<I, true>(c.h, c.half_h2, x, v, ub, xn, vn);
    an = ub;
  } else {
    VD command;
    if constexpr (M > 0) {
      VD sum_a = load(r.a + o - r.stride), sum_v = load(r.v + o - r.stride),
         sum_x = load(r.x + o - r.stride);
      for (int q = 2; q <= M; ++q) {
        sum_a += load(r.a + o - q * r.stride);
        sum_v += load(r.v + o - q * r.stride);
        sum_x += load(r.x + o - q * r.stride);
      }
      command =
          lane::regrouped_law(law.ka, law.kv, law.kp, sum_a, sum_v,
                              sum_x - static_cast<double>(M) * x, law.v_gain[M], v, law.offset[M]);
    } else {
      command = 0.0 + lane::law_term(law.ka, law.kv, law.kp, k.spacing_m[1], k.headway_s[1], x, v,
                                     load(r.x + o - r.stride), load(r.v + o - r.stride),
                                     load(r.a + o - r.stride));
      for (int q = 2; q <= m; ++q)
        command += lane::law_term(law.ka, law.kv, law.kp, k.spacing_m[q], k.headway_s[q], x, v,
                                  load(r.x + o - q * r.stride), load(r.v + o - q * r.stride),
                                  load(r.a + o - q * r.stride));
    }
    ub = lane::saturate(command, load(r.D + o));
    lagged<I>(c, x, v, load(r.a + o), ub, xn, vn, an);
  }
  if constexpr (Stop) lane::stop_follower(lane::Open{}, x, v, ub, xn, vn, an);
  lane::freeze(frozen, x, xn, vn, an);
  store(r.x + o, xn);
  store(r.v + o, vn);
  // Without coordination nobody reads a follower's acceleration (a = -D_i, no lag): not stored.
  if constexpr (C != Coordination::none) store(r.a + o, an);
  any |= lane::hits(csb, xb, xn);
  xb = xn;
  csb = cs;
}

//! Moves the leader of a block one step: a = -D0 until at rest (the paper), or -D0 through the
//! lag; then checks the pair (1, 0).
template <Integrator I, bool LeaderLag>
PLATOON_INLINE void move_leader(const StepConstants& c, double D0, const BlockRows& r, VD xb,
                                VD csb, MD& any) {
  const VD x = load(r.x), v = load(r.v), a = load(r.a);
  VD xn, vn, an;
  lane::leader_step<I, LeaderLag, true>(c.h, c.half_h2,
                                        I == Integrator::paper ? c.rk4_gain : c.decay, c.v_gain,
                                        c.x_gain, D0, x, v, a, xn, vn, an);
  lane::freeze(csb != 0.0, x, xn, vn, an);
  store(r.x, xn);
  store(r.v, vn);
  store(r.a, an);
  any |= lane::hits(csb, xb, xn);
}

//! A first hit of pair l (follower l reaches vehicle l - 1) after the step that ends at step count
//! step1 (per lane) sets CS, RV and CT; RV and CT were 0 until then, so adding is setting.
__attribute__((noinline)) void record_hits(const BlockRows& r, int followers, VD step1) {
  for (int l = 1; l <= followers; ++l) {
    const std::ptrdiff_t o = l * r.stride;
    VD cs = load(r.cs + o), rv = load(r.rv + o), ct = load(r.ct + o);
    lane::record_hit(load(r.x + o), load(r.x + o - r.stride), load(r.v + o),
                     load(r.v + o - r.stride), step1, cs, rv, ct);
    store(r.cs + o, cs);
    store(r.rv + o, rv);
    store(r.ct + o, ct);
  }
}

//! One step of every vehicle of a block; returns the lanes where some pair hit. R: the law's terms
//! for the followers with at least R vehicles ahead (1..3 regrouped; -1: r > 3, term by term).
template <Coordination C, Integrator I, bool Stop, bool LeaderLag, int R>
PLATOON_INLINE MD step_block(const KernelConfig& k, const StepConstants& c, const Law& law,
                             double D0, const BlockRows& r) {
  // Back to front: follower i reads its predecessors' step-k state, still in place because they
  // move after it (a Jacobi update without a copy).
  VD xb = splat(-std::numeric_limits<double>::infinity()), csb{};  // nothing behind N
  MD any{};
  int i = k.followers;
  if constexpr (C == Coordination::none) {
    for (; i >= 1; --i) move_follower<C, I, Stop, 0>(k, c, law, r, i, 0, xb, csb, any);
  } else {
    if constexpr (R > 0) {
      for (; i >= R; --i) move_follower<C, I, Stop, R>(k, c, law, r, i, R, xb, csb, any);
    } else {
      for (; i > 3; --i)
        move_follower<C, I, Stop, -1>(k, c, law, r, i, k.r < i ? k.r : i, xb, csb, any);
    }
    // The first followers have fewer than R vehicles ahead: min(r, i) = i terms.
    for (; i >= 1; --i) {
      if (i == 3)
        move_follower<C, I, Stop, 3>(k, c, law, r, i, 3, xb, csb, any);
      else if (i == 2)
        move_follower<C, I, Stop, 2>(k, c, law, r, i, 2, xb, csb, any);
      else
        move_follower<C, I, Stop, 1>(k, c, law, r, i, 1, xb, csb, any);
    }
  }
  move_leader<I, LeaderLag>(c, D0, r, xb, csb, any);
  return any;
}

//! The lanes being stepped: W slots, each running one sample at a time, from the batch's queue.
//! A slot whose sample reached K steps, or was certified early (kernel/horizon_bound.h), hands
//! its CS, RV and CT to the batch's rows and takes the next sample, so the vector keeps working.
class SlotQueue {
 public:
  static constexpr int W = Lanes<double>::width;

  SlotQueue(const KernelConfig& k, BatchState& s) : k_(k), s_(s) {
    const std::ptrdiff_t rows = static_cast<std::ptrdiff_t>(s.followers + 2) * kLanePadding;
    double* base = s.slots.data();
    rows_ = BlockRows{base,
                      base + rows,
                      base + 2 * rows,
                      base + 3 * rows,
                      base + 4 * rows,
                      base + 5 * rows,
                      base + 6 * rows,
                      kLanePadding};
    for (int j = 0; j < W; ++j) sample_[j] = -1;
    for (int j = 0; j < W; ++j) take_next(j);
  }
  const BlockRows& rows() const { return rows_; }
  bool active() const { return active_ > 0; }
  //! Step counts of the slots' samples (idle slots: -inf, so they never reach K).
  VD& steps() { return steps_; }

  //! Hands over the samples that reached K steps, and every check_steps the certified ones.
  void retire(std::int64_t step, std::vector<double>& scratch) {
    const MD done = steps_ >= static_cast<double>(k_.steps);
    const bool check = k_.horizon && step % k_.horizon_check_steps == 0;
    if (!check && !any_lane(done)) return;
    for (int j = 0; j < W; ++j) {
      if (sample_[j] < 0) continue;
      if (done[j] ||
          (check && k_.horizon->certifies(rows_.x + j, rows_.v + j, rows_.a + j, rows_.D + j,
                                          rows_.cs + j, rows_.stride, scratch))) {
        hand_over(j);
        take_next(j);
      }
    }
  }

 private:
  void hand_over(int j) {
    const std::size_t sample = static_cast<std::size_t>(sample_[j]);
    s_.sample_steps += static_cast<std::int64_t>(steps_[j]);
    for (int l = 1; l <= s_.followers; ++l) {
      const std::ptrdiff_t o = l * rows_.stride + j;
      s_.row(s_.cs, l)[sample] = rows_.cs[o];
      s_.row(s_.rv, l)[sample] = rows_.rv[o];
      s_.row(s_.ct, l)[sample] = rows_.ct[o];
    }
  }
  void take_next(int j) {
    if (next_ >= s_.count) {
      if (sample_[j] >= 0) --active_;
      sample_[j] = -1;
      steps_[j] = -std::numeric_limits<double>::infinity();
      return;
    }
    if (sample_[j] < 0) ++active_;
    const int sample = next_++;
    sample_[j] = sample;
    steps_[j] = 0;
    for (int i = 0; i <= s_.followers + 1; ++i) {
      const std::ptrdiff_t o = i * rows_.stride + j;
      rows_.x[o] = s_.row(s_.x, i)[sample];
      rows_.v[o] = s_.row(s_.v, i)[sample];
      rows_.a[o] = s_.row(s_.a, i)[sample];
      rows_.D[o] = s_.row(s_.D, i)[sample];
      rows_.cs[o] = rows_.rv[o] = rows_.ct[o] = 0.0;
    }
  }

  const KernelConfig& k_;
  BatchState& s_;
  BlockRows rows_;
  int sample_[W];  //!< the sample each slot runs (its lane in the batch's rows), -1: idle
  int next_ = 0, active_ = 0;
  VD steps_{};
  static_assert(W <= kLanePadding, "BatchState::slots holds kLanePadding lanes");
};

//! Runs every sample of the batch through the slots. Returns false when cancelled.
template <Coordination C, Integrator I, bool Stop, bool LeaderLag, int R>
bool run_queue(const KernelConfig& k, BatchState& s) {
  // Local copies: the compiler then knows that the row stores do not change them.
  const StepConstants c = k.step;
  const Law law = Law::make(k);
  const double D0 = k.D0_mps2;
  const int N = k.followers;
  std::vector<double> scratch;  // the horizon bound's, allocated once per batch
  SlotQueue q(k, s);
  if (k.steps <= 0) return true;  // nothing to step: the outcomes are the zeros run() wrote
  const BlockRows& r = q.rows();
  for (std::int64_t step = 0; q.active(); ++step) {
    // Cancellation is seen every kCancelCheckSteps steps, so even very long samples stop promptly.
    if (k.cancel && step % kCancelCheckSteps == 0 && k.cancel->load(std::memory_order_relaxed))
      return false;
    const MD any = step_block<C, I, Stop, LeaderLag, R>(k, c, law, D0, r);
    q.steps() += 1.0;
    if (any_lane(any)) record_hits(r, N, q.steps());
    q.retire(step + 1, scratch);
  }
  return true;
}

}  // namespace
}  // namespace PLATOON_KERNEL_NS

void PLATOON_KERNEL_ENTRY(const KernelConfig& k, BatchState& s) {
  auto run = [&]<Coordination C, Integrator I, bool Stop, bool LeaderLag, int R>() {
    // Without coordination there are no terms (R = 0); with it, R = 1..3, or -1 for r > 3.
    if constexpr ((C == Coordination::none) == (R == 0))
      if (!PLATOON_KERNEL_NS::run_queue<C, I, Stop, LeaderLag, R>(k, s)) s.cancelled = true;
  };
  dispatch(run, coordination_choice(k.coordination), integrator_choice(k.options.integrator),
           flag(k.options.followers_stop_at_rest), flag(k.options.leader_lag), terms_choice(k));
}

}  // namespace platoon
