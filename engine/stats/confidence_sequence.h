#pragma once
//! Anytime-valid confidence sequences (CS): intervals C_n with P(the mean lies in C_n for every n
//! at once) >= confidence. A fixed-n interval (Wilson, normal) is valid only at one n fixed in
//! advance; looked at after every block and stopped when it looks good, it covers far less often
//! than its nominal level. A CS stays valid under any stopping rule, data-driven included, so a
//! run may sample block by block and stop as soon as the interval is narrow enough.
//!
//! References:
//!  - H. Robbins (1970), Statistical methods related to the law of the iterated logarithm,
//!    Ann. Math. Statist. 41(5): the beta-binomial mixture martingale and Ville's inequality.
//!  - S. R. Howard, A. Ramdas, J. McAuliffe, J. Sekhon (2021), Time-uniform, nonparametric,
//!    nonasymptotic confidence sequences, Ann. Statist. 49(2): the polynomial stitched boundary
//!    (Theorem 1), the empirical-Bernstein CS (Theorem 4), the tuned mixture (optimal rho).

#include <cstdint>

#include "stats/interval.h"

namespace platoon {

//! Beta-binomial mixture CS for a Bernoulli mean p after `successes` in `n` trials (Robbins).
//!
//! For each p, M_n(p) = B(a + S, b + n - S) / B(a, b) / (p^S (1 - p)^(n - S)) is the likelihood
//! ratio of a Beta(a, b) mixture of alternatives against p: a nonnegative martingale with M_0 = 1
//! under p, so by Ville's inequality P_p(M_n(p) >= 1/alpha for some n) <= alpha, and
//! C_n = {p : M_n(p) < 1/alpha}, alpha = 1 - confidence, covers p at all n at once. The prior may
//! depend on p (each p has its own martingale) but never on the data:
//!  - tuned_n <= 0: the Jeffreys prior a = b = 1/2 for every p. Invariant, and of high density
//!    near 0 and 1 where collision probabilities live; log M_n(p) is convex in p, so C_n is an
//!    interval. Its squared halfwidth is about (2 ln(1/alpha) + ln(n) + 0.45) p (1 - p) / n: at
//!    95% it needs 3.5x the samples of the fixed-n Wilson interval at n = 1e3, 4.1x at 1e4 and
//!    4.7x at 1e5 (the ln n is the price of holding at every n).
//!  - tuned_n > 0: for each p a Beta prior centred on p, a = r / (1 - p), b = r / p, with
//!    r = max(rho - p (1 - p), 1e-3 p (1 - p)) and rho = p (1 - p) tuned_n / (2 ln(1/alpha) +
//!    ln(1 + 2 ln(1/alpha))): the conjugate form of Howard et al.'s two-sided normal mixture with
//!    rho optimal at intrinsic time p (1 - p) tuned_n (as in the confseq library's
//!    bernoulli_confidence_interval); a and b are floored at 1/2, else near p = 0 the prior
//!    would follow p to 0 and one success could not exclude p = 0 (the floor acts only where
//!    p tuned_n or (1 - p) tuned_n is below about 4). The interval is narrowest near
//!    n = tuned_n, where it needs 2.4x the Wilson samples, and 2.5-2.7x at n = tuned_n / 3 or
//!    3 tuned_n. Fix tuned_n before sampling, at the n where the run expects to stop (2.5x the
//!    Wilson requirement for the target precision at the worst case p = 1/2).
//!
//! The ends are the roots of log M_n(p) = ln(1/alpha) on each side of the MLE S / n (M_n <= 1),
//! found to a relative 1e-12 by safeguarded false position and rounded outwards. S = 0 gives
//! lo = 0 exactly, S = n gives hi = 1 exactly, n = 0 gives [0, 1]. Throws std::invalid_argument
//! unless 0 <= successes <= n, 0 < confidence < 1 and tuned_n is finite and at most
//! kMaxTunedN (the numerically valid domain, below).
//!
//! The numerically valid domain (issue 36): log M_n is a difference of log-gamma values of the
//! prior's a and b, about rho ~ tuned_n / 8; in long double (64-bit significand) each carries an
//! error of about 5e-20 a ln a, which must stay far below the threshold ln(1/alpha). Up to
//! tuned_n = kMaxTunedN (a, b ~ 1e14) it is below 1e-4; near 1e20 it is of order 1 and the
//! interval collapses onto the estimate (a precision target with --halfwidth 1e-12, tuned at
//! 2.4e24, gave [0.178, 0.178] at n = 500). Callers refuse a target whose tuning lies beyond.
Interval bernoulli_cs(std::int64_t successes, std::int64_t n, double confidence = 0.95,
                      double tuned_n = 0);

//! The largest tuned_n bernoulli_cs computes (file comment: the numerically valid domain).
inline constexpr double kMaxTunedN = 1e15;

//! Half the width of bernoulli_cs(successes, n, confidence, tuned_n): the precision reached.
double bernoulli_cs_halfwidth(std::int64_t successes, std::int64_t n, double confidence = 0.95,
                              double tuned_n = 0);

//! Howard et al.'s polynomial stitched boundary (2021, Theorem 1, eq. (10)) with s = 1.4, eta = 2:
//! for a process S_t that is sub-gamma with variance process V_t and scale c,
//! P(S_t >= u(V_t) for some t) <= alpha, where, with v = max(V, v_min),
//!   u(V) = sqrt(k1^2 v l(v) + (k2 c l(v))^2) + k2 c l(v),
//!   l(v) = s ln ln(eta v / v_min) + ln(zeta(s) / (alpha ln(eta)^s)),
//!   k1 = (eta^(1/4) + eta^(-1/4)) / sqrt(2), k2 = (sqrt(eta) + 1) / 2.
//! v_min > 0 is fixed in advance (the boundary is flat below it); V, v_min in the squared unit
//! of the observations, c and the result in their unit.
double stitched_boundary(double variance_process, double alpha, double v_min, double scale);

//! Empirical-Bernstein CS for the mean of i.i.d. values x_i in [lo_bound, hi_bound] (Howard et
//! al. 2021, Theorem 4): for any predictable centres xhat_(i-1) in the range, sum (x_i - mu) is
//! sub-exponential, hence sub-gamma, with variance process V = sum (x_i - xhat_(i-1))^2 and
//! scale c = hi_bound - lo_bound. With the stitched boundary at alpha / 2 on each side,
//!   C_n = [sum / n - u(V) / n, sum / n + u(V) / n] intersected with [lo_bound, hi_bound],
//! u = stitched_boundary(V, alpha / 2, v_min = c^2, c), alpha = 1 - confidence: valid at every
//! n at once. `variance_process` is V (in the squared unit of x); n < 2 gives the whole range.
Interval empirical_bernstein_cs(std::int64_t n, double sum, double variance_process,
                                double lo_bound, double hi_bound, double confidence = 0.95);

//! CS for the mean of i.i.d. values in [lo_bound, hi_bound] from their count, sum and sum of
//! squares only: empirical_bernstein_cs with every centre fixed at lo_bound, so
//! V = sum (x_i - lo_bound)^2 = sum_sq - 2 lo_bound sum + n lo_bound^2. Tight when most values
//! sit at the lower bound (the collision count N in [0, followers] and the severity S, both 0
//! in the samples without collision): then V is close to n times the variance. For a mean far
//! from lo_bound, BoundedMeanCs centres each block on the earlier blocks' mean instead.
//! n < 2 gives [lo_bound, hi_bound]. Throws std::invalid_argument unless lo_bound < hi_bound and
//! 0 < confidence < 1.
Interval bounded_mean_cs(std::int64_t n, double sum, double sum_sq, double lo_bound,
                         double hi_bound, double confidence = 0.95);

//! The empirical-Bernstein CS accumulated block by block: each block's values are centred on the
//! mean of all the blocks before it (lo_bound for the first), a predictable centre, so V stays
//! close to n times the variance wherever the mean lies. Blocks must be fed in sampling order;
//! a single block gives exactly bounded_mean_cs.
class BoundedMeanCs {
 public:
  //! An empty sequence for values in [lo_bound, hi_bound]; throws unless lo_bound < hi_bound.
  BoundedMeanCs(double lo_bound, double hi_bound);
  //! Adds one block: its sample count, sum and sum of squares.
  void add_block(std::int64_t n, double sum, double sum_sq);
  //! The CS after the blocks added so far.
  Interval interval(double confidence = 0.95) const;
  //! Samples added so far.
  std::int64_t samples() const { return n_; }
  //! Sample mean so far (lo_bound before any sample).
  double mean() const;
  //! V = sum (x_i - centre of x_i's block)^2 so far, in the squared unit of the values.
  double variance_process() const { return static_cast<double>(v_); }

 private:
  double lo_, hi_;
  std::int64_t n_ = 0;
  long double sum_ = 0, v_ = 0;
};

}  // namespace platoon
