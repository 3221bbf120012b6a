// The step loop of the batch kernel, included by batch_kernel_<isa>.cpp once per instruction set.
// The includer defines PLATOON_KERNEL_NS (a namespace private to that ISA) and PLATOON_KERNEL_ENTRY.
// Each lane loop is one iteration per sample with no lane-dependent branches: collisions, freezing
// and stopping are selects; the controller, the number of predecessor terms, the integrator and the
// options are template parameters, fixed before the loops start.
#include <cstdint>

#include "kernel/batch_kernel.h"
#include "model/control_law.h"
#include "model/vehicle_dynamics.h"

namespace platoon {
namespace PLATOON_KERNEL_NS {
namespace {

template <Integrator I>
PLATOON_INLINE void lagged(const StepConstants& c, double x, double v, double a, double ub, double& xn,
                           double& vn, double& an) {
  if constexpr (I == Integrator::paper)
    lag_step_paper_closed_form(c, x, v, a, ub, xn, vn, an);
  else
    lag_step_exact(c, x, v, a, ub, xn, vn, an);
}

//! After vehicle i moved, follower i + 1 (moved already) may hit it: the pair (i + 1, i) at k + 1.
//! A first hit sets CS, RV and the step count CT; RV and CT were 0 until then, so adding is setting.
#define PLATOON_CHECK_PAIR(j, x_new, v_new)                              \
  do {                                                                  \
    const bool hit = (cs_behind == 0.0) & (xb[j] >= (x_new));           \
    csb[j] = cs_behind + (hit ? 1.0 : 0.0);                             \
    rvb[j] = rvb[j] + (hit ? vb[j] - (v_new) : 0.0);                    \
    ctb[j] = ctb[j] + (hit ? step1 : 0.0);                              \
  } while (0)

//! Moves follower i one step. M > 0: the law has M predecessor terms (unrolled); M = -1: the
//! command was summed into s.u beforehand (any number of terms); coordination none: M = 0.
template <Coordination C, Integrator I, bool Stop, int M>
void follower_row(const KernelConfig& k, BatchState& s, int i, double step1) {
  const int L = s.lanes;
  const StepConstants c = k.step;
  const double ka = k.ka, kv = k.kv, kp = k.kp;
  double* __restrict xi = s.row(s.x, i);
  double* __restrict vi = s.row(s.v, i);
  double* __restrict ai = s.row(s.a, i);
  const double* __restrict Di = s.row(s.D, i);
  const double* __restrict csi = s.row(s.cs, i);
  double* __restrict csb = s.row(s.cs, i + 1);  // the pair behind, which also freezes i
  double* __restrict rvb = s.row(s.rv, i + 1);
  double* __restrict ctb = s.row(s.ct, i + 1);
  const double* __restrict xb = s.row(s.x, i + 1);
  const double* __restrict vb = s.row(s.v, i + 1);
  double* __restrict u = s.u.data();

  // With M terms the law regroups as
  //   u = ka sum a_p + kv sum v_p + kp (sum x_p - M x) - (M kv + kp sum q hw) v - kp sum d q,
  // the same sum in another order (a few ulps from the reference's term-by-term sum), 9 operations
  // for M = 1 instead of 10 and 13 for M = 2 instead of 20.
  constexpr int P = M > 0 ? M : 1;
  const double* xp[P];
  const double* vp[P];
  const double* ap[P];
  double v_gain = 0, offset = 0;
  if constexpr (M > 0) {
    v_gain = M * kv;
    for (int q = 0; q < M; ++q) {
      xp[q] = s.row(s.x, i - q - 1);
      vp[q] = s.row(s.v, i - q - 1);
      ap[q] = s.row(s.a, i - q - 1);
      v_gain += kp * k.headway_s[q + 1];
      offset += kp * k.spacing_m[q + 1];
    }
  } else if constexpr (M < 0) {
    const int m = k.r < i ? k.r : i;
    for (int q = 1; q <= m; ++q) {
      const double* __restrict xq = s.row(s.x, i - q);
      const double* __restrict vq = s.row(s.v, i - q);
      const double* __restrict aq = s.row(s.a, i - q);
      const double d_q = k.spacing_m[q], hw_q = k.headway_s[q];
      if (q == 1) {
#pragma omp simd
        for (int j = 0; j < L; ++j) u[j] = 0.0 + ControlLaw::term(ka, kv, kp, d_q, hw_q, xi[j], vi[j], xq[j], vq[j], aq[j]);
      } else {
#pragma omp simd
        for (int j = 0; j < L; ++j) u[j] += ControlLaw::term(ka, kv, kp, d_q, hw_q, xi[j], vi[j], xq[j], vq[j], aq[j]);
      }
    }
  }

#pragma omp simd
  for (int j = 0; j < L; ++j) {
    const double x = xi[j], v = vi[j], cs_behind = csb[j];
    const bool frozen = (csi[j] != 0.0) | (cs_behind != 0.0);
    double ub, xn, vn, an;
    if constexpr (C == Coordination::none) {
      ub = -Di[j];  // full braking, no lag
      direct_step(I, c, x, v, ub, xn, vn);
      an = ub;
    } else {
      double command;
      if constexpr (M > 0) {
        double sum_a = ap[0][j], sum_v = vp[0][j], sum_x = xp[0][j];
        for (int q = 1; q < M; ++q) {
          sum_a += ap[q][j];
          sum_v += vp[q][j];
          sum_x += xp[q][j];
        }
        command = ka * sum_a + kv * sum_v + kp * (sum_x - M * x) - v_gain * v - offset;
      } else {
        command = u[j];
      }
      ub = saturate(command, Di[j]);
      lagged<I>(c, x, v, ai[j], ub, xn, vn, an);
    }
    if constexpr (Stop) {  // followers_stop_at_rest
      const bool at_rest = (v <= 0) & (ub <= 0);
      const bool stops = at_rest | (vn < 0);
      xn = at_rest ? x : xn;
      vn = stops ? 0.0 : vn;
      an = stops ? 0.0 : an;
    }
    const double x_new = frozen ? x : xn;
    const double v_new = frozen ? 0.0 : vn;
    xi[j] = x_new;
    vi[j] = v_new;
    ai[j] = frozen ? 0.0 : an;
    PLATOON_CHECK_PAIR(j, x_new, v_new);
  }
}

//! Moves the leader one step: a = -D0 until at rest (the paper), or -D0 through the lag.
template <Integrator I, bool LeaderLag>
void leader_row(const KernelConfig& k, BatchState& s, double step1) {
  const int L = s.lanes;
  const StepConstants c = k.step;
  const double D0 = k.D0_mps2;
  double* __restrict xi = s.row(s.x, 0);
  double* __restrict vi = s.row(s.v, 0);
  double* __restrict ai = s.row(s.a, 0);
  double* __restrict csb = s.row(s.cs, 1);
  double* __restrict rvb = s.row(s.rv, 1);
  double* __restrict ctb = s.row(s.ct, 1);
  const double* __restrict xb = s.row(s.x, 1);
  const double* __restrict vb = s.row(s.v, 1);
#pragma omp simd
  for (int j = 0; j < L; ++j) {
    const double x = xi[j], v = vi[j], cs_behind = csb[j];
    const bool frozen = cs_behind != 0.0;
    double xn, vn, an;
    if constexpr (!LeaderLag) {
      direct_step(I, c, x, v, ai[j], xn, vn);
      vn = 0.0 < vn ? vn : 0.0;  // max(0, v + a h)
      an = vn > 0 ? -D0 : 0.0;
    } else {
      lagged<I>(c, x, v, ai[j], -D0, xn, vn, an);
      const bool at_rest = v <= 0;
      const bool stops = at_rest | (vn <= 0);
      xn = at_rest ? x : xn;
      vn = stops ? 0.0 : vn;
      an = stops ? 0.0 : an;
    }
    const double x_new = frozen ? x : xn;
    const double v_new = frozen ? 0.0 : vn;
    xi[j] = x_new;
    vi[j] = v_new;
    ai[j] = frozen ? 0.0 : an;
    PLATOON_CHECK_PAIR(j, x_new, v_new);
  }
}

#undef PLATOON_CHECK_PAIR

template <Coordination C, Integrator I, bool Stop, bool LeaderLag>
void step_loop(const KernelConfig& k, BatchState& s) {
  const int N = k.followers;
  for (std::int64_t step = 0; step < k.steps; ++step) {
    // Cancellation is seen every kCancelCheckSteps steps, so even very long samples stop promptly.
    if (k.cancel && step % kCancelCheckSteps == 0 && k.cancel->load(std::memory_order_relaxed)) {
      s.cancelled = true;
      return;
    }
    const double step1 = static_cast<double>(step + 1);  // the step count after this step
    // Back to front: follower i reads its predecessors' step-k state, still in place because they
    // move after it (a Jacobi update without a copy); right after i moves, the pair (i + 1, i) is
    // checked, both vehicles then being at step k + 1.
    for (int i = N; i >= 1; --i) {
      if constexpr (C == Coordination::none) {
        follower_row<C, I, Stop, 0>(k, s, i, step1);
      } else {
        switch (k.r < i ? k.r : i) {
          case 1: follower_row<C, I, Stop, 1>(k, s, i, step1); break;
          case 2: follower_row<C, I, Stop, 2>(k, s, i, step1); break;
          case 3: follower_row<C, I, Stop, 3>(k, s, i, step1); break;
          default: follower_row<C, I, Stop, -1>(k, s, i, step1); break;
        }
      }
    }
    leader_row<I, LeaderLag>(k, s, step1);
  }
}

template <Coordination C, Integrator I, bool Stop>
void pick_leader(const KernelConfig& k, BatchState& s) {
  if (k.options.leader_lag)
    step_loop<C, I, Stop, true>(k, s);
  else
    step_loop<C, I, Stop, false>(k, s);
}

template <Coordination C, Integrator I>
void pick_stop(const KernelConfig& k, BatchState& s) {
  if (k.options.followers_stop_at_rest)
    pick_leader<C, I, true>(k, s);
  else
    pick_leader<C, I, false>(k, s);
}

template <Coordination C>
void pick_integrator(const KernelConfig& k, BatchState& s) {
  if (k.options.integrator == Integrator::paper)
    pick_stop<C, Integrator::paper>(k, s);
  else
    pick_stop<C, Integrator::exact>(k, s);
}

}  // namespace
}  // namespace PLATOON_KERNEL_NS

void PLATOON_KERNEL_ENTRY(const KernelConfig& k, BatchState& s) {
  if (k.coordination == Coordination::none)
    PLATOON_KERNEL_NS::pick_integrator<Coordination::none>(k, s);
  else
    PLATOON_KERNEL_NS::pick_integrator<Coordination::cacc>(k, s);
}

}  // namespace platoon
