#pragma once
//! What the V2V channel delivers (docs/MODEL.md, "what a follower knows"): the beacon period, the
//! latency, the loss process and what the controller does with missing or old messages.
//! A plain struct; its defaults are the ideal channel of the paper (every step, no delay, no loss).

#include <optional>

namespace platoon {

//! How messages are lost on each directed link (j -> i).
enum class LossModel {
  none,            //!< every message arrives
  bernoulli,       //!< each message lost with probability loss_p
  gilbert_elliott  //!< a two-state (Good/Bad) Markov chain per link
};
//! What a follower does with a term whose newest message is old.
enum class OnLoss {
  hold,    //!< use the newest message received, however old
  degrade  //!< drop the term (for q = 1 only its ka a_{i-1} part) when older than max_age
};
//! How a held message is used.
enum class Compensation {
  none,      //!< as received
  kinematic  //!< advanced by its age: x + v age + a age^2 / 2, v + a age
};

struct CommsSpec {
  double beacon_s = 0;   //!< time between broadcasts; 0 = every step (h). A multiple of h.
  double latency_s = 0;  //!< delay from sending to receiving; a multiple of h
  LossModel loss = LossModel::none;
  double loss_p = 0;  //!< bernoulli: probability that a message is lost
  double p_gb = 0;    //!< gilbert_elliott: P(Good -> Bad) per message
  double p_bg = 1;    //!< gilbert_elliott: P(Bad -> Good) per message (mean burst 1 / p_bg)
  double e_good = 0;  //!< gilbert_elliott: loss probability in Good
  double e_bad = 1;   //!< gilbert_elliott: loss probability in Bad
  //! gilbert_elliott in the units people think in (model/burst_spelling.h): the mean loss and the
  //! mean Bad-burst duration (s), as given. resolve_burst_spelling maps them onto p_gb and p_bg
  //! and clears them, before an experiment is validated or its id computed: the kernel and every
  //! written experiment see the per-message form only.
  std::optional<double> given_mean_loss, given_burst_s;
  OnLoss on_loss = OnLoss::hold;
  double max_age_s = 0.5;  //!< degrade: a message older than this is not used
  Compensation compensation = Compensation::none;

  //! The long-run fraction of messages lost: loss_p, or (p_gb e_bad + p_bg e_good) / (p_gb + p_bg).
  double mean_loss() const;
  //! Member-wise: validation compares a spec with its defaults.
  bool operator==(const CommsSpec&) const = default;
};

const char* loss_model_name(LossModel m);
const char* on_loss_name(OnLoss o);

}  // namespace platoon
