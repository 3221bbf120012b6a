#pragma once
//! Is a mean below or above a threshold p0? Read off an anytime-valid confidence sequence
//! (confidence_sequence.h): sample until the sequence excludes p0, then say on which side it lies.
//!
//! The error control: under the true mean mu, P(the sequence ever excludes mu) <= alpha =
//! 1 - confidence, at every n at once. A wrong "below" needs hi < p0 <= mu (the sequence excludes
//! mu), a wrong "above" needs lo > p0 >= mu: so whatever the stopping rule (stop at the first
//! exclusion, or at a cap), the chance of a wrong verdict is at most alpha, and at most alpha when
//! mu = p0 exactly, where both verdicts are wrong. "undecided" is never wrong, only costly: it
//! means the cap came first (mu too close to p0 for the samples allowed).

#include "stats/interval.h"

namespace platoon {

//! Where a confidence sequence puts a mean against a threshold: below or above p0, or, with an
//! indifference zone [p0 - zone, p0 + zone], within it (the sequence lies inside the zone: the
//! mean is, with the same error control, too close to p0 for the question to matter).
enum class ThresholdVerdict { below, above, undecided, within_zone };

//! "below", "above", "undecided" or "within_zone".
const char* threshold_verdict_name(ThresholdVerdict v);

//! below iff cs.hi < p0, above iff cs.lo > p0; else within_zone iff zone > 0 and
//! p0 - zone <= cs.lo and cs.hi <= p0 + zone; else undecided (a sequence that touches p0 has
//! not excluded it). A wrong within_zone needs the sequence to exclude the mean, as a wrong
//! below or above does: the error control is the same (at most 1 - confidence).
ThresholdVerdict threshold_verdict(const Interval& cs, double p0, double zone = 0);

}  // namespace platoon
