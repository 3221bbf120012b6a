#include "stability/transfer_function.h"

#include <cmath>
#include <vector>

namespace platoon {

std::complex<double> rh_at(const ControllerGains& g, double tau_s, double w_rad_s) {
  const double w = w_rad_s, w2 = w * w;
  const double gamma = g.r * g.kv + g.r * g.kp * (g.r + 1) * g.hw_s / 2.0;
  const std::complex<double> num(g.r * (g.kp - g.ka * w2), g.r * g.kv * w);
  const std::complex<double> den(g.r * g.kp - w2, gamma * w - tau_s * w2 * w);
  return num / den;
}

bool dh_hurwitz(const ControllerGains& g, double tau_s) {
  const double gamma = g.r * g.kv + g.r * g.kp * (g.r + 1) * g.hw_s / 2.0;
  const double c0 = g.r * g.kp;
  return tau_s > 0 && gamma > 0 && c0 > 0 && gamma > tau_s * c0;
}

RhPeak max_rh(const ControllerGains& g, double tau0_s, const RhGrid& grid) {
  std::vector<double> taus = {tau0_s * 1e-3, tau0_s * 1e-2};
  for (int k = 1; k <= grid.n_tau; ++k) taus.push_back(tau0_s * k / grid.n_tau);

  const int n = grid.n_w < 2 ? 2 : grid.n_w;
  const double lo = std::log(grid.w_min_rad_s), hi = std::log(grid.w_max_rad_s);
  std::vector<double> ws(n);
  for (int i = 0; i < n; ++i) ws[i] = std::exp(lo + (hi - lo) * i / (n - 1));

  RhPeak peak;
  peak.hurwitz = true;
  int best_i = -1;
  // The w -> 0 limit: r H(0) = r kp / (r kp) = 1 whenever kp > 0; the supremum includes it.
  if (g.kp > 0) {
    peak.max_rh = std::abs(rh_at(g, tau0_s, 0.0));
    peak.w_rad_s = 0.0;
    peak.tau_s = tau0_s;
  }
  for (double tau : taus) {
    if (!dh_hurwitz(g, tau)) peak.hurwitz = false;
    for (int i = 0; i < n; ++i) {
      const double m = std::abs(rh_at(g, tau, ws[i]));
      if (m > peak.max_rh) {
        peak.max_rh = m;
        peak.w_rad_s = ws[i];
        peak.tau_s = tau;
        best_i = i;
      }
    }
  }
  if (grid.refine && best_i >= 0) {
    // Golden-section search for the maximum in log w between the grid neighbours.
    double a = std::log(ws[best_i > 0 ? best_i - 1 : 0]);
    double b = std::log(ws[best_i + 1 < n ? best_i + 1 : n - 1]);
    const double phi = (std::sqrt(5.0) - 1.0) / 2.0;
    auto f = [&](double lw) { return std::abs(rh_at(g, peak.tau_s, std::exp(lw))); };
    double c = b - phi * (b - a), d = a + phi * (b - a);
    double fc = f(c), fd = f(d);
    for (int it = 0; it < 80; ++it) {
      if (fc > fd) {
        b = d;
        d = c;
        fd = fc;
        c = b - phi * (b - a);
        fc = f(c);
      } else {
        a = c;
        c = d;
        fc = fd;
        d = a + phi * (b - a);
        fd = f(d);
      }
    }
    const double lw = (a + b) / 2.0, m = f(lw);
    if (m > peak.max_rh) {
      peak.max_rh = m;
      peak.w_rad_s = std::exp(lw);
    }
  }
  return peak;
}

RhPeak max_rh(int r, double ka, double kv, double kp, double hw_s, double tau0_s,
              const RhGrid& grid) {
  return max_rh(ControllerGains{r, ka, kv, kp, hw_s}, tau0_s, grid);
}

}  // namespace platoon
