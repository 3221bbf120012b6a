#include "model/scenario.h"

#include <cmath>

#include "model/channel/stages.h"

namespace platoon {

std::int64_t Scenario::steps() const { return std::llround(T_s / h_s); }

std::int64_t Scenario::beacon_steps() const {
  const std::int64_t b = comms.beacon_s > 0 ? std::llround(comms.beacon_s / h_s) : 1;
  return b < 1 ? 1 : b;
}

std::int64_t Scenario::latency_steps() const { return std::llround(comms.latency_s / h_s); }

std::int64_t Scenario::max_age_steps() const {
  const double steps = std::floor(comms.max_age_s / h_s + 1e-9);
  if (!(steps > 0)) return 0;
  return steps < 0x1p62 ? static_cast<std::int64_t>(steps) : std::int64_t{1} << 62;  // "for ever"
}

bool Scenario::ideal_information() const {
  if (coordination == Coordination::none) return true;  // nobody listens to anything
  return ChannelStages::make(*this).identity();
}

double CommsSpec::mean_loss() const {
  switch (loss) {
    case LossModel::none: return 0;
    case LossModel::bernoulli: return loss_p;
    case LossModel::gilbert_elliott:
      return p_gb + p_bg > 0 ? (p_gb * e_bad + p_bg * e_good) / (p_gb + p_bg) : e_good;
  }
  return 0;
}

bool VehicleSpec::mixed() const {
  switch (connected) {
    case Connectivity::all: return false;
    case Connectivity::list: return true;  // validation checks the list against N
    case Connectivity::penetration: return penetration < 1;
  }
  return false;
}

const char* loss_model_name(LossModel m) {
  switch (m) {
    case LossModel::none: return "none";
    case LossModel::bernoulli: return "bernoulli";
    case LossModel::gilbert_elliott: return "gilbert_elliott";
  }
  return "?";
}
const char* on_loss_name(OnLoss o) { return o == OnLoss::hold ? "hold" : "degrade"; }
const char* connectivity_name(Connectivity c) {
  switch (c) {
    case Connectivity::all: return "all";
    case Connectivity::list: return "list";
    case Connectivity::penetration: return "penetration";
  }
  return "?";
}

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
