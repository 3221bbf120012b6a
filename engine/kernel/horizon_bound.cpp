#include "kernel/horizon_bound.h"

#include <algorithm>
#include <cmath>

#include "model/dynamics/stages.h"
#include "model/vehicle_dynamics.h"

namespace platoon {

namespace {

// Components of a follower's deviation state, and the index of (lag, component) in a row of the
// bound: lag = N - t for follower t, so follower N (the row's own) has lag 0.
enum Component { kE, kV, kA, kComponents };

// The most powers of the map summed (see compute).
constexpr std::int64_t kMaxBoundSteps = 100'000;

}  // namespace

HorizonBound HorizonBound::make(const Scenario& s) {
  // A memo of the last scenario's bound on this thread: a job's batches (one per chunk of samples,
  // every D0) share it, and it depends on nothing else. Results never depend on it. The key is
  // what the bound reads: the stages' own Params (model/dynamics/stages.h: the law, the lag, the
  // leader, the dead time, the overrides, the classes; equal Params mean the same dynamics), whether the
  // follower knows the true state, and the platoon and the numerics.
  struct Key {
    DynamicsStages dynamics;
    bool ideal = false;
    int followers = 0;
    double h = 0, T = 0;
    bool operator==(const Key&) const = default;
  };
  const Key key{DynamicsStages::make(s), s.ideal_information(), s.followers, s.h_s, s.T_s};
  thread_local Key last_key{};
  thread_local HorizonBound last;
  thread_local bool have_last = false;
  if (have_last && last_key == key) return last;
  last = compute(s);
  last_key = key;
  have_last = true;
  return last;
}

HorizonBound HorizonBound::compute(const Scenario& s) {
  HorizonBound b;
  // The map is linear and the same for every follower only with one law term, no stop logic, the
  // true state, one lag (no lags drawn, no trucks' lag of their own), no dead time (the delayed
  // commands would be state the map lacks) and no override (not linear). The leader's
  // profile does not matter: the bound starts once the leader is at rest for good.
  const DynamicsStages d = DynamicsStages::make(s);
  const bool one_lag = d.actuator.lag == LagModel::fixed &&
                       (!d.classes.mixed() || d.classes.tau_s == d.actuator.tau_s);
  const bool linear = s.coordination == Coordination::cacc && s.r == 1 &&
                      !s.options.followers_stop_at_rest && s.ideal_information() && one_lag &&
                      d.follower_stages_identity();
  const int N = s.followers;
  if (!linear || N < 1) return b;
  const int n = kComponents * N;
  const auto col = [&](int t, int c) { return kComponents * (t - 1) + c; };
  const StepConstants k = StepConstants::make(s.h_s, s.tau_s);

  // A is block lower bidiagonal: follower t's rows read follower t's and follower t-1's columns
  // only. It is built a block row at a time (3 rows x 6 columns), never as the dense 3N x 3N
  // matrix (2.6 GB at N = 6000; issue 21), with the same operations in the same order as a dense
  // build, so that every coefficient has the same bits.
  // u_t = ka a_{t-1} - kv (v_t - v_{t-1}) - kp (e_t - e_{t-1} + hw v_t), the vehicle ahead of
  // follower 1 being at rest (its terms vanish). Block columns: [0, 3) follower t - 1, [3, 6) t.
  constexpr int kBlock = 2 * kComponents;
  std::vector<double> rows(static_cast<std::size_t>(N) * kComponents * kBlock, 0.0);
  for (int t = 1; t <= N; ++t) {
    double* blk = &rows[static_cast<std::size_t>(t - 1) * kComponents * kBlock];
    const auto at = [&](int row, int column) -> double& { return blk[row * kBlock + column]; };
    double u[kBlock] = {};
    u[kComponents + kV] = -s.kv - s.kp * s.hw_s;
    u[kComponents + kE] = -s.kp;
    if (t > 1) {
      u[kA] = s.ka;
      u[kV] = s.kv;
      u[kE] = s.kp;
    }
    const int e = kE, v = kV, a = kA, self = kComponents;
    if (s.options.integrator == Integrator::paper) {  // x += v h; v += a h; a += (u - a) g
      at(e, self + e) += 1, at(e, self + v) += k.h;
      at(v, self + v) += 1, at(v, self + a) += k.h;
      at(a, self + a) += 1 - k.rk4_gain;
      for (int j = 0; j < kBlock; ++j) at(a, j) += k.rk4_gain * u[j];
    } else {  // lag_step_exact with ub = u
      at(e, self + e) += 1, at(e, self + v) += k.h, at(e, self + a) += k.x_gain;
      at(v, self + v) += 1, at(v, self + a) += k.v_gain;
      at(a, self + a) += k.decay;
      for (int j = 0; j < kBlock; ++j) {
        at(e, j) += (k.half_h2 - k.x_gain) * u[j];
        at(v, j) += (k.h - k.v_gain) * u[j];
        at(a, j) += (1 - k.decay) * u[j];
      }
    }
  }

  // Follower N's rows: gap - d = e_{N-1} - e_N, position e_N, command u_N.
  std::vector<double> gap(n, 0.0), pos(n, 0.0), cmd(n, 0.0);
  gap[col(N, kE)] = -1;
  if (N > 1) gap[col(N - 1, kE)] = 1;
  pos[col(N, kE)] = 1;
  cmd[col(N, kV)] = -s.kv - s.kp * s.hw_s;
  cmd[col(N, kE)] = -s.kp;
  if (N > 1) {
    cmd[col(N - 1, kA)] = s.ka;
    cmd[col(N - 1, kV)] = s.kv;
    cmd[col(N - 1, kE)] = s.kp;
  }
  // Stored by lag: index kComponents * (N - t) + c.
  const auto by_lag = [&](int j) {
    return kComponents * (N - 1 - j / kComponents) + j % kComponents;
  };
  b.gap_lo_.assign(n, 0.0), b.gap_hi_.assign(n, 0.0), b.pos_lo_.assign(n, 0.0),
      b.pos_hi_.assign(n, 0.0), b.cmd_abs_.assign(n, 0.0);
  // w <- w A over A's nonzeros: column j of follower c has rows of follower c (its own block's
  // columns [3, 6)) and of follower c + 1 (that block's columns [0, 3)), in row order.
  std::vector<int> nz_begin(n + 1, 0), nz_row;
  std::vector<double> nz_value;
  nz_row.reserve(static_cast<std::size_t>(n) * 2 * kComponents);
  nz_value.reserve(static_cast<std::size_t>(n) * 2 * kComponents);
  for (int j = 0; j < n; ++j) {
    const int c = j / kComponents + 1, comp = j % kComponents;
    for (int t = c; t <= std::min(c + 1, N); ++t)
      for (int r = 0; r < kComponents; ++r) {
        const double x = rows[(static_cast<std::size_t>(t - 1) * kComponents + r) * kBlock +
                              (t == c ? kComponents : 0) + comp];
        if (x != 0.0) {
          nz_row.push_back(col(t, r));
          nz_value.push_back(x);
        }
      }
    nz_begin[j + 1] = static_cast<int>(nz_row.size());
  }
  // The rows are zero before follower `low`'s columns; each power reaches one follower further
  // (A is lower bidiagonal), so each step costs the support, not n.
  int low = std::max(1, N - 1);
  std::vector<double> next(n, 0.0);
  const auto step = [&](std::vector<double>& w, int from) {
    for (int j = from; j < n; ++j) {
      double acc = 0;
      for (int p = nz_begin[j]; p < nz_begin[j + 1]; ++p) acc += w[nz_row[p]] * nz_value[p];
      next[j] = acc;
    }
    w.swap(next);
  };
  // Work beyond this many coefficient updates gets no bound (a huge platoon over a long
  // horizon): the bound only saves steps, it never changes a metric, and it must not stall the
  // batch before its first step.
  constexpr double kMaxBoundWork = 4e8;
  double work = 0;
  const std::int64_t K = s.steps();
  for (std::int64_t m = 0; m <= K; ++m) {
    double gap_norm = 0, pos_norm = 0, cmd_norm = 0;
    const int from = col(low, kE);
    for (int j = from; j < n; ++j) {
      const int i = by_lag(j);
      b.gap_lo_[i] = std::min(b.gap_lo_[i], gap[j]);
      b.gap_hi_[i] = std::max(b.gap_hi_[i], gap[j]);
      b.pos_lo_[i] = std::min(b.pos_lo_[i], pos[j]);
      b.pos_hi_[i] = std::max(b.pos_hi_[i], pos[j]);
      b.cmd_abs_[i] = std::max(b.cmd_abs_[i], std::abs(cmd[j]));
      gap_norm += std::abs(gap[j]), pos_norm += std::abs(pos[j]), cmd_norm += std::abs(cmd[j]);
    }
    b.gap_sensitivity_ += gap_norm, b.pos_sensitivity_ += pos_norm, b.cmd_sensitivity_ += cmd_norm;
    // Rows that reached exact zeros stay zero: the later powers add nothing, so the bound for any
    // longer horizon is this one (a stable map underflows to zero within some 1e5 steps). A map
    // that has not decayed within kMaxBoundSteps gets no bound: computing it would cost more than
    // it saves, and a very long horizon (T/h = 2e8) must not stall the batch before its first step.
    if (gap_norm == 0 && pos_norm == 0 && cmd_norm == 0) break;
    if (!std::isfinite(gap_norm + pos_norm + cmd_norm) || m >= kMaxBoundSteps) return HorizonBound{};
    low = std::max(1, low - 1);
    work += 3.0 * (n - col(low, kE));
    if (work > kMaxBoundWork) return HorizonBound{};
    step(gap, col(low, kE)), step(pos, col(low, kE)), step(cmd, col(low, kE));
  }
  const bool finite = std::isfinite(b.gap_sensitivity_) && std::isfinite(b.pos_sensitivity_) &&
                      std::isfinite(b.cmd_sensitivity_);
  if (!finite) return HorizonBound{};
  for (int i = 0; i < n; ++i)
    b.pos_abs_max_ = std::max({b.pos_abs_max_, std::abs(b.pos_lo_[i]), std::abs(b.pos_hi_[i])});
  b.followers_ = N;
  b.d_m_ = s.d_m;
  return b;
}

bool HorizonBound::certifies(const double* x, const double* v, const double* a, const double* D,
                             const double* cs, std::ptrdiff_t stride,
                             std::vector<double>& z) const {
  const int N = followers_;
  const auto X = [&](int i) { return x[i * stride]; };
  const auto V = [&](int i) { return v[i * stride]; };
  const auto Acc = [&](int i) { return a[i * stride]; };
  const auto CS = [&](int l) { return l >= 1 && l <= N && cs[l * stride] != 0.0; };
  if (V(0) != 0.0 || Acc(0) != 0.0) return false;  // the leader is not at rest (yet)

  const auto frozen = [&](int i) { return CS(i) || CS(i + 1); };

  // Rounding. (1) Each step of the simulation moves every state value by at most eps from the
  // exact map applied to the rounded state: eps is 128 ulps of a bound on every magnitude, now and
  // later (the positions can move by their deviations' bound), which covers the rounding of
  // x += v h (half an ulp of x), of the command's few terms and of the constants the kernel folds
  // (kv + kp hw, kp d); reading z from x costs less than that again. A quantity then drifts by at
  // most its sensitivity (the sum of its rows' 1-norms over m) times 2 eps. (2) The rows were
  // summed in double over up to K steps: 1e-9 absolute per coefficient (measured ~1e-11) times |z|.
  // (3) This sum's own rounding: relative 1e-12 of its terms.
  double scale = 64, z_total = 0;
  for (int i = 0, head = 0; i <= N; ++i) {
    scale = std::max({scale, std::abs(X(i)), std::abs(V(i)), std::abs(Acc(i))});
    if (i == 0 || frozen(i)) {
      head = i;
    } else {
      z_total += std::abs(X(i) - (X(head) - (i - head) * d_m_)) + std::abs(V(i)) + std::abs(Acc(i));
    }
  }
  scale += N * d_m_ + pos_abs_max_ * z_total;
  const double eps = std::ldexp(scale, -45);
  double z_norm = 0;  // sum of |z| of the segment being checked
  const auto margin = [&](double sensitivity, double magnitude) {
    return 1e-9 + sensitivity * 2 * eps + 1e-9 * z_norm + 1e-12 * magnitude;
  };

  // Segments: a vehicle h at rest (the leader, or frozen), then the moving followers h+1..h+L.
  int h = 0;
  while (h <= N) {
    int L = 0;
    while (h + L + 1 <= N && !frozen(h + L + 1)) ++L;
    if (L > 0) {
      z.assign(static_cast<std::size_t>(kComponents) * L, 0.0);
      for (int t = 1; t <= L; ++t) {
        const int i = h + t;
        z[kComponents * (t - 1) + kE] = X(i) - (X(h) - t * d_m_);
        z[kComponents * (t - 1) + kV] = V(i);
        z[kComponents * (t - 1) + kA] = Acc(i);
      }
      z_norm = 0;
      for (double zj : z) z_norm += std::abs(zj);
      for (int s = 1; s <= L; ++s) {
        double gap_lb = d_m_, cmd_ub = 0, gap_mag = 0, cmd_mag = 0;
        for (int t = 1; t <= s; ++t)
          for (int c = 0; c < kComponents; ++c) {
            const double zj = z[kComponents * (t - 1) + c];
            const int i = kComponents * (s - t) + c;
            const double g = zj * (zj >= 0 ? gap_lo_[i] : gap_hi_[i]);
            const double u = std::abs(zj) * cmd_abs_[i];
            gap_lb += g, cmd_ub += u, gap_mag += std::abs(g), cmd_mag += u;
          }
        if (!(gap_lb > margin(gap_sensitivity_, gap_mag))) return false;
        if (!(cmd_ub + margin(cmd_sensitivity_, cmd_mag) < D[(h + s) * stride])) return false;
      }
      // A frozen vehicle right behind the segment: the last moving one must not reverse into it.
      const int behind = h + L + 1;
      if (behind <= N && !CS(behind)) {
        double pos_lb = 0, mag = 0;
        for (int t = 1; t <= L; ++t)
          for (int c = 0; c < kComponents; ++c) {
            const double zj = z[kComponents * (t - 1) + c];
            const int i = kComponents * (L - t) + c;
            const double p = zj * (zj >= 0 ? pos_lo_[i] : pos_hi_[i]);
            pos_lb += p, mag += std::abs(p);
          }
        const double clearance = (X(h) - L * d_m_) - X(behind);  // e_L = 0 would leave this
        if (!(clearance + pos_lb >
              margin(pos_sensitivity_, mag + std::abs(X(h)) + std::abs(X(behind)))))
          return false;
      }
    }
    h += L + 1;
  }
  return true;
}

}  // namespace platoon
