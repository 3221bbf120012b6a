// The drivers of the kernel's step body (kernel/step_body.inc): how a batch's samples go through
// blocks of lanes, and the entry points that pick a Plan once per batch. Included inside the
// kernel_<isa>.cpp files, which define PLATOON_KERNEL_NS, PLATOON_KERNEL_VECTOR_BYTES,
// PLATOON_KERNEL_ISA and PLATOON_KERNEL_PART (the entries they compile: kernel_entries.inc).
//
// Two drivers, one body:
//  - lockstep: a block of W samples runs every step together, then the next W. Every lane is at
//    the same step, which is what the per-step state of a measured feed needs (message rings
//    indexed by beacon, the radar's measuring steps, draws indexed by the step);
//  - the slot queue (double, the ideal feed, where kernel/horizon_bound.h's early exit applies):
//    W slots, each running one sample at a time, a slot taking the next sample as soon as its own
//    reached K steps or was certified, so the vector keeps working. Its lanes are at different
//    steps (PerLane clock); only the leader's profile reads it.
// A sample's outcome depends on nothing but the sample, whichever driver, block, slot and step.
#pragma once

#include <algorithm>
#include <limits>

#include "kernel/batch_kernel.h"
#include "kernel/horizon_bound.h"
#include "kernel/message_lanes.inc"
#include "kernel/static_dispatch.h"
#include "kernel/step_body.inc"

namespace platoon {
namespace PLATOON_KERNEL_NS {
namespace {

//! A block's records and buffers in the value type T.
template <class T>
struct Block {
  static constexpr int W = Lanes<T>::width;
  BlockMemory<T>& mem;
  Records<T, W> recs{mem.records.data()};
  BodyBuffers<T> buf{{mem.ring.data(), mem.held.data(), mem.zeros.data()}, mem.delay.data(), {}};

  explicit Block(BlockMemory<T>& m) : mem(m) {}
};

//! Lane j of a block takes the start of batch lane `lane` (model/vehicle_draw.h's parameters, in
//! BatchState's rows): x_i = -i (d + hw v0), v_i = v0, a_i = 0 (the leader's: its profile's first
//! value, or 0 with leader_lag), CS = 0; in float the gaps x_{i-1} - x_i (in double, then
//! rounded) and travels of 0.
template <class T>
void init_lane(const KernelConfig& k, const BatchState& s, Block<T>& blk, int j, int lane) {
  constexpr int W = Lanes<T>::width;
  const int N = k.followers;
  const double p0 = LeaderStage::profile(k.dynamics.leader, k.D0_mps2, 0, 0.0);
  const double a0 = k.options.leader_lag ? 0.0 : (k.v0_mps > 0 ? p0 : 0.0);
  const auto x_of = [&](int i) {
    return i <= N ? -i * k.gap0_m : -std::numeric_limits<double>::infinity();
  };
  for (int i = 0; i <= N + 1; ++i) {
    T* r = blk.recs.rec(i);
    const auto set = [&](Field f, double value) {
      r[static_cast<int>(f) * W + j] = static_cast<T>(value);
    };
    for (int f = 0; f < kFields; ++f) r[f * W + j] = T{};  // every field a stage keeps: 0
    const double x = x_of(i);
    if constexpr (std::is_same_v<T, float>) {
      set(Field::gap, i > 0 ? x_of(i - 1) - x : 0.0);
    } else {
      set(Field::x, x);
    }
    set(Field::v, i <= N ? k.v0_mps : 0.0);
    set(Field::a, i == 0 ? a0 : 0.0);
    set(Field::D, s.row(s.D, i)[lane]);
    // The rows the batch keeps (kernel/batch_kernel.cpp, BatchState::resize).
    if (!s.gain0.empty()) {
      set(Field::gain0, s.row(s.gain0, i)[lane]);
      set(Field::gain1, s.row(s.gain1, i)[lane]);
      set(Field::gain2, s.row(s.gain2, i)[lane]);
    }
    set(Field::connected, s.connected.empty() ? 1.0 : s.row(s.connected, i)[lane]);
    set(Field::truck, s.truck.empty() ? 0.0 : s.row(s.truck, i)[lane]);
    if (i == 0) set(Field::profile, p0);
    blk.mem.rv[static_cast<std::size_t>(i * W + j)] = 0.0;
    blk.mem.ct[static_cast<std::size_t>(i * W + j)] = 0.0;
  }
  for (int i = 0; i <= s.followers + 1; ++i)
    blk.mem.score[static_cast<std::size_t>(i * W + j)] = -std::numeric_limits<double>::infinity();
  blk.mem.sample_lo[static_cast<std::size_t>(j)] = s.sample_lo[static_cast<std::size_t>(lane)];
  blk.mem.sample_hi[static_cast<std::size_t>(j)] = s.sample_hi[static_cast<std::size_t>(lane)];
}

//! What is the same in every lane at the start (lockstep): the steady past in the rings and the
//! held messages (model/information_channel.h: message m < 0 of vehicle i was sent at step m B
//! with x = x_i(0) + v0 (m B h), v = v0, a = 0; the ring holds m = -S .. -1, each link the newest
//! that arrived before step 0, m = floor((-1 - L) / B) = -C), no command in the dead time yet.
template <class T>
void init_block(const KernelConfig& k, const Consts<T>& c, Block<T>& blk) {
  constexpr int W = Lanes<T>::width;
  const int N = k.followers;
  BlockMemory<T>& m = blk.mem;
  std::fill(m.delay.begin(), m.delay.end(), T{});
  std::fill(m.zeros.begin(), m.zeros.end(), T{});
  if (k.informed()) {
    const std::int64_t B = c.B, C = c.Lat / B + 1, S = c.S;
    const double step_h = k.step.h;
    const auto past = [&](int i, std::int64_t msg) {
      return -i * k.gap0_m + k.v0_mps * (static_cast<double>(msg * B) * step_h);
    };
    // A position as the lanes keep it: absolute (double) or the travel from t = 0 (float).
    const auto position = [&](int i, double x) {
      return static_cast<T>(std::is_same_v<T, float> ? x - c.origin[static_cast<std::size_t>(i)]
                                                      : x);
    };
    for (std::int64_t msg = -S; msg < 0; ++msg) {
      const std::int64_t slot = msg + S;  // msg mod S for msg in -S .. -1
      for (int i = 0; i <= N; ++i) {
        T* r = m.ring.data() + (static_cast<std::size_t>(slot) * (N + 1) + i) * kRingFields * W;
        std::fill_n(r, W, position(i, past(i, msg)));
        std::fill_n(r + W, W, static_cast<T>(k.v0_mps));
        std::fill_n(r + 2 * W, W, T{});
      }
    }
    if (k.feed == Feed::lossy) {
      for (int i = 1; i <= N; ++i)
        for (int q = 1; q <= k.r && q <= i; ++q) {
          T* h = m.held.data() + (static_cast<std::size_t>(i - 1) * k.r + (q - 1)) * kHeldFields * W;
          std::fill_n(h, W, position(i - q, past(i - q, -C)));
          std::fill_n(h + W, W, static_cast<T>(k.v0_mps));
          std::fill_n(h + 2 * W, W, T{});
          std::fill_n(h + 3 * W, W, static_cast<T>(static_cast<double>(-C * B)));
          std::fill_n(h + 4 * W, W, T{});
        }
    }
  }
}

//! Lanes 0 .. n - 1 of a block hand their outcomes to batch lanes lane0 ...
template <class T>
void hand_over(BatchState& s, const Block<T>& blk, int lane0, int n, int j0 = 0) {
  constexpr int W = Lanes<T>::width;
  for (int l = 1; l <= s.followers; ++l) {
    const T* r = blk.recs.rec(l);
    for (int j = j0; j < j0 + n; ++j) {
      const std::size_t at = static_cast<std::size_t>(l * W + j);
      s.row(s.cs, l)[lane0 + j - j0] = r[static_cast<int>(Field::cs) * W + j] != 0 ? 1.0 : 0.0;
      s.row(s.rv, l)[lane0 + j - j0] = blk.mem.rv[at];
      s.row(s.ct, l)[lane0 + j - j0] = blk.mem.ct[at];
      s.row(s.score, l)[lane0 + j - j0] = blk.mem.score[at];
    }
  }
}

//! One step of a measured feed's what-a-follower-knows, before the vehicles move, and the step's
//! RadarRead and number of terms; then the vehicles. Returns the lanes where some pair hit.
template <class P>
typename P::M lockstep_step(const Consts<typename P::T>& c, Block<typename P::T>& blk,
                            StepView& st) {
  using T = typename P::T;
  constexpr int W = P::W;
  const std::int64_t k = st.k;
  BlockMemory<T>& m = blk.mem;
  const Lockstep clock{k};
  bool measures = true;
  if constexpr (P::measured) {
    const Feeds<T>& f = blk.buf.feeds;
    if constexpr (P::F != Feed::direct) {
      if (c.S > 0 && k % c.B == 0) broadcast<T>(c, blk.recs, f, floor_mod(k / c.B, c.S));
    }
    if constexpr (P::F == Feed::delayed) {
      const std::int64_t msg = floor_div(k - c.Lat, c.B);  // the newest message arrived by now
      st.slot = floor_mod(msg, c.S);
      const std::int64_t age = k - msg * c.B;
      st.age_s = static_cast<double>(age) * c.h;
      st.fresh = HoldStage::usable(c.degrade, age, c.max_age_steps);
      if (c.kinematic && st.fresh && c.r >= 2) advance_messages<T>(c, blk.recs, f, st);
    }
    if constexpr (P::F == Feed::lossy) {
      if ((k - c.Lat) % c.B == 0) {
        const std::int64_t msg = (k - c.Lat) / c.B;
        const std::uint32_t* lo = m.sample_lo.data();
        const std::uint32_t* hi = m.sample_hi.data();
        if (c.loss == LossModel::bernoulli)
          arrivals<T, LossModel::bernoulli, false>(c, blk.recs, f, m.words.data(), lo, hi, msg);
        else if (msg == 0)
          arrivals<T, LossModel::gilbert_elliott, true>(c, blk.recs, f, m.words.data(), lo, hi, msg);
        else
          arrivals<T, LossModel::gilbert_elliott, false>(c, blk.recs, f, m.words.data(), lo, hi,
                                                         msg);
      }
    }
    measures = !P::sampled || k % c.P == 0;
    if constexpr (P::noise) {
      if (measures) {
        const auto index = static_cast<std::uint64_t>(k);
        noise_normals<W>(c.N, c.key0, c.key1, rng_counter_word1(0, index),
                         rng_counter_word3(Stream::radar_noise, index), m.sample_lo.data(),
                         m.sample_hi.data(), m.words.data(), m.noise.data());
        st.noise = m.noise.data();
      }
    }
  }
  // The lockstep driver (the only one with brakes) runs k = 0, 1, ... in order for each block.
  if constexpr (P::brakes) {
    if (k == 0)
      blk.buf.slots = DelaySlots::at(0, c.dead_car, c.dead_truck, c.delay_slots);
    else
      blk.buf.slots.advance(c.delay_slots);
  }
  // A stale delayed message (degrade) leaves every follower one term, the same for the step.
  const bool one_term = P::F == Feed::delayed && !st.fresh;
  const auto vehicles = [&]<RadarRead RR>() {
    if constexpr (P::R > 1 || P::R == -1) {
      if (one_term) return step_vehicles<P, RR, 1>(c, st, clock, blk.recs, blk.buf);
    }
    return step_vehicles<P, RR, P::R>(c, st, clock, blk.recs, blk.buf);
  };
  if constexpr (!P::sampled)
    return vehicles.template operator()<RadarRead::live>();
  else if (measures)
    return vehicles.template operator()<RadarRead::sample>();
  else
    return vehicles.template operator()<RadarRead::held>();
}

//! The lockstep driver: W samples at a time through every step. Returns false when cancelled.
template <class P>
bool run_lockstep(const KernelConfig& k, BatchState& s, BlockMemory<typename P::T>& mem) {
  const Consts<typename P::T> c = Consts<typename P::T>::make(k);
  constexpr int W = P::W;
  Block<typename P::T> blk(mem);
  for (int lane0 = 0; lane0 < s.count; lane0 += W) {
    const int n = std::min(W, s.count - lane0);
    for (int j = 0; j < W; ++j) init_lane(k, s, blk, j, lane0 + j);  // padding: the last sample
    init_block(k, c, blk);
    StepView st;
    for (std::int64_t step = 0; step < c.K; ++step) {
      if (k.cancel && step % kCancelCheckSteps == 0 && k.cancel->load(std::memory_order_relaxed))
        return false;
      st.k = step;
      st.step_d = static_cast<double>(step);
      const typename P::M any = lockstep_step<P>(c, blk, st);
      if (any_lane(any)) record_hits(c, blk.recs, mem.rv.data(), mem.ct.data(),
                                     static_cast<double>(step + 1));
      if (c.score_from > 0) keep_score(c, blk.recs, mem.score.data());
    }
    hand_over(s, blk, lane0, n);
    s.sample_steps += c.K * n;
  }
  return true;
}

//! The slot queue (double, the ideal feed): W slots, each running one sample at a time from the
//! batch's queue. A slot whose sample reached K steps, or was certified early
//! (kernel/horizon_bound.h), hands its CS, RV and CT to the batch's rows and takes the next sample.
template <class P>
class SlotQueue {
 public:
  static constexpr int W = P::W;
  using V = typename P::V;
  using MV = typename P::M;

  SlotQueue(const KernelConfig& k, BatchState& s, Block<double>& blk) : k_(k), s_(s), blk_(blk) {
    static_assert(!P::gap_form && !P::measured && !P::brakes);
    for (int j = 0; j < W; ++j) blk_.mem.sample[static_cast<std::size_t>(j)] = -1;
    for (int j = 0; j < W; ++j) take_next(j);
  }
  bool active() const { return active_ > 0; }
  //! Step counts of the slots' samples (idle slots: -inf, so they never reach K).
  V& steps() { return steps_; }

  //! Hands over the samples that reached K steps, and every check_steps the certified ones.
  void retire(std::int64_t step, std::vector<double>& scratch) {
    const MV done = steps_ >= static_cast<double>(k_.steps);
    const bool check = k_.horizon && step % k_.horizon_check_steps == 0;
    if (!check && !any_lane(done)) return;
    const double* r0 = blk_.recs.rec(0);
    const std::ptrdiff_t stride = kFields * W;
    const auto field = [&](Field f, int j) { return r0 + static_cast<int>(f) * W + j; };
    for (int j = 0; j < W; ++j) {
      if (blk_.mem.sample[static_cast<std::size_t>(j)] < 0) continue;
      if (done[j] ||
          (check && k_.horizon->certifies(field(Field::x, j), field(Field::v, j),
                                          field(Field::a, j), field(Field::D, j),
                                          field(Field::cs, j), stride, scratch))) {
        s_.sample_steps += static_cast<std::int64_t>(steps_[j]);
        hand_over(s_, blk_, blk_.mem.sample[static_cast<std::size_t>(j)], 1, j);
        take_next(j);
      }
    }
  }

 private:
  void take_next(int j) {
    int& sample = blk_.mem.sample[static_cast<std::size_t>(j)];
    if (next_ >= s_.count) {
      if (sample >= 0) --active_;
      sample = -1;
      steps_[j] = -std::numeric_limits<double>::infinity();
      return;
    }
    if (sample < 0) ++active_;
    sample = next_++;
    steps_[j] = 0;
    init_lane(k_, s_, blk_, j, sample);
  }

  const KernelConfig& k_;
  BatchState& s_;
  Block<double>& blk_;
  int next_ = 0, active_ = 0;
  V steps_{};
};

//! Runs every sample of the batch through the slots. Returns false when cancelled.
template <class P>
bool run_slots(const KernelConfig& k, BatchState& s, BlockMemory<double>& mem) {
  const Consts<double> c = Consts<double>::make(k);
  Block<double> blk(mem);
  std::vector<double> scratch;  // the horizon bound's, allocated once per batch
  SlotQueue<P> q(k, s, blk);
  if (c.K <= 0) return true;  // nothing to step: the outcomes are the zeros init_lane wrote
  const StepView st;
  for (std::int64_t step = 0; q.active(); ++step) {
    // Cancellation is seen every kCancelCheckSteps steps, so even very long samples stop promptly.
    if (k.cancel && step % kCancelCheckSteps == 0 && k.cancel->load(std::memory_order_relaxed))
      return false;
    const PerLane<typename P::V> clock{q.steps()};
    const typename P::M any = step_vehicles<P, RadarRead::live, P::R>(c, st, clock, blk.recs,
                                                                      blk.buf);
    q.steps() += 1.0;
    if (any_lane(any)) record_hits(c, blk.recs, mem.rv.data(), mem.ct.data(), q.steps());
    q.retire(step + 1, scratch);
  }
  return true;
}

//! The Plan of a batch, as template arguments (static_dispatch.h), for the feeds in Feeds...: the
//! entry of one translation unit (kernel_<isa>.cpp compiles the ideal feed, kernel_measured_...
//! the others, so that they build in parallel). The measured feeds sum their terms one by one
//! whatever their number, so they are compiled for r = 1 (no V2V term) and for any r (R = -1,
//! the brakes stage with it), which keeps the instantiations of the build to what measures
//! differently.
template <class T, Feed... Feeds>
void run_batch(const KernelConfig& k, BatchState& s, BlockMemory<T>& mem) {
  constexpr bool ideal_unit = ((Feeds == Feed::ideal) || ...);
  auto run = [&]<Coordination C, Integrator I, int R, Feed F, bool Noise, bool Mixed,
                 bool Sampled, bool Stop, bool Brakes>() {
    if constexpr ((C == Coordination::none) != (R == 0)) {
      return;
    } else if constexpr (C == Coordination::none && (F != Feed::ideal || Noise || Mixed || Sampled)) {
      return;  // no law: nothing to know
    } else if constexpr (F != Feed::ideal && (Stop || R == 2 || R == 3 || (R == 1 && Brakes))) {
      return;  // a measured feed reads the stop option as a mask, and compiles R = 1 and -1
    } else if constexpr (F == Feed::ideal && (Noise || Mixed || Sampled)) {
      return;  // the ideal feed knows the true state
    } else {
      using P = Plan<T, C, I, R, F, Noise, Mixed, Sampled, Stop, Brakes>;
      bool done;
      if constexpr (std::is_same_v<T, double> && F == Feed::ideal && !Brakes)
        done = k.horizon && k.score_from == 0 ? run_slots<P>(k, s, mem) : run_lockstep<P>(k, s, mem);
      else
        done = run_lockstep<P>(k, s, mem);
      if (!done) s.cancelled = true;
    }
  };
  if constexpr (ideal_unit) {
    dispatch(run, coordination_choice(k.coordination), integrator_choice(k.options.integrator),
             terms_choice(k), OneOf<Feed, Feed::ideal>{k.feed}, flag(false), flag(false),
             flag(false), flag(k.options.followers_stop_at_rest), flag(k.brakes()));
  } else {
    const OneOf<int, 1, -1> terms{k.r == 1 && !k.brakes() ? 1 : -1};
    dispatch(run, OneOf<Coordination, Coordination::cacc>{k.coordination},
             integrator_choice(k.options.integrator), terms, OneOf<Feed, Feeds...>{k.feed},
             flag(k.noise()), flag(k.mixed()), flag(k.sampled()), flag(false), flag(k.brakes()));
  }
}

}  // namespace
}  // namespace PLATOON_KERNEL_NS
}  // namespace platoon
