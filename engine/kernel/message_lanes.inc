// What a follower knows that changes between steps, in a block's lanes: the messages (broadcast
// into rings, advanced by their age, arriving or lost on each link) and the radar's noise. The
// lockstep driver (kernel/block_driver.inc) runs these at the start of a step, in the order of
// model/information_channel.h: broadcasts, then arrivals, then (at a radar measurement) every
// follower's noise, before any vehicle moves. Included inside the kernel_<isa>.cpp files after
// law_lanes.inc.
#pragma once

#include "core/rng.h"
#include "kernel/law_lanes.inc"
#include "kernel/philox_lanes.inc"
#include "model/loss_process.h"
#include "model/radar_noise.h"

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

//! Every sender's step-k state into its ring slot (senders 0..N-1; N's messages reach nobody).
template <class T>
void broadcast(const Consts<T>& c, const Records<T, Lanes<T>::width>& b, const Feeds<T>& f,
               std::int64_t slot) {
  constexpr int W = Lanes<T>::width;
  for (int j = 0; j < c.N; ++j) {
    const T* p = b.rec(j);
    T* m = f.ring + (static_cast<std::size_t>(slot) * (c.N + 1) + j) * kRingFields * W;
    store(m, get(p, Field::x));
    store(m + W, get(p, Field::v));
    store(m + 2 * W, get(p, Field::a));
  }
}

//! Delayed feed with kinematic compensation: every link holds the same message of each sender at
//! a step, so it is advanced once per sender (senders 0..N-2, the only ones a q >= 2 term reads)
//! into its record's advanced_x, advanced_v, rather than once per link.
template <class T>
void advance_messages(const Consts<T>& c, const Records<T, Lanes<T>::width>& b, const Feeds<T>& f,
                      const StepView& st) {
  using V = typename Lanes<T>::V;
  constexpr int W = Lanes<T>::width;
  const V age_s = V{} + static_cast<T>(st.age_s);
  for (int sender = 0; sender + 2 <= c.N; ++sender) {
    const T* m = ring_message<T>(c, f, st, sender);
    V x = load(m), v = load(m + W);
    advance(c.age_scale, age_s, x, v, load(m + 2 * W));
    T* p = b.rec(sender);
    put(p, Field::advanced_x, x);
    put(p, Field::advanced_v, v);
  }
}

//! A uniform in [0, 1) from two words of a draw, lane by lane: 53 bits in double
//! (uniform01_of_words, the reference's), 24 bits of the first word in float.
template <class V>
PLATOON_INLINE V lane_uniform(const std::uint32_t* w0, const std::uint32_t* w1) {
  using E = std::remove_cv_t<std::remove_reference_t<decltype(V{}[0])>>;
  constexpr int W = sizeof(V) / sizeof(E);
  alignas(sizeof(V)) E u[W];
  for (int j = 0; j < W; ++j) {
    if constexpr (std::is_same_v<E, float>)
      u[j] = static_cast<float>(static_cast<std::int32_t>(w0[j] >> 8)) * 0x1.0p-24f;
    else
      u[j] = uniform01_of_words(w0[j], w1[j]);
  }
  return load(u);
}

//! Message m reaches every link (i - q -> i) unless lost (model/loss_process.h, the same
//! comparisons on the same uniforms). First: m = 0, where the Gilbert-Elliott chain starts in its
//! stationary distribution. words: the block's scratch for one draw per link.
template <class T, LossModel LM, bool First>
void arrivals(const Consts<T>& c, const Records<T, Lanes<T>::width>& b, const Feeds<T>& f,
              std::uint32_t* words, const std::uint32_t* lo, const std::uint32_t* hi,
              std::int64_t m) {
  using V = typename Lanes<T>::V;
  using MV = typename Lanes<T>::M;
  constexpr int W = Lanes<T>::width;
  const bool from_ring = c.S > 0;
  const std::int64_t slot = from_ring ? floor_mod(m, c.S) : 0;
  const V sent_step = V{} + static_cast<T>(m * c.B);
  // One draw per link, every link of the step in one pass (their rounds overlap).
  thread_local std::vector<DrawCounter> counters;
  if (m >= 0) {
    counters.clear();
    for (int i = 1; i <= c.N; ++i)
      for (int q = 1; q <= (c.r < i ? c.r : i); ++q) {
        const std::uint64_t index = loss_index(q, m);
        counters.push_back({rng_counter_word1(0, index), static_cast<std::uint32_t>(i),
                            rng_counter_word3(Stream::loss, index)});
      }
    philox_block_rows<W>(lo, hi, counters.data(), static_cast<int>(counters.size()), c.key0,
                         c.key1, words);
  }
  int link = 0;
  for (int i = 1; i <= c.N; ++i) {
    const int terms = c.r < i ? c.r : i;
    for (int q = 1; q <= terms; ++q, ++link) {
      const int sender = i - q;
      V mx, mv, ma;
      if (from_ring) {
        const T* msg =
            f.ring + (static_cast<std::size_t>(slot) * (c.N + 1) + sender) * kRingFields * W;
        mx = load(msg), mv = load(msg + W), ma = load(msg + 2 * W);
      } else {  // no latency: the message is the sender's state now
        const T* p = b.rec(sender);
        mx = get(p, Field::x), mv = get(p, Field::v), ma = get(p, Field::a);
      }
      T* h = f.held + (static_cast<std::size_t>(i - 1) * c.r + (q - 1)) * kHeldFields * W;
      if (m < 0) {  // sent before t = 0: never lost
        store(h, mx), store(h + W, mv), store(h + 2 * W, ma), store(h + 3 * W, sent_step);
        continue;
      }
      const std::uint32_t* u = words + static_cast<std::size_t>(link) * 4 * W;
      const V u_chain = lane_uniform<V>(u, u + W);
      MV lost;
      if constexpr (LM == LossModel::bernoulli) {
        lost = u_chain < c.p;  // LossStage::lost_bernoulli
      } else {
        // LossStage::next_bad and lost_in_state, lane by lane (1 = Bad).
        const V one = V{} + 1, zero{};
        const V was_bad = load(h + 4 * W);
        V bad;
        if constexpr (First) {
          bad = u_chain < c.stationary_bad ? one : zero;
        } else {
          const MV leaves = u_chain < (was_bad != zero ? V{} + c.p_bg : V{} + c.p_gb);
          bad = leaves ? one - was_bad : was_bad;
        }
        store(h + 4 * W, bad);
        lost = lane_uniform<V>(u + 2 * W, u + 3 * W) < (bad != V{} ? V{} + c.e_bad : V{} + c.e_good);
      }
      store(h, lost ? load(h) : mx);
      store(h + W, lost ? load(h + W) : mv);
      store(h + 2 * W, lost ? load(h + 2 * W) : ma);
      store(h + 3 * W, lost ? load(h + 3 * W) : sent_step);
    }
  }
}

//! The radar's normals of every follower at a measuring step (model/radar_noise.h): followers
//! 2p - 1 and 2p share one Philox draw p, the odd one taking words 0 and 1, the even one 2 and 3
//! (when N is odd the last draw's words 2 and 3 are transformed and never read). Into
//! noise[(i * 2 + {0: gap, 1: rel}) * W + lane].
template <int W>
void noise_normals(int N, std::uint32_t key0, std::uint32_t key1, std::uint32_t w1,
                   std::uint32_t w3, const std::uint32_t* lo, const std::uint32_t* hi,
                   std::uint32_t* words, float* noise) {
  thread_local std::vector<DrawCounter> counters;
  counters.clear();
  for (int odd = 1; odd <= N; odd += 2) counters.push_back({w1, radar_noise_draw(odd), w3});
  const int draws = static_cast<int>(counters.size());
  philox_block_rows<W>(lo, hi, counters.data(), draws, key0, key1, words);
  for (int p = 0; p < draws; ++p) {
    const std::uint32_t* w = words + static_cast<std::size_t>(p) * 4 * W;
    float* odd = noise + static_cast<std::size_t>(2 * p + 1) * 2 * W;
    float* even = odd + 2 * W;
#pragma omp simd
    for (int j = 0; j < W; ++j) {
      box_muller(w[j], w[W + j], odd[j], odd[W + j]);
      box_muller(w[2 * W + j], w[3 * W + j], even[j], even[W + j]);
    }
  }
}

}  // namespace
}  // namespace PLATOON_KERNEL_NS
}  // namespace platoon
