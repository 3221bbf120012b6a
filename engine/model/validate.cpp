#include "model/validate.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "core/pmf.h"
#include "model/channel/stages.h"
#include "model/dynamics/stages.h"
#include "model/enumeration.h"
#include "model/proposal.h"

namespace platoon {

namespace {

[[noreturn]] void fail(const std::string& where, const std::string& field, const std::string& value,
                       const std::string& allowed) {
  throw FieldError(field, where, fmt::format("{} = {} is not allowed: {}", field, value, allowed));
}

void finite(const std::string& where, const std::string& field, double x) {
  if (!std::isfinite(x))
    fail(where, field, fmt::format("{}", x), fmt::format("{} must be a finite number", field));
}

void positive(const std::string& where, const std::string& field, double x, const char* unit) {
  finite(where, field, x);
  if (!(x > 0))
    fail(where, field, fmt::format("{}", x), fmt::format("{} must be > 0 ({})", field, unit));
}

void non_negative(const std::string& where, const std::string& field, double x, const char* unit) {
  finite(where, field, x);
  if (!(x >= 0))
    fail(where, field, fmt::format("{}", x), fmt::format("{} must be >= 0 ({})", field, unit));
}

//! A pmf's fields under `name` ("pmf", or "trucks.pmf").
void validate_pmf(const PmfSpec& p, const std::string& where, const std::string& name = "pmf") {
  using Shape = PmfSpec::Shape;
  if (p.shape == Shape::table) {
    if (p.values_mps2.empty())
      fail(where, name + ".values", "[]", name + ".values must list at least one value");
    if (p.values_mps2.size() > static_cast<std::size_t>(kMaxPmfValues))
      fail(where, name + ".values", fmt::format("a list of {}", p.values_mps2.size()),
           fmt::format("{}.values may list at most {} values", name, kMaxPmfValues));
    if (p.values_mps2.size() != p.probabilities.size())
      fail(where, name + ".probabilities", fmt::format("a list of {}", p.probabilities.size()),
           fmt::format("{0}.values and {0}.probabilities must have the same length ({1} values)",
                       name, p.values_mps2.size()));
    for (std::size_t j = 0; j < p.values_mps2.size(); ++j)
      positive(where, fmt::format("{}.values[{}]", name, j), p.values_mps2[j], "m/s^2");
    double total = 0;
    for (std::size_t j = 0; j < p.probabilities.size(); ++j) {
      non_negative(where, fmt::format("{}.probabilities[{}]", name, j), p.probabilities[j],
                   "a probability");
      total += p.probabilities[j];
    }
    if (std::abs(total - 1.0) > 1e-9)
      fail(where, name + ".probabilities", fmt::format("a list summing to {:.12g}", total),
           name + ".probabilities must sum to 1 within 1e-9");
  } else {
    if (p.count < 1 || p.count > kMaxPmfValues)
      fail(where, name + ".count", fmt::format("{}", p.count),
           fmt::format("{}.count must be in 1..{}", name, kMaxPmfValues));
    positive(where, name + ".lower", p.lower_mps2, "m/s^2");
    positive(where, name + ".upper", p.upper_mps2, "m/s^2");
    if (p.upper_mps2 < p.lower_mps2)
      fail(where, name + ".upper", fmt::format("{}", p.upper_mps2),
           fmt::format("{0}.upper must be >= {0}.lower ({1})", name, p.lower_mps2));
    if (p.count == 1 && p.upper_mps2 != p.lower_mps2)
      fail(where, name + ".count", "1",
           name + ".count = 1 needs " + name + ".lower == " + name + ".upper (one value); use count >= 2");
    if (p.shape == Shape::normal) {
      finite(where, name + ".mean", p.mean_mps2);
      positive(where, name + ".sigma", p.sigma_mps2, "m/s^2");
    }
  }
  // The constructor is the last word (it is what the kernel uses): wrap whatever it still refuses.
  try {
    Pmf pmf(p);
  } catch (const std::invalid_argument& e) {
    throw FieldError(name, where, fmt::format("the pmf is not allowed: {}", e.what()));
  }
}

std::string num(double x) {
  return fmt::format("{}", x);
}

void probability(const std::string& where, const std::string& field, double x) {
  finite(where, field, x);
  if (!(x >= 0 && x <= 1))
    fail(where, field, num(x), fmt::format("{} is a probability: it must be in [0, 1]", field));
}

//! x is a whole number of steps h (within 1e-9), at most T.
void multiple_of_h(const Scenario& s, const std::string& where, const std::string& field, double x,
                   const char* zero_means) {
  non_negative(where, field, x, "s");
  if (x > s.T_s)
    fail(where, field, num(x), fmt::format("{} must be at most T = {} s", field, s.T_s));
  const double k = x / s.h_s;
  if (std::abs(k - std::round(k)) > 1e-9 * std::max(1.0, k))
    fail(where, field, num(x),
         fmt::format("{} must be a whole multiple of h = {} s ({}), got {}/h = {:.12g}", field,
                     s.h_s, zero_means, field, k));
}

//! A field the chosen mode does not use must keep its default.
void unused(const std::string& where, const std::string& field, double x, double def,
            const std::string& used_with, const std::string& mode_now) {
  if (x != def)
    fail(where, field, num(x),
         fmt::format("{} is used only with {}, and {}; remove it (its default is {})", field,
                     used_with, mode_now, def));
}

//! The mode field (a choice of the same stages) that field f belongs to.
const StageField& mode_field(const StageField& f) {
  for (const auto* fields : {&channel_fields(), &dynamics_fields()})
    for (const StageField& m : *fields)
      if (m.key == f.mode_key && m.kind == StageFieldKind::choice) return m;
  throw std::logic_error("stage field " + f.key + ": no mode field " + f.mode_key);
}

//! Every stage field's own range, then its mode (model/channel/stage_field.h): a field of another
//! mode than the current one keeps its default.
void validate_stage_fields(const Scenario& s, const std::string& where,
                           const std::vector<StageField>& fields) {
  const Scenario d;
  for (const StageField& f : fields) {
    if (f.kind != StageFieldKind::number) continue;
    if (f.present && !f.present(s)) continue;  // not part of this experiment: not read
    const double x = number_of(f, s);
    switch (f.range) {
      case StageRange::any:
        break;
      case StageRange::non_negative:
        non_negative(where, f.key, x, f.unit.c_str());
        break;
      case StageRange::probability:
        probability(where, f.key, x);
        break;
      case StageRange::multiple_of_h:
        multiple_of_h(s, where, f.key, x, f.zero_means.c_str());
        break;
      case StageRange::std_dev:
        non_negative(where, f.key, x, f.unit.c_str());
        if (x > kMaxNoiseSigma)
          fail(where, f.key, num(x),
               fmt::format("{} is a standard deviation: it must be at most {:g} {}", f.key,
                           kMaxNoiseSigma, f.unit));
        break;
    }
  }
  for (const StageField& f : fields) {
    if (f.mode_key.empty()) continue;
    const StageField& m = mode_field(f);
    const std::string& now = choice_name(m, s);
    if (now == f.mode_value) continue;
    const std::string used_with = f.mode_key + " = " + f.mode_value;
    const std::string mode_now = f.mode_key + " is " + now;
    if (f.kind == StageFieldKind::number) {
      unused(where, f.key, number_of(f, s), number_of(f, d), used_with, mode_now);
    } else if (f.kind == StageFieldKind::integer_list) {
      const auto& list = f.list(const_cast<Scenario&>(s));
      if (!list.empty())
        fail(where, f.key, fmt::format("a list of {}", list.size()),
             fmt::format("{} is used only with {}, and {}; remove it", f.key, used_with, mode_now));
    }
  }
}

//! A list of positions 1..N, each at most once (the connected followers, the trucks).
void validate_positions(const std::vector<int>& list, int followers, const std::string& where,
                        const std::string& field, const char* what) {
  for (std::size_t j = 0; j < list.size(); ++j)
    if (list[j] < 1 || list[j] > followers)
      fail(where, fmt::format("{}[{}]", field, j), std::to_string(list[j]),
           fmt::format("{} positions must be in 1..followers (1..{})", what, followers));
  std::vector<int> seen = list;
  std::sort(seen.begin(), seen.end());
  for (std::size_t j = 1; j < seen.size(); ++j)
    if (seen[j] == seen[j - 1])
      fail(where, field, std::to_string(seen[j]),
           fmt::format("{} lists a position more than once: each at most once", field));
}

//! The rules of the channel that link fields beyond their modes.
void validate_channel(const Scenario& s, const std::string& where) {
  const CommsSpec& c = s.comms;
  if (c.loss == LossModel::gilbert_elliott && !(c.p_gb + c.p_bg > 0))
    fail(where, "comms.p_bg", num(c.p_bg),
         "comms.p_gb + comms.p_bg must be > 0 for gilbert_elliott (with both 0 the chain never "
         "moves and has no stationary distribution)");
  validate_positions(s.vehicles.connected_list, s.followers, where, "vehicles.connected_list",
                     "connected");
}

//! How vehicles brake (model/dynamics/stages.h) beyond each field's own range: the trucks' list,
//! pmf and lag, and what the dead time's ring may hold.
void validate_braking(const Scenario& s, const std::string& where) {
  const TruckSpec& t = s.trucks;
  if (t.present()) {
    validate_positions(t.positions, s.followers, where, "trucks.positions", "truck");
    validate_pmf(t.decel, where, "trucks.pmf");
    if (law_is_used(s)) {
      positive(where, "trucks.tau", t.tau_s, "s");
      if (s.h_s > t.tau_s / 5)
        fail(where, "h", num(s.h_s),
             fmt::format("h must be small against the trucks' lag: h <= trucks.tau/5 = {} s",
                         t.tau_s / 5));
    }
    if (s.sampling.importance() &&
        Pmf(t.decel).values().size() != Pmf(s.decel).values().size())
      fail(where, "trucks.pmf", fmt::format("{} values", Pmf(t.decel).values().size()),
           fmt::format("under importance sampling every follower's proposal is over the same "
                       "number of values: the trucks' pmf must have the cars' {}",
                       Pmf(s.decel).values().size()));
  }
  // The dead time's ring keeps (theta / h + 1) commands of every follower in every lane.
  const ActuatorStage::Params a = ActuatorStage::make(s);
  if (a.delayed()) {
    const double cells = static_cast<double>(a.slots()) * (s.followers + 1.0);
    if (cells > kMaxDeadTimeCells) {
      const bool truck = a.truck_dead_steps > a.dead_steps;
      const std::string field = truck ? "trucks.dead_time" : "brakes.dead_time";
      const double x = truck ? t.dead_time_s : s.brakes.dead_time_s;
      fail(where, field, num(x),
           fmt::format("{} / h + 1 commands of each of the {} vehicles are kept: at most {:g} in "
                       "all, so {} <= {:g} s here",
                       field, s.followers + 1, kMaxDeadTimeCells, field,
                       (std::floor(kMaxDeadTimeCells / (s.followers + 1.0)) - 1) * s.h_s));
    }
  }
}

void validate_vehicles(const Scenario& s, const std::string& where) {
  const VehicleSpec& v = s.vehicles;
  const VehicleSpec d;
  if (v.lag == LagModel::uniform) {
    positive(where, "vehicles.tau_min", v.tau_min_s, "s");
    positive(where, "vehicles.tau_max", v.tau_max_s, "s");
    if (v.tau_min_s > v.tau_max_s)
      fail(where, "vehicles.tau_min", num(v.tau_min_s),
           fmt::format("vehicles.tau_min must be <= vehicles.tau_max = {} s", v.tau_max_s));
    if (law_is_used(s) && s.h_s > v.tau_min_s / 5)  // no lag is stepped under coordination none
      fail(where, "h", num(s.h_s),
           fmt::format("h must be small against the smallest lag: h <= vehicles.tau_min/5 = {} s",
                       v.tau_min_s / 5));
  } else {
    const std::string mode = "vehicles.tau is fixed (every follower has the lag tau)";
    unused(where, "vehicles.tau_min", v.tau_min_s, d.tau_min_s, "vehicles.tau = uniform", mode);
    unused(where, "vehicles.tau_max", v.tau_max_s, d.tau_max_s, "vehicles.tau = uniform", mode);
  }
}

//! Exact enumeration (model/enumeration.h): the D_l must be the only random inputs, and their
//! combinations at most kMaxEnumeratedPlatoons.
void validate_enumeration(const Scenario& s, const std::string& where) {
  const std::string why =
      "is random here, and sampling.method exact enumerates only the "
      "followers' decelerations D_l (their other draws would be sampled)";
  if (!LossStage::make(s).identity())
    fail(where, "comms.loss", loss_model_name(s.comms.loss), "message loss " + why);
  if (s.sensors.gap_noise_m > 0)
    fail(where, "sensors.gap_noise", num(s.sensors.gap_noise_m), "the radar's gap noise " + why);
  if (s.sensors.rel_speed_noise_mps > 0)
    fail(where, "sensors.rel_speed_noise", num(s.sensors.rel_speed_noise_mps),
         "the radar's relative-speed noise " + why);
  if (s.vehicles.connected == Connectivity::penetration && s.vehicles.penetration > 0 &&
      s.vehicles.penetration < 1)
    fail(where, "vehicles.penetration", num(s.vehicles.penetration),
         "which followers are connected " + why);
  if (s.vehicles.lag == LagModel::uniform && s.vehicles.tau_max_s > s.vehicles.tau_min_s)
    fail(where, "vehicles.tau", "uniform", "each follower's lag " + why);
  if (s.trucks.members == TruckMembers::share && s.trucks.share > 0 && s.trucks.share < 1)
    fail(where, "trucks.share", num(s.trucks.share), "which followers are trucks " + why);
  const std::size_t J = Pmf(s.decel).values().size();
  const std::int64_t count = enumeration_count(static_cast<int>(J), s.followers);
  if (count > kMaxEnumeratedPlatoons) {
    const double exact = std::pow(static_cast<double>(J), s.followers);
    fail(where, "sampling.method", "exact",
         fmt::format("exact enumeration would run {} = {}^{} platoons (the pmf's {} values over {} "
                     "followers), more than {}: sample them (crude or importance) instead",
                     fmt::format("{:.4g}", exact), J, s.followers, J, s.followers,
                     kMaxEnumeratedPlatoons));
  }
}

//! The largest weight the proposal can give must keep its square inside the weighted sums'
//! range (model/proposal.h, kMaxLog2Weight): else a run would stop on an overflow, or sums of
//! squares would not be exact.
void validate_weight_bound(const Scenario& s, const std::string& where) {
  const SamplingSpec& p = s.sampling;
  const Pmf pmf(s.decel);
  const double bound = p.proposal == ProposalKind::cross_entropy
                           ? Proposal::tuned_max_log2_weight(pmf, p.alpha, s.followers)
                           : Proposal::from_spec(pmf, p, s.followers).max_log2_weight();
  if (!(bound <= kMaxLog2Weight)) {
    const std::string field = p.proposal == ProposalKind::tilt    ? "sampling.tilt"
                              : p.proposal == ProposalKind::table ? "sampling.table"
                                                                  : "sampling.alpha";
    const std::string value = field == "sampling.tilt"    ? num(p.tilt_per_mps2)
                              : field == "sampling.alpha" ? num(p.alpha)
                                                          : "the rows given";
    fail(where, field, value,
         fmt::format("the proposal gives weights up to 2^{:.1f} over {} followers, beyond 2^{:g} "
                     "(the weighted sums hold squares of weights below 2^101): raise "
                     "sampling.alpha (weights <= alpha^-N), soften the proposal or take fewer "
                     "followers",
                     bound, s.followers, kMaxLog2Weight));
  }
}

//! Importance sampling's proposal and the event (docs/MODEL.md, "Rare events").
void validate_sampling(const Scenario& s, const std::string& where) {
  if (s.event.at_or_behind < 1 || s.event.at_or_behind > s.followers)
    fail(where, "event.at_or_behind", std::to_string(s.event.at_or_behind),
         fmt::format("event.at_or_behind names a follower: 1..followers (1..{})", s.followers));
  const SamplingSpec& p = s.sampling;
  if (p.exact()) return validate_enumeration(s, where);
  if (!p.importance()) return;
  finite(where, "sampling.alpha", p.alpha);
  if (!(p.alpha > 0 && p.alpha <= 1))
    fail(where, "sampling.alpha", num(p.alpha),
         "sampling.alpha is the true pmf's share of the proposal: in (0, 1] (0 would leave the "
         "weights unbounded)");
  if (p.modes == ProposalModes::links && s.trucks.present())
    fail(where, "sampling.modes", "links",
         "a mixture proposal's weights are over one pmf, and with trucks each follower's class has "
         "its own: use sampling.modes single (each follower is tilted over its own class's pmf)");
  finite(where, "sampling.tilt", p.tilt_per_mps2);
  finite(where, "sampling.rho", p.rho);
  if (!(p.rho > 0 && p.rho <= 0.5))
    fail(where, "sampling.rho", num(p.rho), "sampling.rho (the elite fraction) must be in (0, 0.5]");
  if (p.proposal == ProposalKind::table) {
    const std::size_t count = Pmf(s.decel).values().size();
    const std::size_t n = p.table.size();
    if (n != count && n != count * static_cast<std::size_t>(s.followers))
      fail(where, "sampling.table", fmt::format("a list of {}", n),
           fmt::format("sampling.table holds one row of weights over the pmf's {} values (every "
                       "follower) or followers x {} = {} (row l - 1 for follower l)",
                       count, count, count * static_cast<std::size_t>(s.followers)));
    for (std::size_t r = 0; r < n / count; ++r) {
      double total = 0;
      for (std::size_t j = 0; j < count; ++j) {
        const double x = p.table[r * count + j];
        const std::string field = fmt::format("sampling.table[{}]", r * count + j);
        non_negative(where, field, x, "a weight");
        total += x;
      }
      if (!(total > 0))
        fail(where, "sampling.table", fmt::format("row {} of zeros", r + 1),
             "each row of sampling.table must have a positive sum");
    }
  }
  validate_weight_bound(s, where);
}

//! Bounds on what the kernel derives from the fields, so nothing overflows or loses precision.
void validate_derived(const Experiment& e, const std::string& where) {
  const Scenario& s = e.scenario;
  double d0_max = 0, pmf_max = 0;
  for (double x : e.D0_mps2) d0_max = std::max(d0_max, x);
  const Pmf pmf(s.decel);
  for (double x : pmf.values()) pmf_max = std::max(pmf_max, x);
  std::string dmax_field = pmf_max > d0_max ? "pmf" : "D0";
  double dmax = std::max(d0_max, pmf_max);
  // The trucks' brakes and the leader's stage are decelerations too.
  if (s.trucks.present()) {
    const Pmf trucks(s.trucks.decel);
    for (double x : trucks.values())
      if (x > dmax) dmax = x, dmax_field = "trucks.pmf";
  }
  if (s.leader.stage_time_s > 0 && s.leader.stage_decel_mps2 > dmax)
    dmax = s.leader.stage_decel_mps2, dmax_field = "leader.stage_decel";
  const double vb = s.v0_mps + dmax * s.T_s;  // |v| <= vb: every |a| <= Dmax
  if (!(2 * vb <= kMaxSpeedBound_mps)) {
    // Name the field furthest beyond the paper's values (v0 = 25 m/s, Dmax = 9.75 m/s^2, T = 50 s).
    const bool from_v0 = s.v0_mps >= dmax * s.T_s;
    const bool from_T = !from_v0 && s.T_s / 50 >= dmax / 9.75;
    const std::string field = from_v0 ? "v0" : from_T ? "T" : dmax_field;
    fail(where, field,
         from_v0  ? num(s.v0_mps)
         : from_T ? num(s.T_s)
                  : fmt::format("a largest deceleration of {} m/s^2", dmax),
         fmt::format("speeds are bounded by v0 + Dmax T (Dmax = max(D0, pmf values) = {} m/s^2, "
                     "v0 = {} m/s, T = {} s), and relative speeds by 2 (v0 + Dmax T) = {:g} m/s, "
                     "which must be at most {:g} m/s so that severities sum exactly; lower v0, "
                     "T, D0 or the pmf's values",
                     dmax, s.v0_mps, s.T_s, 2 * vb, kMaxSpeedBound_mps));
  }
  const double n = s.followers;
  const double spacing = s.d_m + s.hw_s * s.v0_mps, travel = vb * s.T_s;
  const double extent = n * spacing + travel;
  if (!(extent <= kMaxPosition_m)) {
    const std::string field =
        travel >= n * spacing ? "T" : (s.d_m >= s.hw_s * s.v0_mps ? "d" : "hw");
    const double value = field == "T" ? s.T_s : field == "d" ? s.d_m : s.hw_s;
    fail(where, field, num(value),
         fmt::format("positions span up to N (d + hw v0) + (v0 + Dmax T) T = {:g} m (N = {}, d = "
                     "{} m, hw = {} s, v0 = {} m/s, Dmax = {} m/s^2, T = {} s), which must be at "
                     "most {:g} m; lower followers, d, hw, v0 or T",
                     extent, s.followers, s.d_m, s.hw_s, s.v0_mps, dmax, s.T_s, kMaxPosition_m));
  }
  if (s.coordination == Coordination::cacc) {
    // |u| <= r (|ka| Dmax + |kv| (2 vb + noise) + |kp| (spacing errors + noise)), noise at 10
    // sigma.
    const double r = s.r;
    const double ta = r * std::abs(s.ka) * dmax;
    const double tv = r * std::abs(s.kv) * (2 * vb + 10 * s.sensors.rel_speed_noise_mps);
    const double tp =
        r * std::abs(s.kp) * (2 * extent + r * (s.d_m + s.hw_s * vb) + 10 * s.sensors.gap_noise_m);
    if (!(ta + tv + tp <= kMaxCommandBound_mps2)) {
      const std::string field = ta >= tv && ta >= tp ? "ka" : tv >= tp ? "kv" : "kp";
      const double value = field == "ka" ? s.ka : field == "kv" ? s.kv : s.kp;
      fail(where, field, num(value),
           fmt::format("the commands the gains produce are bounded by {:g} m/s^2, more than "
                       "{:g}: they would overflow; lower |ka|, |kv|, |kp|",
                       ta + tv + tp, kMaxCommandBound_mps2));
    }
  }
}

}  // namespace

bool tau_is_used(const Scenario& s) {
  return s.options.leader_lag ||
         (s.coordination == Coordination::cacc && s.vehicles.lag == LagModel::fixed);
}

bool law_is_used(const Scenario& s) {
  return s.coordination == Coordination::cacc;
}

void validate(const Experiment& e, const std::string& where) {
  const Scenario& s = e.scenario;
  if (s.followers < 1 || s.followers > kMaxFollowers)
    fail(where, "followers", fmt::format("{}", s.followers),
         fmt::format("followers (N) must be in 1..{}", kMaxFollowers));
  if (s.coordination == Coordination::cacc) {
    if (s.r < 1 || s.r > s.followers)
      fail(where, "r", fmt::format("{}", s.r),
           fmt::format("r must be in 1..followers (1..{}) when coordination is cacc", s.followers));
  } else if (s.r < 0 || s.r > s.followers) {
    fail(where, "r", fmt::format("{}", s.r),
         fmt::format("r must be in 0..followers (0..{}); it is unused when coordination is none",
                     s.followers));
  }
  // An unused tau is accepted whatever it is and no rule reads it (issue 21: with uniform lags
  // --tau 0.3 was ignored while --tau 0.04 was refused by the h <= tau/5 rule).
  const bool tau_used = tau_is_used(s);
  if (tau_used) positive(where, "tau", s.tau_s, "s");
  positive(where, "tau0", s.tau0_s, "s");
  finite(where, "ka", s.ka);
  finite(where, "kv", s.kv);
  finite(where, "kp", s.kp);
  non_negative(where, "hw", s.hw_s, "s");
  non_negative(where, "d", s.d_m, "m");
  non_negative(where, "v0", s.v0_mps, "m/s");
  positive(where, "T", s.T_s, "s");
  positive(where, "h", s.h_s, "s");
  if (tau_used && s.h_s > s.tau_s / 5)
    fail(where, "h", fmt::format("{}", s.h_s),
         fmt::format(
             "h must be small against tau: h <= tau/5 = {} s (tau/20 = {} s or less is advised)",
             s.tau_s / 5, s.tau_s / 20));
  const double K = s.T_s / s.h_s;
  if (!(K <= kMaxSteps))
    fail(where, "T", fmt::format("{}", s.T_s),
         fmt::format("T/h must be at most {:g} steps, got {:g} (T = {} s, h = {} s)", kMaxSteps, K,
                     s.T_s, s.h_s));
  if (std::abs(K - std::round(K)) > 1e-9 * std::max(1.0, K))
    fail(
        where, "T", fmt::format("{}", s.T_s),
        fmt::format("T/h must be a whole number of steps within 1e-9, got T/h = {:.12g} (h = {} s)",
                    K, s.h_s));
  if (std::llround(K) < 1)
    fail(where, "T", fmt::format("{}", s.T_s), "T/h must be at least 1 step");

  if (e.D0_mps2.empty())
    fail(where, "D0", "[]", "D0 must list at least one leader deceleration (m/s^2, > 0)");
  for (std::size_t j = 0; j < e.D0_mps2.size(); ++j) {
    const std::string field = e.D0_mps2.size() == 1 ? "D0" : fmt::format("D0[{}]", j);
    positive(where, field, e.D0_mps2[j], "m/s^2");
  }
  validate_pmf(s.decel, where);
  if (e.samples < 1 || e.samples > kMaxSamples)
    fail(where, "samples", fmt::format("{}", e.samples),
         fmt::format("samples (n) must be in 1..2^40 ({})", kMaxSamples));
  validate_stage_fields(s, where, channel_fields());
  validate_stage_fields(s, where, dynamics_fields());
  validate_channel(s, where);
  validate_braking(s, where);
  validate_vehicles(s, where);
  validate_sampling(s, where);
  // precision single runs every mode: the kernel's one step body in float, on every feed
  // (kernel/step_body.inc, in gap form).
  validate_derived(e, where);
}

std::vector<std::string> warnings(const Experiment& e) {
  std::vector<std::string> w;
  const Scenario& s = e.scenario;
  if (tau_is_used(s) && s.h_s > s.tau_s / 20)
    w.push_back(fmt::format(
        "h = {} s is close to tau = {} s (more than tau/20 = {} s): the lag dynamics are "
        "stepped coarsely",
        s.h_s, s.tau_s, s.tau_s / 20));
  if (s.vehicles.lag == LagModel::uniform && s.vehicles.tau_max_s > s.tau0_s)
    w.push_back(fmt::format(
        "vehicles.tau_max = {} s exceeds tau0 = {} s: the string-stability region, computed for "
        "lags up to tau0, does not cover the largest lags",
        s.vehicles.tau_max_s, s.tau0_s));
  if (s.coordination == Coordination::none &&
      !(s.comms == CommsSpec{} && s.sensors == SensorSpec{} &&
        s.vehicles.connected == Connectivity::all))
    w.push_back(
        "coordination = none: followers brake on their own, so comms, sensors and connectivity "
        "have no effect");
  if (tau_is_used(s) && s.tau_s > s.tau0_s)
    w.push_back(fmt::format(
        "tau = {} s exceeds tau0 = {} s: the string-stability region, computed for lags up "
        "to tau0, does not cover this lag",
        s.tau_s, s.tau0_s));
  // Slowest possible stop: the smallest deceleration any vehicle can have.
  double slowest = e.D0_mps2.empty() ? 0 : *std::min_element(e.D0_mps2.begin(), e.D0_mps2.end());
  try {
    Pmf pmf(s.decel);
    for (double v : pmf.values()) slowest = std::min(slowest, v);
  } catch (const std::invalid_argument&) {
  }
  if (slowest > 0 && s.v0_mps > 0) {
    const double stop_s = s.v0_mps / slowest;
    const double margin_s = 10.0;
    if (s.T_s < stop_s + margin_s)
      w.push_back(fmt::format(
          "horizon T = {} s may be too short for the platoon to stop: braking from v0 = {} m/s "
          "at {} m/s^2 takes {:.3g} s; T >= {:.3g} s (that plus {} s) is advised",
          s.T_s, s.v0_mps, slowest, stop_s, stop_s + margin_s, margin_s));
  }
  if (s.v0_mps == 0) w.push_back("v0 = 0: the platoon is at rest and nothing can collide");
  std::vector<double> sorted = e.D0_mps2;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t j = 1; j < sorted.size(); ++j)
    if (sorted[j] == sorted[j - 1]) {
      w.push_back(fmt::format("D0 lists {} more than once: the same numbers are computed twice",
                              sorted[j]));
      break;
    }
  if (e.samples < 100)
    w.push_back(fmt::format("samples = {} is small: the estimates' standard errors will be large",
                            e.samples));
  if (s.T_s / s.h_s > 1e7)
    w.push_back(fmt::format("T/h = {:.3g} steps per sample: this run will be slow", s.T_s / s.h_s));
  return w;
}

}  // namespace platoon
