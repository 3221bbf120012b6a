#include "stats/confidence_sequence.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "stats/log_gamma.h"

namespace platoon {

namespace {

void check_confidence(double confidence) {
  if (!(confidence > 0 && confidence < 1))
    throw std::invalid_argument("confidence must be in (0, 1)");
}

long double log_beta(long double a, long double b) {
  return log_gamma(a) + log_gamma(b) - log_gamma(a + b);
}

//! log M_n(p) - ln(1/alpha) for the beta-binomial mixture of bernoulli_cs: negative inside the CS.
class BernoulliMixture {
 public:
  BernoulliMixture(std::int64_t successes, std::int64_t n, double alpha, double tuned_n)
      : s_(static_cast<long double>(successes)),
        f_(static_cast<long double>(n - successes)),  // n - S in integers: b + (n - S) exactly
        log_threshold_(std::log(1.0L / static_cast<long double>(alpha))),
        tuned_n_(tuned_n) {
    const long double l = log_threshold_;
    rho_per_variance_ = static_cast<long double>(tuned_n) / (2 * l + std::log1p(2 * l));
    if (tuned_n_ <= 0) fixed_part_ = log_beta(0.5L + s_, 0.5L + f_) - log_beta(0.5L, 0.5L);
  }

  long double excess(double p) const {
    const long double pl = p;
    const long double lik = s_ * std::log(pl) + f_ * std::log1p(-pl);
    if (tuned_n_ <= 0) return fixed_part_ - lik - log_threshold_;
    const long double pq = pl * (1 - pl);
    const long double r = std::max(rho_per_variance_ * pq - pq, 1e-3L * pq);
    // Prior mean a / (a + b) = p; the floor at 1/2 (Jeffreys) keeps some prior mass away from p
    // as p -> 0 or 1, where r / (1 - p) or r / p vanishes and one success could not exclude p.
    const long double a = std::max(0.5L, r / (1 - pl)), b = std::max(0.5L, r / pl);
    return log_beta(a + s_, b + f_) - log_beta(a, b) - lik - log_threshold_;
  }

 private:
  long double s_, f_, log_threshold_;
  double tuned_n_;
  long double rho_per_variance_ = 0, fixed_part_ = 0;
};

//! Narrows a bracket with excess(inside) < 0 <= excess(outside) down to a relative 1e-12 and
//! returns its outer end, so that the interval it bounds errs on the wide side. Illinois false
//! position (superlinear), with a bisection step whenever the bracket fails to halve in three
//! steps or an end's value is infinite (M_n(p) at p = 0 or 1). `guess` is probed first.
template <class Excess>
double solve_outer(const Excess& excess, double inside, double outside, double guess) {
  // excess(inside) may be NaN at the start (0 log 0 at an MLE of 0 or 1): that forces bisection.
  long double f_in = excess(inside), f_out = excess(outside);
  if (guess > std::min(inside, outside) && guess < std::max(inside, outside)) {
    const long double f = excess(guess);  // a first probe near the root saves most steps
    (f < 0 ? inside : outside) = guess;
    (f < 0 ? f_in : f_out) = f;
  }
  int last = 0;  // the end the previous step moved: -1 inside, +1 outside
  double width_3_ago = std::abs(outside - inside);
  for (int it = 1; it <= 400; ++it) {
    const double width = std::abs(outside - inside);
    if (width <= 1e-12 * std::abs(inside)) break;
    bool bisect = !std::isfinite(f_in) || !std::isfinite(f_out) || !(f_out > f_in);
    if (it % 3 == 0) {
      if (width > 0.5 * width_3_ago) bisect = true;  // false position stalling
      width_3_ago = width;
    }
    const double mid = 0.5 * (inside + outside);
    double x =
        bisect ? mid : inside + static_cast<double>(-f_in / (f_out - f_in)) * (outside - inside);
    // At least a quarter of the tolerance from either end (Brent's rule): once one end is at the
    // root, the next step lands just across it and closes the bracket.
    const double step = 0.25e-12 * std::abs(inside), dir = outside > inside ? 1.0 : -1.0;
    if (!(std::abs(x - inside) >= step)) x = inside + dir * step;  // also catches NaN
    if (std::abs(outside - x) < step) x = outside - dir * step;
    if (!(x > std::min(inside, outside) && x < std::max(inside, outside))) x = mid;
    if (x == inside || x == outside) break;  // adjacent doubles
    const long double fx = excess(x);
    if (fx < 0) {  // NaN counts as outside: conservative
      inside = x;
      f_in = fx;
      if (last == -1) f_out /= 2;  // Illinois: the outside end kept twice, halve its value
      last = -1;
    } else {
      outside = x;
      f_out = fx;
      if (last == 1) f_in /= 2;
      last = 1;
    }
  }
  return outside;
}

// The stitched boundary's fixed shape: Howard et al.'s recommended s = 1.4 and eta = 2.
constexpr double kStitchS = 1.4;
constexpr double kStitchEta = 2.0;
constexpr double kZetaOfS = 3.1055472779775;  // Riemann zeta(1.4)

}  // namespace

Interval bernoulli_cs(std::int64_t successes, std::int64_t n, double confidence, double tuned_n) {
  check_confidence(confidence);
  if (n < 0 || successes < 0 || successes > n)
    throw std::invalid_argument("bernoulli_cs needs 0 <= successes <= n");
  // A NaN prior would make every p look 'outside' and collapse the interval onto the MLE.
  if (!std::isfinite(tuned_n)) throw std::invalid_argument("bernoulli_cs needs a finite tuned_n");
  if (tuned_n > kMaxTunedN)
    throw std::invalid_argument("bernoulli_cs: tuned_n beyond the 1e15 it computes exactly");
  if (n == 0) return {0.0, 1.0};
  const BernoulliMixture mixture(successes, n, 1.0 - confidence, tuned_n);
  const auto excess = [&mixture](double p) { return mixture.excess(p); };
  const double p_hat = static_cast<double>(successes) / static_cast<double>(n);
  // M_n(p_hat) <= 1 < 1/alpha: the MLE is always inside; M_n -> infinity at an end with data.
  // Probe at about the Jeffreys halfwidth sqrt((2 ln(1/alpha) + ln n) p q / n), plus a 1/n term
  // for S near 0 or n; the tuned interval is narrower, so the probe usually lands outside.
  const double nd = static_cast<double>(n);
  const double c = 2 * std::log(1 / (1 - confidence)) + std::log(nd) + 1;
  const double h = std::sqrt(c * p_hat * (1 - p_hat) / nd) + 0.5 * c / nd;
  Interval cs{0.0, 1.0};
  if (successes > 0) cs.lo = solve_outer(excess, p_hat, 0.0, p_hat - h);
  if (successes < n) cs.hi = solve_outer(excess, p_hat, 1.0, p_hat + h);
  cs.lo = std::min(cs.lo, p_hat);
  cs.hi = std::max(cs.hi, p_hat);
  return cs;
}

double bernoulli_cs_halfwidth(std::int64_t successes, std::int64_t n, double confidence,
                              double tuned_n) {
  return bernoulli_cs(successes, n, confidence, tuned_n).halfwidth();
}

double stitched_boundary(double variance_process, double alpha, double v_min, double scale) {
  if (!(alpha > 0 && alpha < 1) || !(v_min > 0) || !(scale >= 0) || !(variance_process >= 0))
    throw std::invalid_argument(
        "stitched_boundary needs 0 < alpha < 1, v_min > 0, scale >= 0, variance_process >= 0");
  const double k1 = (std::pow(kStitchEta, 0.25) + std::pow(kStitchEta, -0.25)) / std::sqrt(2.0);
  const double k2 = (std::sqrt(kStitchEta) + 1) / 2;
  const double v = std::max(variance_process, v_min);
  const double ell = kStitchS * std::log(std::log(kStitchEta * v / v_min)) +
                     std::log(kZetaOfS / (alpha * std::pow(std::log(kStitchEta), kStitchS)));
  const double linear = k2 * scale * ell;
  return std::sqrt(k1 * k1 * v * ell + linear * linear) + linear;
}

Interval empirical_bernstein_cs(std::int64_t n, double sum, double variance_process,
                                double lo_bound, double hi_bound, double confidence) {
  check_confidence(confidence);
  if (!(lo_bound < hi_bound)) throw std::invalid_argument("bounds must satisfy lo < hi");
  if (n < 2) return {lo_bound, hi_bound};
  const double range = hi_bound - lo_bound;
  const double nn = static_cast<double>(n);
  // In units of the range: values in [0, 1], V / range^2, v_min = 1 (one maximal squared step).
  const double v_unit = std::max(0.0, variance_process) / (range * range);
  const double radius = range * stitched_boundary(v_unit, (1.0 - confidence) / 2, 1.0, 1.0) / nn;
  const double mean = std::clamp(sum / nn, lo_bound, hi_bound);
  return {std::max(lo_bound, mean - radius), std::min(hi_bound, mean + radius)};
}

namespace {

//! sum (x_i - centre)^2 of a block from its sums; >= 0 (rounding can only go below it).
long double centred_squares(std::int64_t n, double sum, double sum_sq, double centre) {
  const long double c = centre;
  const long double v =
      static_cast<long double>(sum_sq) - 2 * c * sum + static_cast<long double>(n) * c * c;
  return std::max(0.0L, v);
}

}  // namespace

Interval bounded_mean_cs(std::int64_t n, double sum, double sum_sq, double lo_bound,
                         double hi_bound, double confidence) {
  if (!(lo_bound < hi_bound)) throw std::invalid_argument("bounds must satisfy lo < hi");
  const long double v = centred_squares(n, sum, sum_sq, lo_bound);
  return empirical_bernstein_cs(n, sum, static_cast<double>(v), lo_bound, hi_bound, confidence);
}

BoundedMeanCs::BoundedMeanCs(double lo_bound, double hi_bound) : lo_(lo_bound), hi_(hi_bound) {
  if (!(lo_bound < hi_bound)) throw std::invalid_argument("bounds must satisfy lo < hi");
}

void BoundedMeanCs::add_block(std::int64_t n, double sum, double sum_sq) {
  if (n < 0) throw std::invalid_argument("a block cannot have a negative sample count");
  if (n == 0) return;
  v_ += centred_squares(n, sum, sum_sq, mean());  // centre fixed before this block's values
  n_ += n;
  sum_ += sum;
}

double BoundedMeanCs::mean() const {
  if (n_ == 0) return lo_;
  return std::clamp(static_cast<double>(sum_ / static_cast<long double>(n_)), lo_, hi_);
}

Interval BoundedMeanCs::interval(double confidence) const {
  return empirical_bernstein_cs(n_, static_cast<double>(sum_), static_cast<double>(v_), lo_, hi_,
                                confidence);
}

}  // namespace platoon
