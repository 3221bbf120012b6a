#include "io/metrics_json.h"

#include <cmath>

namespace platoon {

namespace {

//! JSON has no NaN or infinity: write null for them rather than produce an unreadable file.
nlohmann::json number(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

}  // namespace

nlohmann::json estimate_to_json(const Estimate& e) {
  return {
      {"mean", number(e.mean)}, {"se", number(e.se)}, {"lo", number(e.lo)}, {"hi", number(e.hi)}};
}

nlohmann::json metrics_to_json(const Metrics& m) {
  nlohmann::json j = {{"samples", m.samples},
          {"colliding_samples", m.colliding_samples},
          {"p_collision", estimate_to_json(m.p_collision)},
          {"expected_collisions", estimate_to_json(m.expected_collisions)},
          {"severity", estimate_to_json(m.severity)},
          {"severity_given_collision", estimate_to_json(m.severity_given_collision)},
          {"hoeffding_epsilon", number(m.hoeffding_epsilon)}};
  if (m.importance.on) {  // written only under importance sampling: crude files keep their bits
    const WeightDiagnostics& d = m.importance;
    nlohmann::json links = nlohmann::json::array();
    for (const Estimate& e : m.link_p) links.push_back(estimate_to_json(e));
    const std::size_t n = m.link_p.size();
    nlohmann::json rows = nlohmann::json::array();
    for (std::size_t l = 0; n > 0 && l < n; ++l) {
      const std::size_t c = d.proposal.size() / n;
      rows.push_back(std::vector<double>(d.proposal.begin() + static_cast<std::ptrdiff_t>(l * c),
                                         d.proposal.begin() + static_cast<std::ptrdiff_t>((l + 1) * c)));
    }
    j["interval"] = interval_kind_name(m);  // weighted-normal, or exact for an enumeration
    j["importance"] = {{"effective_samples", number(d.effective_samples)},
                       {"max_weight_share", number(d.max_weight_share)},
                       {"relative_error", number(d.relative_error)},
                       {"event_samples", d.event_samples},
                       {"pilot_samples", d.pilot_samples},
                       {"link_p", links},
                       {"proposal", rows}};
  }
  return j;
}

}  // namespace platoon
