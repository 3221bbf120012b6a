#include "model/burst_spelling.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>

#include "model/validate.h"

namespace platoon {

namespace {

//! x rounded to 15 significant digits: the canonical form of a mapped probability.
double canonical(double x) {
  return std::strtod(fmt::format("{:.15g}", x).c_str(), nullptr);
}

}  // namespace

BurstProbabilities burst_probabilities(double mean_loss, double burst_s, double period_s,
                                       double e_good, double e_bad, const std::string& where) {
  if (!(std::isfinite(burst_s) && burst_s > 0 && burst_s >= period_s))
    throw FieldError("comms.burst", where,
                     fmt::format("comms.burst = {} s is not allowed: a mean burst lasts at least "
                                 "one message, so it must be >= the time between messages "
                                 "(comms.beacon, or h when it is 0) = {} s",
                                 burst_s, period_s));
  if (!(e_good < e_bad))
    throw FieldError("comms.mean_loss", where,
                     fmt::format("comms.mean_loss needs e_good < e_bad (here {} and {}): with "
                                 "e_good >= e_bad the bursts do not set the loss; give p_gb and "
                                 "p_bg",
                                 e_good, e_bad));
  if (!(std::isfinite(mean_loss) && mean_loss >= e_good && mean_loss < e_bad))
    throw FieldError("comms.mean_loss", where,
                     fmt::format("comms.mean_loss = {} is not allowed: the mean loss of a "
                                 "Gilbert-Elliott channel lies in [e_good, e_bad) = [{}, {})",
                                 mean_loss, e_good, e_bad));
  BurstProbabilities p;
  p.p_bg = canonical(period_s / burst_s);
  p.p_gb = canonical(p.p_bg * (mean_loss - e_good) / (e_bad - mean_loss));
  if (p.p_gb > 1)
    throw FieldError(
        "comms.mean_loss", where,
        fmt::format("comms.mean_loss = {} with comms.burst = {} s at {} s between messages needs "
                    "p_gb = {:.6g} > 1 (more than one Good -> Bad transition per message): give "
                    "longer bursts or a lower mean loss",
                    mean_loss, burst_s, period_s, p.p_gb));
  return p;
}

void resolve_burst_spelling(Experiment& e, const std::string& where) {
  CommsSpec& c = e.scenario.comms;
  if (!c.given_mean_loss && !c.given_burst_s) return;
  if (!c.given_mean_loss || !c.given_burst_s)
    throw FieldError(c.given_mean_loss ? "comms.mean_loss" : "comms.burst", where,
                     fmt::format("{} is given without {}: the channel in seconds takes both, "
                                 "comms.mean_loss (the long-run fraction of messages lost) and "
                                 "comms.burst (the mean Bad-burst duration, s)",
                                 c.given_mean_loss ? "comms.mean_loss" : "comms.burst",
                                 c.given_mean_loss ? "comms.burst" : "comms.mean_loss"));
  if (c.loss != LossModel::gilbert_elliott)
    throw FieldError("comms.mean_loss", where,
                     fmt::format("comms.mean_loss and comms.burst give a gilbert_elliott channel, "
                                 "but comms.loss is {}",
                                 loss_model_name(c.loss)));
  const CommsSpec defaults;
  if (c.p_gb != defaults.p_gb || c.p_bg != defaults.p_bg)
    throw FieldError(c.p_gb != defaults.p_gb ? "comms.p_gb" : "comms.p_bg", where,
                     fmt::format("the channel is given twice: comms.mean_loss and comms.burst set "
                                 "p_gb and p_bg (here p_gb = {}, p_bg = {}); give one spelling",
                                 c.p_gb, c.p_bg));
  const double period_s = c.beacon_s > 0 ? c.beacon_s : e.scenario.h_s;
  const BurstProbabilities p =
      burst_probabilities(*c.given_mean_loss, *c.given_burst_s, period_s, c.e_good, c.e_bad, where);
  c.p_gb = p.p_gb;
  c.p_bg = p.p_bg;
  c.given_mean_loss.reset();
  c.given_burst_s.reset();
}

}  // namespace platoon
