#pragma once
//! The spacing-error propagation H(s) of the paper's Section II.B and a numerical check of
//! ||r H||_inf <= 1 over a frequency grid and the uncertain lag tau in (0, tau0].
//!
//! H(s) = N_H(s) / D_H(s), N_H = ka s^2 + kv s + kp, D_H = tau s^3 + s^2 + gamma s + r kp,
//! gamma = r kv + r kp (r + 1) hw / 2. Note r H(0) = 1 whenever kp > 0, so the supremum is never
//! below 1: a point passes when the grid maximum is 1 up to rounding.

#include <complex>

namespace platoon {

//! Per-term gains and headway of one controller (the same for every predecessor term).
struct ControllerGains {
  int r = 1;        //!< predecessors
  double ka = 0;    //!< acceleration gain
  double kv = 0;    //!< relative-velocity gain, 1/s
  double kp = 0;    //!< spacing-error gain, 1/s^2
  double hw_s = 0;  //!< time headway
};

//! The grid the numerical check searches.
struct RhGrid {
  double w_min_rad_s = 1e-4;  //!< lowest frequency (log grid)
  double w_max_rad_s = 1e3;   //!< highest frequency
  int n_w = 4000;             //!< frequencies, log-spaced
  int n_tau = 25;             //!< lags tau0 k / n_tau, k = 1..n_tau, plus tau0 * {1e-3, 1e-2}
  bool refine = true;         //!< polish the best grid point by golden-section search in log w
};

//! The largest |r H(jw)| found and where.
struct RhPeak {
  double max_rh = 0;     //!< max |r H(jw)| over the grid
  double w_rad_s = 0;    //!< frequency of the maximum
  double tau_s = 0;      //!< lag of the maximum
  bool hurwitz = false;  //!< D_H Hurwitz for every tau of the grid (else the norm is meaningless)
};

//! r H(jw) at one lag tau_s and frequency w_rad_s.
std::complex<double> rh_at(const ControllerGains& g, double tau_s, double w_rad_s);

//! Whether D_H(s) = tau s^3 + s^2 + gamma s + r kp is Hurwitz (Routh: all > 0, gamma > tau r kp).
bool dh_hurwitz(const ControllerGains& g, double tau_s);

//! The numerical sup of |r H(jw)| over the grid's frequencies and tau in (0, tau0_s].
RhPeak max_rh(const ControllerGains& g, double tau0_s, const RhGrid& grid = {});

//! Shorthand with loose arguments.
RhPeak max_rh(int r, double ka, double kv, double kp, double hw_s, double tau0_s,
              const RhGrid& grid = {});

}  // namespace platoon
