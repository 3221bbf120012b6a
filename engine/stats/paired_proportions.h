#pragma once
//! Two proportions measured on the same samples (common random numbers): variant A and variant B
//! run on identical random inputs, so their collision indicators are paired. The pairing is the
//! point: the difference of correlated estimates has a far smaller variance than that of two
//! independent ones, and only the discordant samples (one collides, the other not) carry it.
//!
//! Joint counts: n11 both collided, n10 A only, n01 B only, n00 neither; n = their sum,
//! p_A = (n11 + n10) / n, p_B = (n11 + n01) / n, p_A - p_B = (n10 - n01) / n.

#include <cstdint>

#include "stats/interval.h"

namespace platoon {

//! Newcombe's hybrid score interval for p_A - p_B from paired counts: R. G. Newcombe (1998),
//! Improved confidence intervals for the difference between binomial proportions based on paired
//! data, Statistics in Medicine 17, 2635-2650, method 10 (no continuity correction).
//!
//! With [l1, u1] and [l2, u2] the Wilson score intervals of p_A and p_B at the same confidence,
//! D = p_A - p_B, and phi the correlation of the two margins,
//!   lo = D - sqrt((p_A - l1)^2 - 2 phi (p_A - l1)(u2 - p_B) + (u2 - p_B)^2),
//!   hi = D + sqrt((u1 - p_A)^2 - 2 phi (u1 - p_A)(p_B - l2) + (p_B - l2)^2),
//! phi = C / sqrt((n11 + n10)(n01 + n00)(n11 + n01)(n10 + n00)), C = n11 n00 - n10 n01, with
//! Newcombe's correction of C: C - n/2 when C > n/2, 0 when 0 <= C <= n/2, C when C < 0; and
//! phi = 0 when any of the four margins is empty. Unlike the Wald interval it stays sensible at
//! the edges: n00 = n or n11 = n gives a nondegenerate interval around 0 inside [-1, 1]. The
//! result is clipped to [-1, 1] and always contains D; n = 0 gives [-1, 1]. Throws
//! std::invalid_argument for a negative count or a confidence outside (0, 1).
Interval newcombe_paired_difference(std::int64_t n11, std::int64_t n10, std::int64_t n01,
                                    std::int64_t n00, double confidence = 0.95);

//! McNemar's exact test of p_A = p_B: under the null each of the m = n10 + n01 discordant pairs
//! is A-only with probability 1/2, so the two-sided p-value is
//! min(1, 2 P(X <= min(n10, n01))), X ~ Binomial(m, 1/2); 1 when m = 0. Summed in log space from
//! the largest term down, stopping once the terms no longer matter: O(sqrt(m)) work, accurate
//! for discordant counts in the millions. Below about 1e-4951 (long double's range) the value
//! underflows to 0, and below about 1e-308 the double does: mcnemar_exact_log_p keeps those.
//! Throws std::invalid_argument for a negative count.
double mcnemar_exact_p(std::int64_t n10, std::int64_t n01);

//! The natural log of mcnemar_exact_p, from the same log-space sum, so it never underflows:
//! ln p = ln 2 + ln C(m, k) - m ln 2 + ln(sum of the tail terms relative to the largest), at most
//! 0. Accurate to about 1e-15 relative in ln p for any counts (0 discordant gives 0).
double mcnemar_exact_log_p(std::int64_t n10, std::int64_t n01);

}  // namespace platoon
