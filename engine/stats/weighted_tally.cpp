#include "stats/weighted_tally.h"

#include <algorithm>
#include <stdexcept>

namespace platoon {

WeightedTally WeightedTally::kept(int followers, int event_from) {
  WeightedTally t;
  t.on = true;
  t.event_from = event_from;
  t.link.assign(static_cast<std::size_t>(followers), WideSum{});
  t.link_sq.assign(static_cast<std::size_t>(followers), WideSum{});
  return t;
}

void WeightedTally::add_sample(double w, bool in_event, int sample_collisions,
                               double sample_severity) {
  weight.add(w);
  weight_sq.add(w * w);
  max_weight = std::max(max_weight, w);
  if (in_event) {
    ++event_samples;
    event.add(w);
    event_sq.add(w * w);
    max_event_weight = std::max(max_event_weight, w);
  }
  if (sample_collisions > 0) {
    const double wc = w * sample_collisions, ws = w * sample_severity;
    collisions.add(wc);
    collisions_sq.add(wc * wc);
    severity.add(ws);
    severity_sq.add(ws * ws);
  }
}

void WeightedTally::merge(const WeightedTally& o) {
  if (!o.on) return;
  if (!on) {
    *this = o;
    return;
  }
  if (link.size() != o.link.size() || event_from != o.event_from)
    throw std::invalid_argument("WeightedTally::merge: tallies of platoons of different sizes");
  if (exact != o.exact)
    throw std::invalid_argument("WeightedTally::merge: an enumeration with sampled platoons");
  event_samples += o.event_samples;
  for (auto [a, b] : {std::pair{&weight, &o.weight},
                      {&weight_sq, &o.weight_sq},
                      {&event, &o.event},
                      {&event_sq, &o.event_sq},
                      {&collisions, &o.collisions},
                      {&collisions_sq, &o.collisions_sq},
                      {&severity, &o.severity},
                      {&severity_sq, &o.severity_sq}})
    a->merge(*b);
  for (std::size_t l = 0; l < link.size(); ++l) {
    link[l].merge(o.link[l]);
    link_sq[l].merge(o.link_sq[l]);
  }
  max_event_weight = std::max(max_event_weight, o.max_event_weight);
  max_weight = std::max(max_weight, o.max_weight);
  if (proposal.empty()) proposal = o.proposal;
  pilot_samples = std::max(pilot_samples, o.pilot_samples);
}

}  // namespace platoon
