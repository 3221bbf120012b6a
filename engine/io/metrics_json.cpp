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
  return {{"samples", m.samples},
          {"colliding_samples", m.colliding_samples},
          {"p_collision", estimate_to_json(m.p_collision)},
          {"expected_collisions", estimate_to_json(m.expected_collisions)},
          {"severity", estimate_to_json(m.severity)},
          {"severity_given_collision", estimate_to_json(m.severity_given_collision)},
          {"hoeffding_epsilon", number(m.hoeffding_epsilon)}};
}

}  // namespace platoon
