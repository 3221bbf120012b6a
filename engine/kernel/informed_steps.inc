// The informed step loop of the batch kernel (kernel/informed_config.h), included by
// informed_kernel_<isa>.cpp once per instruction set. The includer defines PLATOON_KERNEL_NS (a
// namespace private to that ISA), PLATOON_KERNEL_VECTOR_BYTES (kernel/philox_rows.inc),
// PLATOON_INFORMED_ENTRY, PLATOON_INFORMED_SINGLE_ENTRY (precision single) and
// PLATOON_INFORMED_DRAWS_ENTRY (the draws alone, for the benchmark's floor: draw_floor at the end).
//
// The loop is written once, on the value type T of its lanes (the rows of InformedView<T>):
//  - double: BatchState's and InformedRows' rows, absolute positions; bit for bit the reference's
//    flags (tests/kernel/informed_kernel_test.cpp);
//  - float (precision single): InformedSingleRows, twice the lanes per vector, in gap form as the
//    fast path's single loop (kernel/batch_steps_single.inc, whose error analysis applies): each
//    follower keeps its gap g_i = x_{i-1} - x_i, updated by the difference of the two
//    displacements over the step, which the radar reads and the collision check tests (g <= 0);
//    positions are travels since t = 0 (x - origin, tens of metres), which only the V2V terms
//    read, as (x_p - x_i) + (origin_p - origin_i). Loss uniforms are 24-bit floats (one word).
//    Not bit-identical to double; validated statistically against it
//    (tests/regression/informed_single_test.cpp), the same bits on every ISA.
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
// noise_normals made from them for every follower at the step's start.
// Lane loops have no lane-dependent branches; what is on (feed, noise, a radar period, mixed
// platoon, integrator, number of terms) is a template parameter, the rest (degrade, kinematic,
// followers_stop_at_rest, leader_lag) is the same for every lane and step and costs a select.
// The per-lane pieces of each stage of what a follower knows (radar, hold or degrade,
// compensation, loss, connectivity) are that stage's lane code (model/channel/*.h).
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <stdexcept>
#include <type_traits>

#include "kernel/batch_kernel.h"
#include "kernel/lane_physics.h"
#include "kernel/lane_vector.inc"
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

//! The lane count of a row of stride `stride`, which BatchState::resize makes a multiple of
//! kLanePadding (16: a vector of floats at AVX-512, so of every vector length): the lane loops run
//! to it, written so that GCC sees its low bits are 0 and emits no remainder loops (scalar and
//! vectorised epilogues, which never ran: 30 % of this file's code, 17 % of its compile time).
inline int whole_vectors(int stride) {
  return stride & -kLanePadding;
}

//! The lanes of a tile in value type T (kernel/batch_kernel.h): the length of every row.
template <class T>
inline constexpr int kTile = informed_tile_lanes(std::is_same_v<T, float>);

//! move_rows' strip: the lanes of two vectors of T at this ISA, at most kLanePadding (16, a
//! vector of floats at AVX-512), which it divides, so that whole_vectors() lanes are whole strips.
template <class T>
inline constexpr int kStrip =
    2 * PLATOON_KERNEL_VECTOR_BYTES / static_cast<int>(sizeof(T)) < kLanePadding
        ? 2 * PLATOON_KERNEL_VECTOR_BYTES / static_cast<int>(sizeof(T))
        : kLanePadding;
static_assert(kLanePadding % kStrip<float> == 0 && kLanePadding % kStrip<double> == 0);

//! A strip's hit flag per lane: all ones once the lane's pair hit, else 0, an integer as wide as
//! T, so that its vector is T's (with a narrower one, GCC vectorised the double rows in
//! half-width vectors) and a comparison mask of lane_vector.inc (any_hit tests it with any_lane).
template <class T>
using HitMask = std::conditional_t<sizeof(T) == 8, std::int64_t, std::int32_t>;

//! The rows from one vehicle's to the next's: one in double (BatchState's layout), a block of
//! kSingleRows in float (InformedSingleRows).
template <class T>
inline constexpr std::size_t kRowsPerVehicle = std::is_same_v<T, float> ? kSingleRows : 1;

//! The vehicle stride in a tile of kTile<T> lanes (the fixed rows').
template <class T>
inline constexpr std::size_t kVehicleStride =
    static_cast<std::size_t>(kTile<T>) * kRowsPerVehicle<T>;

//! The rows the step loop moves, in its value type T (double: BatchState's and InformedRows';
//! float: InformedSingleRows). Each row is L lanes. A row per vehicle (x, v, a, D, cs, gap, dx,
//! the gains, connected, the radar reading, the advanced message) is at [vehicle * VS] from its
//! pointer, VS = vehicle_stride(): in double, row-major as BatchState (VS = L); in float, a block
//! per vehicle (VS = kSingleRows L, the pointers into vehicle 0's block). The other rows (ring,
//! held, zeros, u) are L lanes apiece. Empty rows are null.
template <class T>
struct InformedView {
  static constexpr bool gap_form = std::is_same_v<T, float>;  //!< float: gaps, travels
  int L = 0;  //!< the lanes of a row: the tile, kTile<T> (BatchKernel::run)
  int n = 0;  //!< the lanes the loops run: BatchState::padded (whole vectors)
  T *x, *v, *a, *D, *cs, *u;
  T *gap, *dx;  //!< gap form only
  T *gain0, *gain1, *gain2, *connected;
  T *ring_x, *ring_v, *ring_a, *advanced_x, *advanced_v, *held_x, *held_v, *held_a, *held_sent,
      *chain_bad;
  T *zeros, *radar_gap, *radar_rel;
  const double* origin;  //!< gap form only
  //! The step's hit flags per lane of a strip (informed_loop's): the rows and the leader OR in
  //! theirs
  HitMask<T>* hits = nullptr;

  //! Vehicle `vehicle`'s row of m, a row per vehicle, the vehicle stride given: move_rows', a
  //! constant in the fixed rows (kVehicleStride<T>).
  T* row(T* m, int vehicle, std::size_t stride) const {
    return m + static_cast<std::size_t>(vehicle) * stride;
  }
  T* row(T* m, int vehicle) const { return row(m, vehicle, vehicle_stride()); }
  //! L in double, kSingleRows L in float
  std::size_t vehicle_stride() const { return static_cast<std::size_t>(L) * kRowsPerVehicle<T>; }
};

//! Vehicle `vehicle`'s row R (its pointer in the view: m), the vehicle stride vs and row length
//! lanes given. In float, an offset from the block base x (the fixed rows pass constants, so that
//! all a row's loads are immediate offsets from one register, where one base per row spilled); in
//! double, m's row.
template <SingleRow R, class T>
PLATOON_INLINE T* vehicle_row(const InformedView<T>& w, T* m, int vehicle, std::size_t vs,
                              std::size_t lanes) {
  if constexpr (InformedView<T>::gap_form) {
    (void)m;
    return w.x + static_cast<std::size_t>(vehicle) * vs + static_cast<std::size_t>(R) * lanes;
  } else {
    (void)lanes;
    return w.row(m, vehicle, vs);
  }
}

template <class Vec>
auto* data_or_null(Vec& m) {
  return m.empty() ? nullptr : m.data();
}

InformedView<double> double_view(BatchState& s) {
  InformedRows& r = s.info;
  return {s.stride,
          whole_vectors(s.padded),
          s.x.data(),
          s.v.data(),
          s.a.data(),
          s.D.data(),
          s.cs.data(),
          s.u.data(),
          nullptr,
          nullptr,
          data_or_null(r.gain0),
          data_or_null(r.gain1),
          data_or_null(r.gain2),
          data_or_null(r.connected),
          data_or_null(r.ring_x),
          data_or_null(r.ring_v),
          data_or_null(r.ring_a),
          data_or_null(r.advanced_x),
          data_or_null(r.advanced_v),
          data_or_null(r.held_x),
          data_or_null(r.held_v),
          data_or_null(r.held_a),
          data_or_null(r.held_sent),
          data_or_null(r.chain_bad),
          data_or_null(r.zeros),
          data_or_null(r.radar_gap),
          data_or_null(r.radar_rel),
          nullptr};
}

InformedView<float> single_view(BatchState& s) {
  InformedRows& r = s.info;
  InformedSingleRows& f = r.single;
  const auto L = static_cast<std::size_t>(s.stride);
  // Vehicle 0's row R, or null where its double twin is empty.
  const auto row = [&](SingleRow R, bool present = true) {
    return present ? f.vehicles.data() + static_cast<std::size_t>(R) * L : nullptr;
  };
  return {s.stride,
          whole_vectors(s.padded),
          row(SingleRow::x),
          row(SingleRow::v),
          row(SingleRow::a),
          row(SingleRow::D),
          row(SingleRow::cs),
          f.u.data(),
          row(SingleRow::gap),
          row(SingleRow::dx),
          row(SingleRow::gain0),
          row(SingleRow::gain1),
          row(SingleRow::gain2),
          row(SingleRow::connected, !r.connected.empty()),
          data_or_null(f.ring_x),
          data_or_null(f.ring_v),
          data_or_null(f.ring_a),
          row(SingleRow::advanced_x, !r.advanced_x.empty()),
          row(SingleRow::advanced_v, !r.advanced_v.empty()),
          data_or_null(f.held_x),
          data_or_null(f.held_v),
          data_or_null(f.held_a),
          data_or_null(f.held_sent),
          data_or_null(f.chain_bad),
          data_or_null(f.zeros),
          row(SingleRow::radar_gap, !r.radar_gap.empty()),
          row(SingleRow::radar_rel, !r.radar_rel.empty()),
          f.origin.data()};
}

//! precision single: the float rows at the start of a batch, from the double ones that
//! BatchKernel::run and init_informed filled: travels (x - origin: 0 for the vehicles, the steady
//! past's v0 m B h for the messages), gaps (behind the last follower +inf: the sentinel's), and
//! everything else as it is (CS, dx, the radar reading and the advanced messages 0).
void load_single(BatchState& s) {
  InformedRows& r = s.info;
  InformedSingleRows& f = r.single;
  const InformedView<float> w = single_view(s);
  const int L = s.stride, N = s.followers;
  for (int i = 0; i <= N + 1; ++i) f.origin[i] = i <= N ? s.row(s.x, i)[0] : 0.0;
  std::fill(f.vehicles.begin(), f.vehicles.end(), 0.0f);
  // A row per vehicle, in double [vehicle * L + lane], into the vehicle blocks.
  const auto to_block = [&](float* out, const AlignedDoubles& in) {
    if (!out) return;
    for (int i = 0; i <= N + 1; ++i)
      for (int j = 0; j < L; ++j) w.row(out, i)[j] = static_cast<float>(s.row(in, i)[j]);
  };
  to_block(w.v, s.v), to_block(w.a, s.a), to_block(w.D, s.D);
  to_block(w.gain0, r.gain0), to_block(w.gain1, r.gain1), to_block(w.gain2, r.gain2);
  to_block(w.connected, r.connected);
  for (int i = 1; i <= N + 1; ++i)
    for (int j = 0; j < L; ++j)
      w.row(w.gap, i)[j] = static_cast<float>(s.row(s.x, i - 1)[j] - s.row(s.x, i)[j]);
  const auto to_float = [](AlignedFloats& out, const AlignedDoubles& in) {
    for (std::size_t n = 0; n < in.size(); ++n) out[n] = static_cast<float>(in[n]);
  };
  to_float(f.ring_v, r.ring_v), to_float(f.ring_a, r.ring_a);
  to_float(f.held_v, r.held_v), to_float(f.held_a, r.held_a);
  to_float(f.held_sent, r.held_sent), to_float(f.chain_bad, r.chain_bad);
  std::fill(f.zeros.begin(), f.zeros.end(), 0.0f);
  std::fill(f.u.begin(), f.u.end(), 0.0f);
  // Messages: the sender's travel. Ring [slot * (N + 1) + sender]; links [(i - 1) r + q - 1].
  const std::size_t ring_rows = r.ring_x.size() / static_cast<std::size_t>(L);
  for (std::size_t n = 0; n < ring_rows; ++n)
    for (int j = 0; j < L; ++j)
      f.ring_x[n * L + j] =
          static_cast<float>(r.ring_x[n * L + j] - f.origin[n % static_cast<std::size_t>(N + 1)]);
  const std::size_t links = r.held_x.size() / static_cast<std::size_t>(L);
  const std::size_t terms = N > 0 ? links / static_cast<std::size_t>(N) : 1;
  for (std::size_t n = 0; n < links; ++n) {
    const std::size_t i = n / terms + 1, q = n % terms + 1;
    const double origin = q <= i ? f.origin[i - q] : 0.0;  // links q > i are never read
    for (int j = 0; j < L; ++j)
      f.held_x[n * L + j] = static_cast<float>(r.held_x[n * L + j] - origin);
  }
}

//! One Philox draw per lane of the batch, counter (the lane's sample, counter word 1 w1, vehicle,
//! word 3 w3) under the seed's key, made a row at a time (kernel/philox_rows.inc) into the batch's
//! scratch rows, which it returns.
inline WordRows draw_row(const KernelConfig& k, BatchState& s, std::uint32_t w1, int vehicle,
                         std::uint32_t w3) {
  const WordRows out{s.info.words0.data(), s.info.words1.data(), s.info.words2.data(),
                     s.info.words3.data()};
  philox_rows(s.info.sample_lo.data(), s.info.sample_hi.data(), w1,
              static_cast<std::uint32_t>(vehicle), w3, k.info.key0, k.info.key1, s.padded, out);
  return out;
}

//! Step 0 of a radar measurement: every follower's radar-noise words per lane at the step (counter
//! words w1, w3), the radius's and the angle's, into row i of noise_radius and noise_angle.
//! Followers 2p - 1 and 2p share one Philox draw p (model/radar_noise.h), the odd one taking
//! words 0 and 1, the even one 2 and 3 (when N is odd, the last draw's words 2 and 3 go to the
//! spare row N + 1, which nobody reads).
inline void noise_words(const KernelConfig& k, BatchState& s, std::uint32_t w1, std::uint32_t w3) {
  InformedRows& r = s.info;
  const std::size_t S = static_cast<std::size_t>(s.stride);
  for (int odd = 1; odd <= k.followers; odd += 2) {
    const std::size_t at = odd * S;
    const WordRows out{r.noise_radius.data() + at, r.noise_angle.data() + at,
                       r.noise_radius.data() + at + S, r.noise_angle.data() + at + S};
    philox_rows(r.sample_lo.data(), r.sample_hi.data(), w1, radar_noise_draw(odd), w3, k.info.key0,
                k.info.key1, s.padded, out);
  }
}

//! Box-Muller of n lanes of words (model/radar_noise.h).
inline void box_muller_lanes(const std::uint32_t* __restrict wr, const std::uint32_t* __restrict wa,
                             float* __restrict gap, float* __restrict rel, std::size_t n) {
#pragma omp simd
  for (std::size_t j = 0; j < n; ++j) box_muller(wr[j], wa[j], gap[j], rel[j]);
}

//! The radar-noise normals of every follower at a measuring step, into row i of noise_gap and
//! noise_rel: the words (noise_words), then Box-Muller over all the rows in one lane loop where
//! the rows are whole (a loop per row spent much of its time on its set-up: a tile's row is 4 to 8
//! vectors). The rows' padding lanes and the spare row are transformed too, and never read.
inline void noise_normals(const KernelConfig& k, BatchState& s, std::uint32_t w1,
                          std::uint32_t w3) {
  noise_words(k, s, w1, w3);
  InformedRows& r = s.info;
  const std::size_t S = static_cast<std::size_t>(s.stride),
                    N = static_cast<std::size_t>(k.followers);
  const auto L = static_cast<std::size_t>(whole_vectors(s.padded));
  if (L == S) {
    box_muller_lanes(r.noise_radius.data() + S, r.noise_angle.data() + S, r.noise_gap.data() + S,
                     r.noise_rel.data() + S, N * S);
    return;
  }
  for (std::size_t i = 1; i <= N; ++i)
    box_muller_lanes(r.noise_radius.data() + i * S, r.noise_angle.data() + i * S,
                     r.noise_gap.data() + i * S, r.noise_rel.data() + i * S, L);
}

//! Follower i's radar-noise normals per lane at a measuring step (noise_normals made them), gap
//! and relative speed.
struct NoiseRows {
  const float* gap;
  const float* rel;
};
inline NoiseRows noise_row(const BatchState& s, int i) {
  const std::size_t at = static_cast<std::size_t>(i) * static_cast<std::size_t>(s.stride);
  return {s.info.noise_gap.data() + at, s.info.noise_rel.data() + at};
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
template <class T>
struct TermSource {
  const T* x;
  const T* v;
  const T* a;
  const T* sent;       //!< lossy: the held message's send step
  const T* connected;  //!< the sender's connectivity row (mixed)
  const T* gap;        //!< the direct feed's gap form: the gap row of vehicle i - q + 1 (reach_to)
  T dq, qhw;
  T origin_gap;  //!< gap form, delayed and lossy: origin of the sender - origin of the receiver
};

//! VS, L: the vehicle stride and the row length (w.vehicle_stride() and w.L, or constants:
//! move_rows).
template <class T, Feed F>
PLATOON_INLINE TermSource<T> term_source(const KernelConfig& k, const InformedView<T>& w,
                                         const StepView& view, int i, int q, std::size_t VS,
                                         std::size_t L) {
  const int N = k.followers;
  const int sender = i - q;
  TermSource<T> t{};
  // Every row as the receiver's less q vehicles (q rows of the ring): in the fixed rows, constant
  // offsets from one base per array in double, from one base in float (GCC keeps a register per
  // distinct base).
  const auto back = static_cast<std::ptrdiff_t>(q) * static_cast<std::ptrdiff_t>(VS);
  if constexpr (F == Feed::direct) {
    t.x = vehicle_row<SingleRow::x>(w, w.x, i, VS, L) - back;
    t.v = vehicle_row<SingleRow::v>(w, w.v, i, VS, L) - back;
    t.a = vehicle_row<SingleRow::a>(w, w.a, i, VS, L) - back;
    if constexpr (InformedView<T>::gap_form)
      t.gap = vehicle_row<SingleRow::gap>(w, w.gap, i, VS, L) - back + VS;
  } else if constexpr (F == Feed::delayed) {
    const std::size_t at = (static_cast<std::size_t>(view.slot) * (N + 1) + sender) * L;
    // Terms q >= 2 read the message advanced by its age (advance_messages), or as received.
    const bool advanced = q >= 2 && w.advanced_x;
    t.x = advanced ? vehicle_row<SingleRow::advanced_x>(w, w.advanced_x, sender, VS, L)
                   : w.ring_x + at;
    t.v = advanced ? vehicle_row<SingleRow::advanced_v>(w, w.advanced_v, sender, VS, L)
                   : w.ring_v + at;
    // A stale message (degrade) leaves q = 1 its radar part only: ka times a zero acceleration,
    // the masked term's own arithmetic (and the step loop drops the terms q >= 2).
    t.a = view.fresh ? w.ring_a + at : w.zeros;
  } else {
    const std::size_t at = (static_cast<std::size_t>(i - 1) * k.r + (q - 1)) * L;
    t.x = w.held_x + at;
    t.v = w.held_v + at;
    t.a = w.held_a + at;
    t.sent = w.held_sent + at;
  }
  t.connected =
      w.connected ? vehicle_row<SingleRow::connected>(w, w.connected, i, VS, L) - back : nullptr;
  t.dq = static_cast<T>(k.spacing_m[q]);
  t.qhw = static_cast<T>(k.headway_s[q]);
  if constexpr (InformedView<T>::gap_form && F != Feed::direct)
    t.origin_gap = static_cast<T>(w.origin[sender] - w.origin[i]);
  return t;
}

//! Whether term q's gap x_{i-q} - x_i is the sum of the gaps g_i + ... + g_{i-q+1} (the direct
//! feed in the gap form, as the fast path's float twin: one add per term where travels took two,
//! and a sum of small gaps rather than a difference of long travels) or the message's position
//! less the follower's (x_to).
template <class T, Feed F>
inline constexpr bool kReachByGaps = F == Feed::direct && InformedView<T>::gap_form;

//! The longest row a tile has (informed_tile_lanes): the generic row's per-lane scratch.
inline constexpr int kMaxTileLanes = std::max(kInformedTileLanes, kInformedGenericTileLanes);
static_assert(kInformedSingleTileLanes <= kMaxTileLanes);

//! reach: the gap to the sender of term q - 1 (term 1's: the follower's gap g_i), becomes term
//! q's: reach + g_{i-q+1} (kReachByGaps only).
template <class T>
PLATOON_INLINE T reach_to(const TermSource<T>& t, T& reach, int j) {
  reach = reach + t.gap[j];
  return reach;
}

//! The delayed feed: term q's sources for follower i - 1 from follower i's (the sender one vehicle
//! nearer the front), the same pointers term_source gives, by fixed strides: a row of the ring
//! (LS lanes) per sender, a vehicle (VS) for the advanced messages (q >= 2 and compensation), none
//! for a stale message's zero acceleration. Set up once per range, a row's term sources then cost
//! a few subtractions where term_source's selects on the step's view cost about 25 instructions
//! per follower (perf annotate, float r = 3 beacon).
template <class T>
struct TermStrides {
  std::ptrdiff_t xv = 0, a = 0;

  static TermStrides of(const InformedView<T>& w, const StepView& view, int q, std::size_t VS,
                        std::size_t LS) {
    const auto vs = static_cast<std::ptrdiff_t>(VS), ls = static_cast<std::ptrdiff_t>(LS);
    return {q >= 2 && w.advanced_x ? vs : ls, view.fresh ? ls : 0};
  }
  void next(const InformedView<T>& w, TermSource<T>& t, int receiver, int q, std::size_t VS) const {
    t.x -= xv;
    t.v -= xv;
    t.a -= a;
    if (t.connected) t.connected -= static_cast<std::ptrdiff_t>(VS);
    if constexpr (InformedView<T>::gap_form)
      t.origin_gap = static_cast<T>(w.origin[receiver - q] - w.origin[receiver]);
  }
};

//! x_p - x: the gap to a message's position x_p from the follower's x (absolute positions), or
//! (x_p - x) + (origin_p - origin) from travels (the gap form's delayed and lossy feeds).
template <class T>
PLATOON_INLINE T x_to(const TermSource<T>& t, T x_p, T x) {
  if constexpr (InformedView<T>::gap_form)
    return (x_p - x) + t.origin_gap;
  else
    return x_p - x;
}

//! The scalars every lane loop of a row reads, copied out of the config and the step view so that
//! they are plain values in registers (no loads through references the stores might alias).
template <class T>
struct LaneConstants {
  T ka, kv, kp, h;
  T step_d;     //!< the step, for ages of held messages (lossy)
  T max_age;    //!< in steps
  T age_scale;  //!< 1 with compensation kinematic, 0 without (see v2v_term)
  bool degrade;
  T gap_noise_m, rel_speed_noise_mps;
  NoiseRows noise;  //!< the row's radar-noise normals per lane (noise only; set per row)

  static LaneConstants make(const KernelConfig& k, const StepView& view) {
    const InformedConfig& c = k.info;
    LaneConstants l;
    l.ka = static_cast<T>(k.ka);
    l.kv = static_cast<T>(k.kv);
    l.kp = static_cast<T>(k.kp);
    l.h = static_cast<T>(k.step.h);
    l.step_d = static_cast<T>(view.step_d);
    l.max_age = static_cast<T>(c.stages.hold.max_age_steps);
    l.age_scale = static_cast<T>(c.stages.compensation.age_scale());
    l.degrade = c.stages.hold.degrade;
    l.gap_noise_m = static_cast<T>(c.stages.radar.spec.gap_noise_m);
    l.rel_speed_noise_mps = static_cast<T>(c.stages.radar.spec.rel_speed_noise_mps);
    return l;
  }
};

//! Whether lane j's message for a term is young enough (always, with on_loss hold). The delayed
//! feed's message has the same age in every lane: a stale one is handled per row instead (the
//! step loop then gives the row one term and a zero acceleration), since GCC does not vectorise a
//! select on a condition that is the same in every lane.
template <class T, Feed F>
PLATOON_INLINE bool message_fresh(const LaneConstants<T>& c, const TermSource<T>& t, int j) {
  if constexpr (F == Feed::direct || F == Feed::delayed) {
    return true;
  } else {
    const T age = c.step_d - t.sent[j];
    return HoldStage::usable(c.degrade, age, c.max_age);
  }
}

//! How the radar term reads its gap and relative speed at a step (model/channel/radar.h): a
//! measurement at every step (live), a measurement kept for the steps until the next (sample),
//! or the kept one (held, between measurements). Fixed per step, so a template parameter.
enum class RadarRead { live, sample, held };

//! Follower i's kept radar reading (a radar period only): rows of radar_gap and radar_rel.
template <class T>
struct RadarRows {
  T* gap;
  T* rel;
};

//! Term q = 1 in lane j: radar gap and relative speed (plus noise), the predecessor's a by V2V.
//! The true gap: xr - x from positions, or the follower's own gap row gi in the gap form.
template <class T, Feed F, bool Noise, bool Mixed, RadarRead R>
PLATOON_INLINE T radar_term(const LaneConstants<T>& c, const TermSource<T>& t, const T* xr,
                            const T* vr, const T* gi, const T* conn_i, RadarRows<T> kept, int j,
                            T x, T v) {
  T gap, rel;
  if constexpr (R == RadarRead::held) {
    gap = kept.gap[j];
    rel = kept.rel[j];
  } else {
    if constexpr (InformedView<T>::gap_form)
      gap = gi[j];
    else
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
  bool accel = message_fresh<T, F>(c, t, j);
  if constexpr (Mixed) accel = accel & ConnectivityStage::linked(conn_i[j], t.connected[j]);
  return ControlLaw::masked_term<T>(c.ka, c.kv, c.kp, t.dq, t.qhw, v, gap, rel, t.a[j], true,
                                    accel);
}

//! Term q >= 2 in lane j: everything by V2V, advanced by the message's age when kinematic.
template <class T, Feed F, bool Mixed>
PLATOON_INLINE T v2v_term(const LaneConstants<T>& c, const TermSource<T>& t, const T* conn_i, int j,
                          T x, T v, T& reach) {
  T xm = t.x[j], vm = t.v[j];
  const T am = t.a[j];
  if constexpr (F == Feed::lossy) {  // direct: age 0; delayed: advanced once per sender
    // Without compensation the age is taken as 0, which leaves the message as it is (x + 0 + 0,
    // v + 0): a product instead of a select on a flag the same in every lane (see message_fresh).
    const T age_s = (c.step_d - t.sent[j]) * c.h;
    CompensationStage::advance(c.age_scale, age_s, xm, vm, am);
  }
  bool ok = message_fresh<T, F>(c, t, j);
  if constexpr (Mixed) ok = ok & ConnectivityStage::linked(conn_i[j], t.connected[j]);
  T gap;
  if constexpr (kReachByGaps<T, F>)
    gap = reach_to(t, reach, j);
  else
    gap = x_to(t, xm, x);
  return ControlLaw::masked_term<T>(c.ka, c.kv, c.kp, t.dq, t.qhw, v, gap, vm - v, am, ok, ok);
}

//! A moved vehicle's position into its row x, and whether the pair behind it (with CS cs_behind)
//! hit in lane j. Absolute positions: x = xn, a hit when the one behind, xb, reaches it. The gap
//! form: x = x + xn (xn the displacement), and the gap behind closes by xn less the displacement
//! behind (dxb, stored before): g += xn - dx_behind, a hit at 0. The rows' and the leader's tail.
template <class T>
PLATOON_INLINE bool moved_and_hit(T* __restrict x_row, T* __restrict gb, const T* __restrict dxb,
                                  const T* __restrict xb, int j, T x, T xn, T cs_behind) {
  if constexpr (InformedView<T>::gap_form) {
    x_row[j] = x + xn;
    const T gap_behind = gb[j] + (xn - dxb[j]);
    gb[j] = gap_behind;
    return lane::hits(cs_behind, T{}, gap_behind);
  } else {
    x_row[j] = xn;
    return lane::hits(cs_behind, xb[j], xn);
  }
}

//! Moves followers first, first - 1, ..., last one step, each with `terms` terms (M in the fixed
//! rows), from the constants they share (`shared`, set up once per call: a call per follower spent
//! a fifth of a float row's instructions on its set-up). Inlined into its callers,
//! informed_fixed_step and informed_generic_rows. Two kinds of row:
//!  - M = 1..3, the fixed rows: M terms in one lane loop, the strides the constants kTile<T> and
//!    kVehicleStride<T> (so that every row of the vehicle and its predecessors is an immediate
//!    offset from one base register per array in double, from one base in float: with a stride in
//!    a register, the 17 row pointers of M = 3 spilled; in float, 23 bases did) and
//!    no followers_stop_at_rest (its selects on a flag the same in every lane cost 7 mask
//!    operations of the loop's 92 instructions);
//!  - M = -1, the generic row: any number of terms, summed into w.u first (the same sum in the
//!    same order), any stride, followers_stop_at_rest or not.
//! informed_vehicles picks: the fixed rows where they apply, the generic one otherwise.
//! Sets the lanes where the pair (i + 1, i) hit in hit_lanes. Hits are rare, so CS, RV and CT are
//! written by record_hits() after the step, only on steps where some lane hit, from the same
//! state (nothing moves i or i + 1 again in the step, and CS of i + 1 is read by nobody later in
//! the step: row i + 1 and row i read it before), as the fast path does.
//! The gap form also closes the gap behind: g_{i+1} += dx_i - dx_{i+1} (row i + 1 stored dx_{i+1}
//! and read g_{i+1} before), and the pair (i + 1, i) hits when it reaches 0.
template <class T, Feed F, bool Noise, bool Mixed, Integrator I, RadarRead R, int M>
PLATOON_INLINE void move_rows(const KernelConfig& k, BatchState& s, const InformedView<T>& w,
                              const StepView& view, const LaneConstants<T>& shared, int first,
                              int last, int terms, HitMask<T>* __restrict hit_lanes) {
  static_assert(M == -1 || (M >= 1 && M <= 3));
  constexpr bool G = InformedView<T>::gap_form;
  constexpr bool fixed = M > 0;
  // The strides: constants in the fixed rows (informed_vehicles checks that they are the batch's).
  // S: from a vehicle's rows to the next's; LS: a row's length.
  const std::size_t S = fixed ? kVehicleStride<T> : w.vehicle_stride();
  const std::size_t LS = fixed ? static_cast<std::size_t>(kTile<T>) : static_cast<std::size_t>(w.L);
  const int L = whole_vectors(w.n);
  const auto S_ = static_cast<std::ptrdiff_t>(S);
  const T h = static_cast<T>(k.step.h), half_h2 = static_cast<T>(k.step.half_h2);
  T* __restrict u = w.u;
  // followers_stop_at_rest (the generic row only), read once: a flag read in the loop keeps GCC
  // from vectorising it.
  const bool stop = !fixed && k.options.followers_stop_at_rest;
  // Three sources as separate values (not an array), so that their pointers stay in registers:
  // per follower in the direct and lossy feeds (the direct feed's rows are offsets from the
  // vehicle's block), once for the range in the delayed feed, then stepped (TermStrides).
  constexpr bool stepped = F == Feed::delayed;
  TermSource<T> t1{}, t2{}, t3{};
  TermStrides<T> d1{}, d2{}, d3{};
  if constexpr (stepped) {
    t1 = term_source<T, F>(k, w, view, first, 1, S, LS);
    t2 = M >= 2 ? term_source<T, F>(k, w, view, first, 2, S, LS) : t1;
    t3 = M >= 3 ? term_source<T, F>(k, w, view, first, 3, S, LS) : t1;
    d1 = TermStrides<T>::of(w, view, 1, S, LS);
    d2 = TermStrides<T>::of(w, view, 2, S, LS);
    d3 = TermStrides<T>::of(w, view, 3, S, LS);
  }
  for (int i = first; i >= last; --i) {
    // This row's radar-noise normals, for every lane, before its lane loops (only at a
    // measurement).
    constexpr bool draws = Noise && R != RadarRead::held;
    LaneConstants<T> c = shared;  // a copy per row (one object across the rows measured 5 %
                                  // slower with a radar period in single)
    c.noise = draws ? noise_row(s, i) : NoiseRows{};
    const RadarRows<T> kept =
        R == RadarRead::live
            ? RadarRows<T>{nullptr, nullptr}
            : RadarRows<T>{vehicle_row<SingleRow::radar_gap>(w, w.radar_gap, i, S, LS),
                           vehicle_row<SingleRow::radar_rel>(w, w.radar_rel, i, S, LS)};
    T* __restrict xi = vehicle_row<SingleRow::x>(w, w.x, i, S, LS);
    T* __restrict vi = vehicle_row<SingleRow::v>(w, w.v, i, S, LS);
    T* __restrict ai = vehicle_row<SingleRow::a>(w, w.a, i, S, LS);
    const T* __restrict Di = vehicle_row<SingleRow::D>(w, w.D, i, S, LS);
    const T* __restrict g0 = vehicle_row<SingleRow::gain0>(w, w.gain0, i, S, LS);
    const T* __restrict g1 =
        I == Integrator::exact ? vehicle_row<SingleRow::gain1>(w, w.gain1, i, S, LS) : g0;
    const T* __restrict g2 =
        I == Integrator::exact ? vehicle_row<SingleRow::gain2>(w, w.gain2, i, S, LS) : g0;
    // The rows of the vehicles ahead and behind as offsets from the vehicle's own.
    const T* __restrict csi = vehicle_row<SingleRow::cs>(w, w.cs, i, S, LS);
    const T* __restrict csb = csi + S_;
    const T* __restrict xb = xi + S_;
    const T* __restrict xr = xi - S_;  // the radar's target, at step k
    const T* __restrict vr = vi - S_;
    const T* __restrict conn_i =
        Mixed ? vehicle_row<SingleRow::connected>(w, w.connected, i, S, LS) : nullptr;
    // The gap form: the follower's gap (the radar's, read here, closed by row i - 1 later), the
    // gap behind and the displacements.
    T* __restrict gi = G ? vehicle_row<SingleRow::gap>(w, w.gap, i, S, LS) : nullptr;
    T* __restrict gb = G ? gi + S_ : nullptr;
    T* __restrict dxi = G ? vehicle_row<SingleRow::dx>(w, w.dx, i, S, LS) : nullptr;
    const T* __restrict dxb = G ? dxi + S_ : nullptr;

    if constexpr (!stepped) {
      t1 = term_source<T, F>(k, w, view, i, 1, S, LS);
      t2 = M >= 2 ? term_source<T, F>(k, w, view, i, 2, S, LS) : t1;
      t3 = M >= 3 ? term_source<T, F>(k, w, view, i, 3, S, LS) : t1;
    } else if (i != first) {
      d1.next(w, t1, i, 1, S);
      if constexpr (M >= 2) d2.next(w, t2, i, 2, S);
      if constexpr (M >= 3) d3.next(w, t3, i, 3, S);
    }
    if constexpr (M < 0) {
      const int m = terms;
      // kReachByGaps: the gap to term q's sender per lane, carried from term to term as the fixed
      // rows carry it (the same sums in the same order).
      alignas(PLATOON_KERNEL_VECTOR_BYTES) T reach_row[kReachByGaps<T, F> ? kMaxTileLanes : 1];
#pragma omp simd
      for (int j = 0; j < L; ++j) {
        u[j] = T{} +
               radar_term<T, F, Noise, Mixed, R>(c, t1, xr, vr, gi, conn_i, kept, j, xi[j], vi[j]);
        if constexpr (kReachByGaps<T, F>) reach_row[j] = gi[j];
      }
      for (int q = 2; q <= m; ++q) {
        const TermSource<T> t = term_source<T, F>(k, w, view, i, q, S, LS);
#pragma omp simd
        for (int j = 0; j < L; ++j) {
          T reach = kReachByGaps<T, F> ? reach_row[j] : T{};
          u[j] += v2v_term<T, F, Mixed>(c, t, conn_i, j, xi[j], vi[j], reach);
          if constexpr (kReachByGaps<T, F>) reach_row[j] = reach;
        }
      }
    }

    // The lanes a strip (kStrip<T>: two vectors, or one of floats at AVX-512) at a time: the loop
    // over strips then reads every row as an immediate offset from one base register (one per
    // array in double, one in float), where one lane loop, vectorised, kept a pointer per row and
    // spilled them. Hits are counted per lane of the strip.
    for (int jb = 0; jb < L; jb += kStrip<T>) {
#pragma omp simd
      for (int jj = 0; jj < kStrip<T>; ++jj) {
        const int j = jb + jj;
        const T x = xi[j], v = vi[j], a = ai[j], cs_behind = csb[j];
        const bool frozen = (csi[j] != T{}) | (cs_behind != T{});
        T command;
        if constexpr (M > 0) {
          command =
              T{} + radar_term<T, F, Noise, Mixed, R>(c, t1, xr, vr, gi, conn_i, kept, j, x, v);
          T reach = kReachByGaps<T, F> ? gi[j] : T{};  // the gap to term 1's sender
          if constexpr (M >= 2) command += v2v_term<T, F, Mixed>(c, t2, conn_i, j, x, v, reach);
          if constexpr (M >= 3) command += v2v_term<T, F, Mixed>(c, t3, conn_i, j, x, v, reach);
        } else {
          command = u[j];
        }
        const T ub = lane::saturate(command, Di[j]);
        // xn: the new position, or (the gap form) the displacement, whose "position" is 0.
        const T x_moved = G ? T{} : x;
        T xn, vn, an;
        lane::lag_step<I, !G>(h, half_h2, g0[j], g1[j], g2[j], x_moved, v, a, ub, xn, vn, an);
        // followers_stop_at_rest (the generic row only): the fast path's selects, switched by a
        // flag the same in every lane.
        if constexpr (!fixed) lane::stop_follower(stop, x_moved, v, ub, xn, vn, an);
        lane::freeze(frozen, x_moved, xn, vn, an);
        vi[j] = vn;
        ai[j] = an;
        if constexpr (G) dxi[j] = xn;
        hit_lanes[jj] |= moved_and_hit(xi, gb, dxb, xb, j, x, xn, cs_behind) ? -1 : 0;
      }
    }
  }
}

//! Moves the leader one step: a = -D0 until at rest (the paper), or -D0 through the lag tau.
//! Sets the lanes where the pair (1, 0) hit in hit_lanes, in strips as move_rows (the gap form:
//! closing g_1 as move_rows closes the gap behind).
template <class T, Integrator I, bool LeaderLag>
PLATOON_INLINE void move_leader(const KernelConfig& k, const InformedView<T>& w,
                                HitMask<T>* __restrict hit_lanes) {
  constexpr bool G = InformedView<T>::gap_form;
  const int L = whole_vectors(w.n);
  const StepConstants& sc = k.step;
  const T h = static_cast<T>(sc.h), half_h2 = static_cast<T>(sc.half_h2);
  const T g0 = static_cast<T>(I == Integrator::paper ? sc.rk4_gain : sc.decay);
  const T g1 = static_cast<T>(sc.v_gain), g2 = static_cast<T>(sc.x_gain);
  const T D0 = static_cast<T>(k.D0_mps2);
  T* __restrict xi = w.row(w.x, 0);
  T* __restrict vi = w.row(w.v, 0);
  T* __restrict ai = w.row(w.a, 0);
  const T* __restrict csb = w.row(w.cs, 1);
  const T* __restrict xb = w.row(w.x, 1);
  T* __restrict gb = G ? w.row(w.gap, 1) : nullptr;
  const T* __restrict dxb = G ? w.row(w.dx, 1) : nullptr;
  for (int jb = 0; jb < L; jb += kStrip<T>) {
#pragma omp simd
    for (int jj = 0; jj < kStrip<T>; ++jj) {
      const int j = jb + jj;
      const T x = xi[j], v = vi[j], cs_behind = csb[j];
      const T x_moved = G ? T{} : x;
      T xn, vn, an;
      lane::leader_step<I, LeaderLag, !G>(h, half_h2, g0, g1, g2, D0, x_moved, v, ai[j], xn, vn,
                                          an);
      lane::freeze(cs_behind != T{}, x_moved, xn, vn, an);
      vi[j] = vn;
      ai[j] = an;
      hit_lanes[jj] |= moved_and_hit(xi, gb, dxb, xb, j, x, xn, cs_behind) ? -1 : 0;
    }
  }
}

//! A first hit of pair l (follower l reaches vehicle l - 1) in the step that ends at step count
//! step1 sets CS, RV and CT from the state after the step (the values the rows' checks saw); RV
//! and CT were 0 until then, so adding is setting.
__attribute__((noinline)) void record_hits(BatchState& s, const InformedView<double>&,
                                           double step1) {
  const int L = whole_vectors(s.padded), N = s.followers;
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

//! The gap form's record_hits: a pair hits when its gap reaches 0; CS in the float rows (which
//! the loop reads) and the batch's double ones, RV in double from the float speeds (as the fast
//! path's single loop). Rare, so scalar.
__attribute__((noinline)) void record_hits(BatchState& s, const InformedView<float>& w,
                                           double step1) {
  const int L = s.padded, N = s.followers;
  for (int l = 1; l <= N; ++l) {
    float* cs_f = w.row(w.cs, l);
    const float* gap = w.row(w.gap, l);
    const float* v = w.row(w.v, l);
    const float* va = w.row(w.v, l - 1);
    double* cs = s.row(s.cs, l);
    double* rv = s.row(s.rv, l);
    double* ct = s.row(s.ct, l);
    for (int j = 0; j < L; ++j)
      if (cs_f[j] == 0.0f && gap[j] <= 0.0f) {
        cs_f[j] = 1.0f;
        cs[j] = 1.0;
        rv[j] = static_cast<double>(v[j]) - static_cast<double>(va[j]);
        ct[j] = step1;
      }
  }
}

//! The hits of one call's rows into the step's flags, a vector OR: an OR over the lanes here went
//! through the stack (a vector stored, then read back in halves); the step loop reads the flags
//! once.
template <class T>
PLATOON_INLINE void add_hits(const InformedView<T>& w, const HitMask<T>* __restrict hit_lanes) {
  HitMask<T>* __restrict step_hits = w.hits;
  for (int jj = 0; jj < kStrip<T>; ++jj) step_hits[jj] |= hit_lanes[jj];
}

//! Followers first..last, each with `terms` terms, in one call of the generic row (move_rows with
//! M = -1).
template <class T, Feed F, bool Noise, bool Mixed, Integrator I, RadarRead R>
PLATOON_NOINLINE void informed_generic_rows(const KernelConfig& k, BatchState& s,
                                            const InformedView<T>& w, const StepView& view,
                                            int first, int last, int terms) {
  const LaneConstants<T> shared = LaneConstants<T>::make(k, view);
  // The hits per lane of a strip (a vector of integers as wide as T, held across the strips and
  // the rows).
  HitMask<T> hit_lanes[kStrip<T>] = {};
  move_rows<T, F, Noise, Mixed, I, R, -1>(k, s, w, view, shared, first, last, terms, hit_lanes);
  add_hits(w, hit_lanes);
}

//! Every vehicle of the step in the fixed rows, in one call: followers N..front + 1 with M terms,
//! the front followers (front = min(N, M - 1), at most 2), follower i with i terms, then the
//! leader. One call for the step: a call per front follower set up the row's constants and
//! stored its hits for a quarter of the follower's lane work (float r = 3, where the two front
//! rows took 18 % of the run, as much as two followers with 3 terms). Kept out of line: the rows
//! inlined into informed_loop (as GCC chose once the noise draws moved out of them) ran the
//! draw-free modes 6 % slower.
template <class T, Feed F, bool Noise, bool Mixed, Integrator I, RadarRead R, int M>
PLATOON_NOINLINE void informed_fixed_step(const KernelConfig& k, BatchState& s,
                                          const InformedView<T>& w, const StepView& view) {
  static_assert(M >= 1 && M <= 3);
  const int N = k.followers;
  const int front = std::min(N, M - 1);
  const LaneConstants<T> shared = LaneConstants<T>::make(k, view);
  HitMask<T> hit_lanes[kStrip<T>] = {};
  if (N > front)
    move_rows<T, F, Noise, Mixed, I, R, M>(k, s, w, view, shared, N, front + 1, M, hit_lanes);
  if constexpr (M >= 3) {
    if (front >= 2) move_rows<T, F, Noise, Mixed, I, R, 2>(k, s, w, view, shared, 2, 2, 2, hit_lanes);
  }
  if constexpr (M >= 2) {
    if (front >= 1) move_rows<T, F, Noise, Mixed, I, R, 1>(k, s, w, view, shared, 1, 1, 1, hit_lanes);
  }
  if (k.options.leader_lag)
    move_leader<T, I, true>(k, w, hit_lanes);
  else
    move_leader<T, I, false>(k, w, hit_lanes);
  add_hits(w, hit_lanes);
}

//! Moves the leader one step (move_leader), after the generic rows.
template <class T, Integrator I, bool LeaderLag>
PLATOON_NOINLINE void informed_leader(const KernelConfig& k, const InformedView<T>& w) {
  move_leader<T, I, LeaderLag>(k, w, w.hits);
}

//! Step 1: every sender's step-k state into its ring slot (senders 0..N-1; N's reach nobody).
template <class T>
void broadcast(const KernelConfig& k, const InformedView<T>& w, std::int64_t slot) {
  const int L = w.L, n = whole_vectors(w.n), N = k.followers;
  for (int j = 0; j < N; ++j) {
    const std::size_t at = (static_cast<std::size_t>(slot) * (N + 1) + j) * L;
    const T* __restrict x = w.row(w.x, j);
    const T* __restrict v = w.row(w.v, j);
    const T* __restrict a = w.row(w.a, j);
    T* __restrict rx = w.ring_x + at;
    T* __restrict rv = w.ring_v + at;
    T* __restrict ra = w.ring_a + at;
#pragma omp simd
    for (int l = 0; l < n; ++l) {
      rx[l] = x[l];
      rv[l] = v[l];
      ra[l] = a[l];
    }
  }
}

//! Delayed feed with kinematic compensation: every link holds the same message of each sender at
//! a step (ring slot view.slot, age view.age_s), so it is advanced once per sender here, into
//! advanced_x and advanced_v, which the terms q >= 2 read (term_source), rather than once per
//! link in the lane loops: the same operations on the same values (CompensationStage::advance),
//! so the same bits. Without compensation the terms read the ring as received.
template <class T>
void advance_messages(const KernelConfig& k, const InformedView<T>& w, const StepView& view) {
  const int L = w.L, n = whole_vectors(w.n), N = k.followers;
  const T age_scale = static_cast<T>(k.info.stages.compensation.age_scale());
  const T age_s = static_cast<T>(view.age_s);
  for (int sender = 0; sender + 2 <= N; ++sender) {  // a q >= 2 term's sender is at most N - 2
    const std::size_t at = (static_cast<std::size_t>(view.slot) * (N + 1) + sender) * L;
    const T* __restrict rx = w.ring_x + at;
    const T* __restrict rv = w.ring_v + at;
    const T* __restrict ra = w.ring_a + at;
    T* __restrict ax = w.row(w.advanced_x, sender);
    T* __restrict av = w.row(w.advanced_v, sender);
#pragma omp simd
    for (int j = 0; j < n; ++j) {
      T x = rx[j], v = rv[j];
      CompensationStage::advance(age_scale, age_s, x, v, ra[j]);
      ax[j] = x;
      av[j] = v;
    }
  }
}

//! The loss process's probabilities in the lanes' value type (LossStage's lane code reads them).
template <class T>
struct LaneLoss {
  T p, p_gb, p_bg, e_good, e_bad, stationary_bad;
  static LaneLoss make(const LossParams& l) {
    return {static_cast<T>(l.p),      static_cast<T>(l.p_gb),  static_cast<T>(l.p_bg),
            static_cast<T>(l.e_good), static_cast<T>(l.e_bad), static_cast<T>(l.stationary_bad)};
  }
};

//! A uniform in [0, 1) from two words of a draw: 53 bits in double (uniform01_of_words, the
//! reference's), 24 bits of the first word in float.
template <class T>
PLATOON_INLINE T lane_uniform(std::uint32_t w0, std::uint32_t w1) {
  if constexpr (std::is_same_v<T, float>) {
    (void)w1;
    return static_cast<float>(static_cast<std::int32_t>(w0 >> 8)) * 0x1.0p-24f;
  } else {
    return uniform01_of_words(w0, w1);
  }
}

//! Step 2 (lossy feed): message m reaches every link (i - q -> i) unless lost
//! (model/loss_process.h, the same comparisons on the same uniforms). First: m = 0, where the
//! Gilbert-Elliott chain starts in its stationary distribution (a template parameter, not a
//! select on a flag the same in every lane, which GCC does not vectorise).
template <class T, LossModel LM, bool First>
void arrivals(const KernelConfig& k, BatchState& s, const InformedView<T>& w, std::int64_t m) {
  const InformedConfig& c = k.info;
  const LaneLoss<T> p = LaneLoss<T>::make(c.loss());
  const int L = w.L, n = whole_vectors(w.n), N = k.followers;
  const bool from_ring = c.ring_slots > 0;
  const std::int64_t slot = from_ring ? floor_mod(m, c.ring_slots) : 0;
  const T sent_step = static_cast<T>(m * c.beacon_steps());
  for (int i = 1; i <= N; ++i) {
    const int terms = k.r < i ? k.r : i;
    for (int q = 1; q <= terms; ++q) {
      const int sender = i - q;
      const T* __restrict mx;
      const T* __restrict mv;
      const T* __restrict ma;
      if (from_ring) {
        const std::size_t at = (static_cast<std::size_t>(slot) * (N + 1) + sender) * L;
        mx = w.ring_x + at;
        mv = w.ring_v + at;
        ma = w.ring_a + at;
      } else {  // no latency: the message is the sender's state now
        mx = w.row(w.x, sender);
        mv = w.row(w.v, sender);
        ma = w.row(w.a, sender);
      }
      const std::size_t at = (static_cast<std::size_t>(i - 1) * k.r + (q - 1)) * L;
      T* __restrict hx = w.held_x + at;
      T* __restrict hv = w.held_v + at;
      T* __restrict ha = w.held_a + at;
      T* __restrict hs = w.held_sent + at;
      T* __restrict bad_row = w.chain_bad + at;
      if (m < 0) {  // sent before t = 0: never lost
#pragma omp simd
        for (int j = 0; j < n; ++j) {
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
      for (int j = 0; j < n; ++j) {
        const T u_chain = lane_uniform<T>(u.w0[j], u.w1[j]);
        bool lost;
        if constexpr (LM == LossModel::bernoulli) {
          lost = LossStage::lost_bernoulli(u_chain, p.p);
        } else {
          // The chain in the value type (1 = Bad; selects on comparisons of that type only:
          // those GCC vectorises).
          const T bad = LossStage::next_bad<First>(p, u_chain, bad_row[j]);
          bad_row[j] = bad;
          lost = LossStage::lost_in_state(p, bad, lane_uniform<T>(u.w2[j], u.w3[j]));
        }
        hx[j] = lost ? hx[j] : mx[j];
        hv[j] = lost ? hv[j] : mv[j];
        ha[j] = lost ? ha[j] : ma[j];
        hs[j] = lost ? hs[j] : sent_step;
      }
    }
  }
}

//! Every follower, back to front, as the fast path: follower i reads its predecessors' step-k
//! state in place, with min(i, max_terms) terms. The fixed rows (max_terms at most 3, the tile's
//! stride, no followers_stop_at_rest) are one call for the step (informed_fixed_step); the generic
//! row one call for the followers i >= max_terms, which all have max_terms terms, and one per
//! follower in front. A stale delayed message (degrade) leaves every row one term, the same for
//! the whole step.
template <class T, Feed F, bool Noise, bool Mixed, Integrator I, RadarRead R>
void informed_vehicles(const KernelConfig& k, BatchState& s, const InformedView<T>& w,
                       const StepView& view) {
  const int max_terms = F == Feed::delayed && !view.fresh ? 1 : k.r;
  if (w.L == kTile<T> && !k.options.followers_stop_at_rest) {
    switch (max_terms) {
      case 1:
        return informed_fixed_step<T, F, Noise, Mixed, I, R, 1>(k, s, w, view);
      case 2:
        return informed_fixed_step<T, F, Noise, Mixed, I, R, 2>(k, s, w, view);
      case 3:
        return informed_fixed_step<T, F, Noise, Mixed, I, R, 3>(k, s, w, view);
      default:
        break;
    }
  }
  const int N = k.followers;
  const int front = std::min(N, max_terms - 1);  // followers 1..front: fewer than max_terms terms
  if (N > front)
    informed_generic_rows<T, F, Noise, Mixed, I, R>(k, s, w, view, N, front + 1, max_terms);
  for (int i = front; i >= 1; --i) informed_generic_rows<T, F, Noise, Mixed, I, R>(k, s, w, view, i, i, i);
  if (k.options.leader_lag)
    informed_leader<T, I, true>(k, w);
  else
    informed_leader<T, I, false>(k, w);
}

//! Whether some lane of a strip's hit flags is set: the strip's vectors ORed, then one vector
//! test (any_lane). An OR over the lanes was a chain of 8 shuffles and ORs, 5.5 % of a float run,
//! that the step waited on; one flag at a time, the loads waited on the rows' vector stores, which
//! were not forwarded to them.
template <class T>
PLATOON_INLINE bool any_hit(const HitMask<T>* __restrict hits) {
  using M = typename Lanes<T>::M;
  static_assert(sizeof(HitMask<T>) == sizeof(T) && kStrip<T> % Lanes<T>::width == 0);
  M m{};
  for (int v = 0; v < kStrip<T>; v += Lanes<T>::width) {
    M more;
    std::memcpy(&more, hits + v, sizeof more);
    m |= more;
  }
  return any_lane(m);
}

template <class T, Feed F, bool Noise, bool Mixed, bool Sampled, Integrator I>
void informed_loop(const KernelConfig& k, BatchState& s, const InformedView<T>& rows) {
  // The hits of a step, per lane of a strip (every row and the leader add theirs).
  alignas(PLATOON_KERNEL_VECTOR_BYTES) HitMask<T> hit_lanes[kStrip<T>] = {};
  InformedView<T> w = rows;
  w.hits = hit_lanes;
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
      if (c.ring_slots > 0 && step % B == 0) broadcast(k, w, floor_mod(step / B, c.ring_slots));
    }
    if constexpr (F == Feed::delayed) {
      const std::int64_t m = floor_div(step - Lat, B);  // the newest message arrived by now
      view.slot = floor_mod(m, c.ring_slots);
      const std::int64_t age = step - m * B;
      view.age_s = static_cast<double>(age) * k.step.h;
      view.fresh = HoldStage::usable(hold.degrade, age, hold.max_age_steps);
      if (w.advanced_x && view.fresh && k.r >= 2) advance_messages(k, w, view);
    }
    if constexpr (F == Feed::lossy) {
      if ((step - Lat) % B == 0) {
        const std::int64_t m = (step - Lat) / B;
        if (c.loss().model == LossModel::bernoulli)
          arrivals<T, LossModel::bernoulli, false>(k, s, w, m);
        else if (m == 0)
          arrivals<T, LossModel::gilbert_elliott, true>(k, s, w, m);
        else
          arrivals<T, LossModel::gilbert_elliott, false>(k, s, w, m);
      }
    }
    const bool measures = !Sampled || RadarStage::measures_at(c.stages.radar, step);
    if constexpr (Noise) {
      if (measures) noise_normals(k, s, view.noise_w1, view.noise_w3);
    }
    if constexpr (!Sampled)
      informed_vehicles<T, F, Noise, Mixed, I, RadarRead::live>(k, s, w, view);
    else if (measures)
      informed_vehicles<T, F, Noise, Mixed, I, RadarRead::sample>(k, s, w, view);
    else
      informed_vehicles<T, F, Noise, Mixed, I, RadarRead::held>(k, s, w, view);
    if (any_hit<T>(hit_lanes)) {
      record_hits(s, w, view.step1);
      std::fill(std::begin(hit_lanes), std::end(hit_lanes), HitMask<T>{0});
    }
  }
}

//! Runs informed_loop in the value type T with the batch's choices as template arguments.
template <class T>
void run_informed(const KernelConfig& k, BatchState& s, const InformedView<T>& w) {
  if (w.L > kMaxTileLanes)  // the generic row's scratch (move_rows)
    throw std::logic_error("informed kernel: rows longer than the longest tile");
  auto run = [&]<Feed F, bool Noise, bool Mixed, bool Sampled, Integrator I>() {
    informed_loop<T, F, Noise, Mixed, Sampled, I>(k, s, w);
  };
  dispatch(run, OneOf<Feed, Feed::direct, Feed::delayed, Feed::lossy>{k.info.feed},
           flag(k.info.noise()), flag(k.info.mixed()), flag(k.info.sampled()),
           integrator_choice(k.options.integrator));
}

//! The draws of informed_loop alone, for `platoon bench --informed`'s floor rows: at every step,
//! the radar noise of every follower and lane (the counter words of informed_loop), as
//! noise_normals' normals or only the Philox words it reads (noise_words, as two uniforms); no
//! state moves. Returns their sum, so that nothing is optimised away.
template <DrawFloor W>
double draw_floor(const KernelConfig& k, BatchState& s) {
  const InformedConfig& c = k.info;
  const int L = whole_vectors(s.padded), N = k.followers;
  const auto S = static_cast<std::size_t>(s.stride);
  const double gap_m = c.stages.radar.spec.gap_noise_m;
  const double rel_mps = c.stages.radar.spec.rel_speed_noise_mps;
  double sum = 0;
  for (std::int64_t step = 0; step < k.steps; ++step) {
    const auto index = static_cast<std::uint64_t>(step);
    const std::uint32_t w1 = rng_counter_word1(0, index);
    const std::uint32_t w3 = rng_counter_word3(Stream::radar_noise, index);
    if constexpr (W == DrawFloor::radar_noise)
      noise_normals(k, s, w1, w3);
    else
      noise_words(k, s, w1, w3);
    for (int i = N; i >= 1; --i) {
      if constexpr (W == DrawFloor::radar_noise) {
        const NoiseRows z = noise_row(s, i);
#pragma omp simd reduction(+ : sum)
        for (int j = 0; j < L; ++j)
          sum += gap_m * static_cast<double>(z.gap[j]) + rel_mps * static_cast<double>(z.rel[j]);
      } else {
        const std::uint32_t* __restrict wr = s.info.noise_radius.data() + i * S;
        const std::uint32_t* __restrict wa = s.info.noise_angle.data() + i * S;
#pragma omp simd reduction(+ : sum)
        for (int j = 0; j < L; ++j)
          sum += gap_m * (exact_double_of_u32(wr[j]) * 0x1.0p-32) +
                 rel_mps * (exact_double_of_u32(wa[j]) * 0x1.0p-32);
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
  PLATOON_KERNEL_NS::run_informed(k, s, PLATOON_KERNEL_NS::double_view(s));
}

void PLATOON_INFORMED_SINGLE_ENTRY(const KernelConfig& k, BatchState& s) {
  PLATOON_KERNEL_NS::load_single(s);
  PLATOON_KERNEL_NS::run_informed(k, s, PLATOON_KERNEL_NS::single_view(s));
}

}  // namespace platoon
