#pragma once
//! Holm's step-down adjustment (S. Holm (1979), A simple sequentially rejective multiple test
//! procedure, Scand. J. Statist. 6(2), 65-70): over a family of m tests it controls the
//! family-wise error rate (the chance of any false rejection) at alpha under any dependence, and
//! rejects at least what Bonferroni (p < alpha / m) rejects.
//!
//! With the p-values sorted, p_(1) <= ... <= p_(m), the adjusted values are
//!   p~_(i) = min(1, max_{j <= i} (m - j + 1) p_(j)),
//! and a test is rejected at family-wise level alpha iff its adjusted p is below alpha.

#include <vector>

namespace platoon {

//! Holm-adjusted natural logs of p-values from their natural logs (kept in logs so that tiny
//! p-values adjust without underflow), in the input's order. NaN entries are no test: they stay
//! NaN and do not count in m. Ties keep their input order.
std::vector<double> holm_adjusted_log_p(const std::vector<double>& log_p);

}  // namespace platoon
