#pragma once
//! Difference of two means measured on the same samples (common random numbers), from the
//! per-sample differences d_i = a_i - b_i: pairing removes the shared variance, so the interval
//! of the difference is much narrower than from two independent runs.

#include <cstdint>

#include "stats/metrics.h"

namespace platoon {

//! Mean of the paired differences d_i from their count n, sum and sum of squares, with the
//! standard error s / sqrt(n) (s the sample standard deviation, divisor n - 1) and the normal
//! interval mean -/+ z se at the given two-sided confidence; in the unit of d. Fixed-n, not
//! anytime-valid. n = 0 gives all zeros; n = 1 gives se = +inf and the interval (-inf, +inf), so
//! that no verdict can rest on one sample. Throws std::invalid_argument for n < 0 or a
//! confidence outside (0, 1).
Estimate paired_mean_difference(std::int64_t n, long double sum_d, long double sum_d_sq,
                                double confidence = 0.95);

}  // namespace platoon
