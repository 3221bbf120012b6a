// The single-precision step loop of the batch kernel (`precision: single`), included by
// batch_kernel_<isa>.cpp once per instruction set after batch_steps.inc, with the same macros and
// PLATOON_KERNEL_SINGLE_ENTRY. Float lanes: 16 per AVX-512 vector, 8 per AVX2, 4 per SSE2.
//
// It runs the model of batch_steps.inc (the paper's semantics, the integrators exact and paper,
// followers_stop_at_rest, leader_lag, coordination none and cacc with any r; ideal information
// only) with the same shape: blocks of one vector run all their steps, the followers back to front
// then the leader, collisions recorded only on steps where some lane hit. It is not bit-identical
// to the double kernel or the reference: it is validated statistically against the double kernel
// (tests/regression/single_precision_test.cpp). Every ISA gives the same bits within single
// precision (the same float operations per lane, -ffp-contract=off), so results still do not
// depend on ISA, threads, batch size or ranks.
//
// Representation: no absolute positions. Each follower i keeps its gap g_i = x_{i-1} - x_i (m),
// updated once per step by g_i += (dx_{i-1} - dx_i), the difference of the two vehicles'
// displacements over the step (dx = v h in the paper's scheme, dx = 0 when frozen or held at
// rest). The law only needs gaps: x_{i-q} - x_i = g_i + ... + g_{i-q+1}. Collision: g_l <= 0.
// Error analysis (float: 24-bit significand, ulp(y) = 2^(e-23) for 2^e <= |y| < 2^(e+1)):
//  - Absolute positions reach ~300 m, where ulp = 3.1e-5 m. In the paper's semantics a follower
//    can creep backwards at ~5e-4 m per step for tens of seconds into a frozen vehicle: as
//    x += v h that creep is only ~16 ulps and is rounded at every step (a bias of up to 3% of it,
//    centimetres over thousands of steps). Stored as a gap, the same creep changes a gap of a few
//    metres or less (ulp <= 2.4e-7 m below 4 m), and the displacement itself is a float product
//    with relative error <= 6e-8: a step adds at most half an ulp of the gap, so 5000 steps of
//    creep move a gap by at most 6e-4 m even if every rounding went the same way (typically
//    ~1e-5 m, the roundings being unbiased).
//  - While the gap is large (27.5 m at the start, ulp 1.9e-6 m) a step rounds it by <= 9.5e-7 m:
//    over the ~500 steps of braking at most ~5e-4 m, typically ~2e-5 m.
//  - Speeds near 25 m/s carry <= 9.5e-7 m/s of rounding per step (v += a h); the command's
//    relative error is ~1e-7 (relative speeds are formed as v_p - v before scaling).
// A sample's collision set can only differ from double's when some pair's closest approach is
// within that error (~1e-4 m) of contact, which the validation shows is rare (well under 0.1% of
// samples); impact speeds differ by ~1e-6 m/s.
#include <cstdint>
#include <vector>

#include "kernel/batch_kernel.h"
#include "kernel/lane_physics.h"
#include "kernel/lane_vector.inc"
#include "kernel/static_dispatch.h"
#include "model/vehicle_dynamics.h"

namespace platoon {
namespace PLATOON_KERNEL_NS {
namespace {

using VF = Lanes<float>::V;
using MF = Lanes<float>::M;

//! A block's state in float, vehicle-major and interleaved: vehicle i's gap, speed, acceleration,
//! D_i and CS flag are the five vectors at [(i * kFields + field) * W], so that the loop addresses
//! them all from one pointer with constant offsets. It lives in BatchState::single_block, filled
//! from the double rows when the block starts; CS, RV and CT are also written to the batch's double
//! rows (on hits only), which is where the outcome is read.
enum Field { kGap, kSpeed, kAccel, kDecel, kCs, kFields };
constexpr int kWF = Lanes<float>::width;
constexpr std::ptrdiff_t kVehicleFloats = kFields * kWF;
static_assert(kFields == kSingleFields && kWF <= kLanePadding, "BatchState::single_block's size");

struct SingleBlock {
  float* state;  //!< vehicle 0's record; vehicle i's at state + i * kVehicleFloats
  double* cs;    //!< the batch's double rows at the block's first lane, vehicle i at [i * stride]
  double* rv;
  double* ct;
  std::ptrdiff_t stride;
};

PLATOON_INLINE VF field(const float* vehicle, Field f) {
  return load(vehicle + f * kWF);
}
PLATOON_INLINE void set_field(float* vehicle, Field f, VF value) {
  store(vehicle + f * kWF, value);
}

//! The step constants and the law in float, converted once per batch from the double ones.
struct SingleConstants {
  float h, half_h2, rk4_gain, decay, v_gain, x_gain;
  float ka, kv, kp, D0;
  float v_gain_of[4];    //!< [m] = m kv + kp sum over q = 1..m of q hw, for m <= 3
  float offset_of[4];    //!< [m] = kp sum over q = 1..m of d q
  const float* v_gains;  //!< the same for every m = 0..r (r > 3)
  const float* offsets;

  //! sums: storage for v_gains and offsets (2 (r + 1) floats), filled here.
  static SingleConstants make(const KernelConfig& k, std::vector<float>& sums) {
    const StepConstants& c = k.step;
    SingleConstants f{};
    f.h = static_cast<float>(c.h);
    f.half_h2 = static_cast<float>(c.half_h2);
    f.rk4_gain = static_cast<float>(c.rk4_gain);
    f.decay = static_cast<float>(c.decay);
    f.v_gain = static_cast<float>(c.v_gain);
    f.x_gain = static_cast<float>(c.x_gain);
    f.ka = static_cast<float>(k.ka);
    f.kv = static_cast<float>(k.kv);
    f.kp = static_cast<float>(k.kp);
    f.D0 = static_cast<float>(k.D0_mps2);
    const std::size_t n = static_cast<std::size_t>(k.r) + 1;
    sums.assign(2 * n, 0.0f);
    double spacing = 0, headway = 0;
    for (std::size_t m = 1; m < n; ++m) {
      spacing += k.spacing_m[m];
      headway += k.headway_s[m];
      sums[m] = static_cast<float>(static_cast<double>(m) * k.kv + k.kp * headway);
      sums[n + m] = static_cast<float>(k.kp * spacing);
      if (m <= 3) f.v_gain_of[m] = sums[m], f.offset_of[m] = sums[n + m];
    }
    f.v_gains = sums.data();
    f.offsets = sums.data() + n;
    return f;
  }
};

//! The lag step of the batch's tau, in float, as a displacement (lane::lag_step).
template <Integrator I>
PLATOON_INLINE void lagged_single(const SingleConstants& c, VF v, VF a, VF ub, VF& dx, VF& vn,
                                  VF& an) {
  lane::lag_step<I, false>(c.h, c.half_h2, I == Integrator::paper ? c.rk4_gain : c.decay, c.v_gain,
                           c.x_gain, VF{}, v, a, ub, dx, vn, an);
}

//! The gap behind vehicle p after the step, from p's displacement dx and the one behind's (dxb);
//! checks the pair behind and hands p's old gap, displacement and CS to the next call.
PLATOON_INLINE void close_gap_behind(float* p, VF gap, VF dx, VF cs, VF& gb, VF& dxb, VF& csb,
                                     MF& any) {
  const VF gap_behind = gb + (dx - dxb);
  set_field(p + kVehicleFloats, kGap, gap_behind);
  any |= (csb == 0.0f) & (gap_behind <= 0.0f);
  gb = gap;
  dxb = dx;
  csb = cs;
}

//! Moves follower p one step (M > 0 terms unrolled; M = -1: m terms; coordination none: M = 0).
//! gb, dxb, csb: the old gap, the displacement and the CS flag of the vehicle behind.
template <Coordination C, Integrator I, bool Stop, int M>
PLATOON_INLINE void move_follower_single(const SingleConstants& c, float* p, int m, VF& gb, VF& dxb,
                                         VF& csb, MF& any) {
  const VF zero{};
  const VF gap = field(p, kGap), v = field(p, kSpeed), cs = field(p, kCs);
  const MF frozen = (cs != 0.0f) | (csb != 0.0f);
  VF ub, dx, vn, an;
  if constexpr (C == Coordination::none) {
    ub = -field(p, kDecel);
    lane::direct_step<I, false>(c.h, c.half_h2, zero, v, ub, dx, vn);
    an = ub;
  } else {
    const int terms = M > 0 ? M : m;
    // The law regrouped as the double kernel's: ka sum a_p + kv sum v_p + kp sum (x_p - x)
    // - v_gain v - offset, with x_{i-q} - x_i = g_i + ... + g_{i-q+1}.
    const float* pred = p - kVehicleFloats;
    VF sum_a = field(pred, kAccel), sum_v = field(pred, kSpeed);
    VF to_pred = gap, sum_gap = gap;  // x_{i-q} - x_i, and its sum over q
    for (int q = 2; q <= terms; ++q) {
      to_pred += field(pred, kGap);  // pred is vehicle i - q + 1
      pred -= kVehicleFloats;
      sum_a += field(pred, kAccel);
      sum_v += field(pred, kSpeed);
      sum_gap += to_pred;
    }
    const float v_gain = M > 0 ? c.v_gain_of[M > 0 ? M : 0] : c.v_gains[terms];
    const float offset = M > 0 ? c.offset_of[M > 0 ? M : 0] : c.offsets[terms];
    const VF command =
        lane::regrouped_law(c.ka, c.kv, c.kp, sum_a, sum_v, sum_gap, v_gain, v, offset);
    ub = lane::saturate(command, field(p, kDecel));
    lagged_single<I>(c, v, field(p, kAccel), ub, dx, vn, an);
  }
  if constexpr (Stop) lane::stop_follower(lane::Open{}, zero, v, ub, dx, vn, an);
  lane::freeze(frozen, zero, dx, vn, an);
  set_field(p, kSpeed, vn);
  // Without coordination nobody reads a follower's acceleration (a = -D_i, no lag): not stored.
  if constexpr (C != Coordination::none) set_field(p, kAccel, an);
  close_gap_behind(p, gap, dx, cs, gb, dxb, csb, any);
}

template <Integrator I, bool LeaderLag>
PLATOON_INLINE void move_leader_single(const SingleConstants& c, float* p, VF gb, VF dxb, VF csb,
                                       MF& any) {
  const VF zero{};
  VF dx, vn, an;
  lane::leader_step<I, LeaderLag, false>(
      c.h, c.half_h2, I == Integrator::paper ? c.rk4_gain : c.decay, c.v_gain, c.x_gain, c.D0, zero,
      field(p, kSpeed), field(p, kAccel), dx, vn, an);
  lane::freeze(csb != 0.0f, zero, dx, vn, an);
  set_field(p, kSpeed, vn);
  set_field(p, kAccel, an);
  close_gap_behind(p, zero, dx, zero, gb, dxb, csb, any);  // the pair (1, 0)
}

//! The block's float state at the start, from the batch's double rows: g_i = x_{i-1} - x_i (for
//! i = N + 1, behind the sentinel at -inf: +inf), v, a, D, CS = 0.
void load_block(const BatchState& s, int lane0, float* state) {
  for (int i = 0; i <= s.followers + 1; ++i) {
    float* p = state + i * kVehicleFloats;
    const double* x = s.row(s.x, i) + lane0;
    const double* x_ahead = i > 0 ? s.row(s.x, i - 1) + lane0 : x;
    for (int j = 0; j < kWF; ++j) {
      p[kGap * kWF + j] = i > 0 ? static_cast<float>(x_ahead[j] - x[j]) : 0.0f;
      p[kSpeed * kWF + j] = static_cast<float>(s.row(s.v, i)[lane0 + j]);
      p[kAccel * kWF + j] = static_cast<float>(s.row(s.a, i)[lane0 + j]);
      p[kDecel * kWF + j] = static_cast<float>(s.row(s.D, i)[lane0 + j]);
      p[kCs * kWF + j] = 0.0f;
    }
  }
}

//! First hits of the pairs after the step that ends at step count step1: CS (float and double),
//! RV = v_l - v_{l-1} (in double, from the float speeds) and CT. Rare, so scalar.
__attribute__((noinline)) void record_hits_single(const SingleBlock& b, int followers,
                                                  double step1) {
  for (int l = 1; l <= followers; ++l) {
    float* p = b.state + l * kVehicleFloats;
    const float* ahead = p - kVehicleFloats;
    const std::ptrdiff_t o = l * b.stride;
    for (int j = 0; j < kWF; ++j) {
      if (p[kCs * kWF + j] == 0.0f && p[kGap * kWF + j] <= 0.0f) {
        p[kCs * kWF + j] = 1.0f;
        b.cs[o + j] = 1.0;
        b.rv[o + j] =
            static_cast<double>(p[kSpeed * kWF + j]) - static_cast<double>(ahead[kSpeed * kWF + j]);
        b.ct[o + j] = step1;
      }
    }
  }
}

template <Coordination C, Integrator I, bool Stop, bool LeaderLag, int R>
bool run_block_single(const KernelConfig& k, const SingleConstants& c_in, const SingleBlock& b) {
  const SingleConstants c = c_in;  // a local copy: the stores cannot change it
  const int N = k.followers;
  for (std::int64_t step = 0; step < k.steps; ++step) {
    if (k.cancel && step % kCancelCheckSteps == 0 && k.cancel->load(std::memory_order_relaxed))
      return false;
    // Behind N: the gap to the sentinel, +inf, stays so; its CS is 0.
    float* p = b.state + N * kVehicleFloats;
    VF gb = field(p + kVehicleFloats, kGap), dxb{}, csb{};
    MF any{};
    int i = N;
    if constexpr (C == Coordination::none) {
      for (; i >= 1; --i, p -= kVehicleFloats)
        move_follower_single<C, I, Stop, 0>(c, p, 0, gb, dxb, csb, any);
    } else {
      if constexpr (R > 0) {
        for (; i >= R; --i, p -= kVehicleFloats)
          move_follower_single<C, I, Stop, R>(c, p, R, gb, dxb, csb, any);
      } else {
        for (; i > 3; --i, p -= kVehicleFloats)
          move_follower_single<C, I, Stop, -1>(c, p, k.r < i ? k.r : i, gb, dxb, csb, any);
      }
      for (; i >= 1; --i, p -= kVehicleFloats) {
        if (i == 3)
          move_follower_single<C, I, Stop, 3>(c, p, 3, gb, dxb, csb, any);
        else if (i == 2)
          move_follower_single<C, I, Stop, 2>(c, p, 2, gb, dxb, csb, any);
        else
          move_follower_single<C, I, Stop, 1>(c, p, 1, gb, dxb, csb, any);
      }
    }
    move_leader_single<I, LeaderLag>(c, p, gb, dxb, csb, any);
    if (any_lane(any)) record_hits_single(b, N, static_cast<double>(step + 1));
  }
  return true;
}

template <Coordination C, Integrator I, bool Stop, bool LeaderLag, int R>
void run_blocks_single(const KernelConfig& k, BatchState& s) {
  std::vector<float> sums;
  const SingleConstants c = SingleConstants::make(k, sums);
  float* state = s.single_block.data();
  for (int lane = 0; lane < s.lanes; lane += kWF) {
    load_block(s, lane, state);
    const SingleBlock b{state, s.cs.data() + lane, s.rv.data() + lane, s.ct.data() + lane,
                        s.stride};
    if (!run_block_single<C, I, Stop, LeaderLag, R>(k, c, b)) {
      s.cancelled = true;
      return;
    }
  }
}

}  // namespace
}  // namespace PLATOON_KERNEL_NS

void PLATOON_KERNEL_SINGLE_ENTRY(const KernelConfig& k, BatchState& s) {
  auto run = [&]<Coordination C, Integrator I, bool Stop, bool LeaderLag, int R>() {
    if constexpr ((C == Coordination::none) == (R == 0))
      PLATOON_KERNEL_NS::run_blocks_single<C, I, Stop, LeaderLag, R>(k, s);
  };
  dispatch(run, coordination_choice(k.coordination), integrator_choice(k.options.integrator),
           flag(k.options.followers_stop_at_rest), flag(k.options.leader_lag), terms_choice(k));
}

}  // namespace platoon
