#pragma once
//! The Gilbert-Elliott channel given as a mean loss and a mean burst duration in seconds
//! (comms.mean_loss, comms.burst; `--mean-loss 0.2 --burst 1`) instead of per-message transition
//! probabilities, so that a sweep over the beacon period keeps its bursts in seconds. One
//! canonical form: the seconds spelling is mapped onto p_gb, p_bg at input, before validation and
//! before the job id is computed, so both spellings of a channel are the same experiment, with
//! the same id and the same numbers.
//!
//! The mapping (docs/MODEL.md), with T the time between messages (comms.beacon, or h when it is
//! 0), L the mean loss, B the mean burst duration and e_good, e_bad the loss probabilities in Good
//! and Bad:
//!   - a Bad sojourn lasts 1/p_bg messages on average, i.e. T/p_bg seconds:  p_bg = T / B;
//!   - the long-run loss (p_gb e_bad + p_bg e_good) / (p_gb + p_bg) = L:
//!       p_gb = p_bg (L - e_good) / (e_bad - L).
//! Each result is rounded to 15 significant digits (so that 0.1 (0.2 - 0) / 0.8 is 0.025, as the
//! per-message spelling writes it). Its domain: B >= T (a burst is at least one message, p_bg <=
//! 1), e_good <= L < e_bad, and p_gb <= 1 (a high loss with short bursts may need more than one
//! Good -> Bad transition per message); both keys together, with comms.loss gilbert_elliott and
//! p_gb, p_bg left at their defaults (the channel is given one way).

#include <string>

#include "model/scenario.h"

namespace platoon {

//! p_gb and p_bg of a mean loss `mean_loss`, mean bursts of `burst_s` and messages every
//! `period_s`, with the loss probabilities `e_good`, `e_bad` (file comment). Throws FieldError
//! naming comms.mean_loss or comms.burst at `where` outside the domain.
struct BurstProbabilities {
  double p_gb = 0, p_bg = 1;
};
BurstProbabilities burst_probabilities(double mean_loss, double burst_s, double period_s,
                                       double e_good, double e_bad, const std::string& where);

//! When `e` gives the channel in seconds (comms.given_mean_loss, given_burst_s), sets p_gb and p_bg
//! from them and clears them; otherwise does nothing. Throws FieldError (comms.mean_loss,
//! comms.burst, comms.p_gb, comms.p_bg) at `where` for a spelling that cannot be mapped: one key
//! without the other, a loss model other than gilbert_elliott, p_gb or p_bg given as well, or a
//! value outside the domain.
void resolve_burst_spelling(Experiment& e, const std::string& where);

}  // namespace platoon
