// The step loop of the batch kernel, included by batch_kernel_<isa>.cpp once per instruction set.
// The includer defines PLATOON_KERNEL_NS (a namespace private to that ISA) and PLATOON_KERNEL_ENTRY.
// Each lane loop is one iteration per sample with no lane-dependent branches: collisions, freezing
// and stopping are selects, and the controller / integrator / options are template parameters.
#include <cstdint>
#include <limits>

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
    lag_step_paper(c, x, v, a, ub, xn, vn, an);
  else
    lag_step_exact(c, x, v, a, ub, xn, vn, an);
}

template <Coordination C, Integrator I, bool Stop, bool LeaderLag>
void step_loop(const KernelConfig& k, BatchState& s) {
  const int L = s.lanes;
  const int N = k.followers;
  const StepConstants c = k.step;
  const double ka = k.ka, kv = k.kv, kp = k.kp, D0 = k.D0_mps2;
  double* __restrict u = s.u.data();

  for (std::int64_t step = 0; step < k.steps; ++step) {
    // Followers back to front: vehicle i reads its predecessors' step-k state, which is still in
    // place because they are updated after it (a Jacobi update without a copy). Right after
    // vehicle i moves, the pair (i + 1, i) is checked: both are then at step k + 1.
    for (int i = N; i >= 0; --i) {
      double* __restrict xi = s.row(s.x, i);
      double* __restrict vi = s.row(s.v, i);
      double* __restrict ai = s.row(s.a, i);
      const double* __restrict Di = s.row(s.D, i);
      const double* __restrict csi = s.row(s.cs, i);
      double* __restrict csb = s.row(s.cs, i + 1);  // pair (i + 1, i), also freezes i
      double* __restrict rvb = s.row(s.rv, i + 1);
      const double* __restrict xb = s.row(s.x, i + 1);
      const double* __restrict vb = s.row(s.v, i + 1);

      if (i > 0 && C == Coordination::cacc) {
        const int m = k.r < i ? k.r : i;
        for (int q = 1; q <= m; ++q) {
          const double* __restrict xp = s.row(s.x, i - q);
          const double* __restrict vp = s.row(s.v, i - q);
          const double* __restrict ap = s.row(s.a, i - q);
          const double dq = k.spacing_m[q], qhw = k.headway_s[q];
          if (q == 1) {
#pragma omp simd
            for (int j = 0; j < L; ++j)
              u[j] = 0.0 + ControlLaw::term(ka, kv, kp, dq, qhw, xi[j], vi[j], xp[j], vp[j], ap[j]);
          } else {
#pragma omp simd
            for (int j = 0; j < L; ++j)
              u[j] += ControlLaw::term(ka, kv, kp, dq, qhw, xi[j], vi[j], xp[j], vp[j], ap[j]);
          }
        }
      }

      if (i > 0) {
#pragma omp simd
        for (int j = 0; j < L; ++j) {
          const double x = xi[j], v = vi[j], cs_behind = csb[j];
          const bool frozen = (csi[j] != 0.0) | (cs_behind != 0.0);
          double ub, xn, vn, an;
          if constexpr (C == Coordination::none) {
            ub = -Di[j];
            direct_step(I, c, x, v, ub, xn, vn);
            an = ub;
          } else {
            ub = saturate(u[j], Di[j]);
            lagged<I>(c, x, v, ai[j], ub, xn, vn, an);
          }
          if constexpr (Stop) {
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
          // A first hit of follower i + 1 on vehicle i; its RV was 0 until now, so adding is setting.
          const bool hit = (cs_behind == 0.0) & (xb[j] >= x_new);
          csb[j] = cs_behind + (hit ? 1.0 : 0.0);
          rvb[j] = rvb[j] + (hit ? vb[j] - v_new : 0.0);
        }
      } else {
#pragma omp simd
        for (int j = 0; j < L; ++j) {
          const double x = xi[j], v = vi[j], cs_behind = csb[j];
          const bool frozen = cs_behind != 0.0;
          double xn, vn, an;
          if constexpr (!LeaderLag) {
            direct_step(I, c, x, v, ai[j], xn, vn);
            vn = 0.0 < vn ? vn : 0.0;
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
          // A first hit of follower i + 1 on vehicle i; its RV was 0 until now, so adding is setting.
          const bool hit = (cs_behind == 0.0) & (xb[j] >= x_new);
          csb[j] = cs_behind + (hit ? 1.0 : 0.0);
          rvb[j] = rvb[j] + (hit ? vb[j] - v_new : 0.0);
        }
      }
    }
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
