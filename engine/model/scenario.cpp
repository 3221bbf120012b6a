#include "model/scenario.h"

#include <cmath>

namespace platoon {

std::int64_t Scenario::steps() const { return std::llround(T_s / h_s); }

std::vector<double> paper_D0_values() {
  std::vector<double> v;
  for (int j = 0; j < 11; ++j) v.push_back(4.75 + 0.5 * j);
  return v;
}

const char* coordination_name(Coordination c) { return c == Coordination::none ? "none" : "cacc"; }
const char* integrator_name(Integrator i) { return i == Integrator::paper ? "paper" : "exact"; }

std::string semantics_name(const ModelOptions& o) {
  std::string s = integrator_name(o.integrator);
  if (o.followers_stop_at_rest) s += "+followers_stop_at_rest";
  if (o.leader_lag) s += "+leader_lag";
  return s;
}

}  // namespace platoon
