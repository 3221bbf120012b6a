#pragma once
//! p-values kept with their logarithm, so that a tiny p (McNemar's exact test at thousands of
//! discordant pairs, a normal test at |z| > 38) is neither printed nor decided as 0.

namespace platoon {

//! A p-value: its double value (0 once it underflows, below about 1e-308) and its natural log
//! (finite for every p > 0, however small). Every verdict decides on `value` (significant at
//! level alpha iff value < alpha), the number a table prints when it is a normal double.
struct PValue {
  double value = 1;  //!< p in [0, 1]; 0 only when it underflows or p is exactly 0
  double log = 0;    //!< ln p, <= 0; -inf only when p is exactly 0
  //! Whether the test rejects at level alpha: value < alpha.
  bool below(double alpha) const { return value < alpha; }
};

//! The p-value with natural log `log_p` (clamped to <= 0); value = exp(log_p).
PValue p_value_from_log(double log_p);

//! ln P(Z > z) for a standard normal Z, accurate to about 1e-14 relative for every finite z:
//! ln(erfc(z / sqrt 2) / 2) up to z = 30, beyond it the asymptotic series of Mills' ratio,
//! ln phi(z) - ln z + ln(1 - z^-2 + 3 z^-4 - 15 z^-6 + 105 z^-8). +inf gives -inf, -inf gives 0.
double log_normal_upper_tail(double z);

//! The two-sided normal test of a mean 0 from an estimate and its standard error:
//! p = 2 P(Z > |estimate| / se), capped at 1. se = 0 gives p = 1 for estimate 0 and p = 0
//! (log -inf) otherwise; a non-finite se (one sample) gives p = 1 (z = 0).
PValue normal_two_sided_p(double estimate, double se);

//! The one-sided normal test of H0: theta <= bound against theta > bound:
//! p = P(Z > (estimate - bound) / se): se = 0 gives 0 when estimate > bound, else 1; a
//! non-finite se gives 1/2 (z = 0).
PValue normal_one_sided_p(double estimate, double se, double bound);

}  // namespace platoon
