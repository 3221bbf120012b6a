#pragma once
//! Equivalence of two variants within a margin: the two one-sided tests (TOST; D. J. Schuirmann
//! (1987), J. Pharmacokinet. Biopharm. 15(6), 657-680) next to the ordinary two-sided test of a
//! difference, for theta = A - B measured on paired samples.
//!
//! With alpha in (0, 1/2) and a margin delta > 0 fixed in advance (in the unit of theta):
//!  - equivalent:   the (1 - 2 alpha) two-sided interval of theta lies inside (-delta, +delta).
//!                  This is TOST at level alpha: both H0: theta <= -delta and H0: theta >= delta
//!                  are rejected. It takes precedence: a difference shown to be smaller than the
//!                  margin counts as equivalent even when the interval excludes 0.
//!  - a_lower:      not equivalent, and the (1 - alpha) two-sided interval lies below 0: A is
//!                  lower than B (two-sided test at level alpha), possibly by less than delta.
//!  - a_higher:     not equivalent, and the (1 - alpha) interval lies above 0.
//!  - inconclusive: neither: the data show neither equivalence nor a difference (more samples).
//! The intervals are fixed-n ones (Newcombe's, normal): a verdict is valid at a sample count
//! fixed in advance, not under a data-driven stopping rule.

#include <cstdint>

#include "stats/interval.h"

namespace platoon {

//! The verdict of an equivalence test; see the file comment for the exact rules.
enum class Equivalence { equivalent, a_lower, a_higher, inconclusive };

//! "equivalent", "a_lower", "a_higher" or "inconclusive".
const char* equivalence_name(Equivalence verdict);

//! A verdict with the two intervals of theta = A - B it rests on.
struct EquivalenceResult {
  Equivalence verdict = Equivalence::inconclusive;
  Interval tost;       //!< the (1 - 2 alpha) interval of A - B: equivalent iff inside the margin
  Interval two_sided;  //!< the (1 - alpha) interval of A - B: a_lower / a_higher iff it excludes 0
};

//! The verdict from the two intervals of theta; throws std::invalid_argument unless margin > 0.
EquivalenceResult equivalence_verdict(const Interval& tost, const Interval& two_sided,
                                      double margin);

//! Equivalence of two paired proportions p_A - p_B (counts as in paired_proportions.h), with
//! Newcombe's interval (method 10) at 1 - 2 alpha and 1 - alpha.
EquivalenceResult paired_proportions_equivalence(std::int64_t n11, std::int64_t n10,
                                                 std::int64_t n01, std::int64_t n00, double margin,
                                                 double alpha = 0.05);

//! Equivalence of two paired means from the differences d_i = a_i - b_i (count, sum, sum of
//! squares), with the normal interval of paired_mean_difference at 1 - 2 alpha and 1 - alpha.
EquivalenceResult paired_means_equivalence(std::int64_t n, long double sum_d, long double sum_d_sq,
                                           double margin, double alpha = 0.05);

}  // namespace platoon
