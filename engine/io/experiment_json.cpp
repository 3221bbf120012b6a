#include "io/experiment_json.h"

#include "io/json_fields.h"
#include "io/json_text.h"
#include "io/pmf_json.h"

namespace platoon {

namespace {

const std::vector<std::string> kTopKeys = {
    "followers", "coordination", "r", "tau", "tau0", "ka",      "kv",   "kp",  "hw",
    "d",         "v0",           "T", "h",   "D0",   "samples", "seed", "pmf", "options"};
const std::vector<std::string> kOptionKeys = {"integrator", "followers_stop_at_rest", "leader_lag"};

}  // namespace

Experiment experiment_from_json(const nlohmann::json& j, const std::string& where) {
  JsonObjectReader in(j, where, "");
  in.reject_unknown(kTopKeys);
  Experiment e;
  Scenario& s = e.scenario;
  in.read("followers", s.followers);
  const int c = in.read_choice("coordination", {"none", "cacc"});
  if (c >= 0) s.coordination = c == 0 ? Coordination::none : Coordination::cacc;
  in.read("r", s.r);
  in.read("tau", s.tau_s);
  in.read("tau0", s.tau0_s);
  in.read("ka", s.ka);
  in.read("kv", s.kv);
  in.read("kp", s.kp);
  in.read("hw", s.hw_s);
  in.read("d", s.d_m);
  in.read("v0", s.v0_mps);
  in.read("T", s.T_s);
  in.read("h", s.h_s);
  in.read("D0", e.D0_mps2, /*allow_scalar=*/true);
  in.read("samples", e.samples);
  in.read("seed", e.seed);
  if (in.has("pmf")) s.decel = pmf_from_json(in.at("pmf"), where, "pmf", s.decel);
  if (in.has("options")) {
    JsonObjectReader opt(in.at("options"), where, "options");
    opt.reject_unknown(kOptionKeys);
    const int i = opt.read_choice("integrator", {"paper", "exact"});
    if (i >= 0) s.options.integrator = i == 0 ? Integrator::paper : Integrator::exact;
    opt.read("followers_stop_at_rest", s.options.followers_stop_at_rest);
    opt.read("leader_lag", s.options.leader_lag);
  }
  return e;
}

nlohmann::json experiment_to_json(const Experiment& e) {
  const Scenario& s = e.scenario;
  nlohmann::json j;  // std::map keys: the order is fixed (sorted) whatever the insertion order
  j["followers"] = s.followers;
  j["coordination"] = coordination_name(s.coordination);
  j["r"] = s.r;
  j["tau"] = s.tau_s;
  j["tau0"] = s.tau0_s;
  j["ka"] = s.ka;
  j["kv"] = s.kv;
  j["kp"] = s.kp;
  j["hw"] = s.hw_s;
  j["d"] = s.d_m;
  j["v0"] = s.v0_mps;
  j["T"] = s.T_s;
  j["h"] = s.h_s;
  j["D0"] = e.D0_mps2;
  j["samples"] = e.samples;
  j["seed"] = e.seed;
  j["pmf"] = pmf_to_json(s.decel);
  j["options"] = {{"integrator", integrator_name(s.options.integrator)},
                  {"followers_stop_at_rest", s.options.followers_stop_at_rest},
                  {"leader_lag", s.options.leader_lag}};
  return j;
}

std::string canonical_experiment_text(const Experiment& e) {
  return experiment_to_json(e).dump();
}

namespace {

//! The members of `j` that differ from `defaults` (recursing into objects both have).
nlohmann::json without_defaults(const nlohmann::json& j, const nlohmann::json& defaults) {
  nlohmann::json out = nlohmann::json::object();
  for (auto it = j.begin(); it != j.end(); ++it) {
    const auto d = defaults.find(it.key());
    if (d == defaults.end()) {
      out[it.key()] = *it;
    } else if (it->is_object() && d->is_object()) {
      nlohmann::json sub = without_defaults(*it, *d);
      if (!sub.empty()) out[it.key()] = std::move(sub);
    } else if (*it != *d) {
      out[it.key()] = *it;
    }
  }
  return out;
}

}  // namespace

nlohmann::json experiment_identity_json(const Experiment& e) {
  static const nlohmann::json defaults = experiment_to_json(Experiment{});
  return without_defaults(experiment_to_json(e), defaults);
}

nlohmann::json unit_identity_json(const Experiment& e) {
  nlohmann::json j = experiment_identity_json(e);
  j.erase("samples");
  j.erase("D0");
  return j;
}

Experiment parse_experiment_text(const std::string& text, const std::string& where) {
  const nlohmann::json j = parse_json_text(text, where);
  try {
    return experiment_from_json(j, where);
  } catch (const FieldError& err) {
    throw with_line(err, text);
  }
}

}  // namespace platoon
