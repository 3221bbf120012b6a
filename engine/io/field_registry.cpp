#include "io/field_registry.h"

#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <type_traits>

#include "io/csv_table.h"
#include "io/json_fields.h"
#include "model/channel/stages.h"
#include "model/dynamics/stages.h"
#include "model/validate.h"

namespace platoon {

namespace {

using nlohmann::json;
constexpr std::uint64_t kMaxU64 = std::numeric_limits<std::uint64_t>::max();

//! Read access through a mutable accessor: the accessors only return references, they never
//! change the experiment.
template <class Acc>
decltype(auto) read(const Acc& acc, const Experiment& e) {
  return acc(const_cast<Experiment&>(e));
}

template <class Acc>
FieldSpec number(std::string key, std::string flag, std::string column, std::string unit,
                 std::string help, Acc acc) {
  FieldSpec f;
  f.key = std::move(key), f.flag = std::move(flag), f.column = std::move(column);
  f.kind = FieldKind::number, f.unit = std::move(unit), f.help = std::move(help);
  f.get = [acc](const Experiment& e) { return json(read(acc, e)); };
  f.set = [acc](Experiment& e, const json& v) { acc(e) = v.get<double>(); };
  return f;
}

template <class Acc>
FieldSpec integer(std::string key, std::string flag, std::string column, std::string help,
                  std::int64_t lo, std::uint64_t hi, Acc acc) {
  FieldSpec f;
  f.key = std::move(key), f.flag = std::move(flag), f.column = std::move(column);
  using T = std::remove_reference_t<decltype(acc(std::declval<Experiment&>()))>;
  f.kind = std::is_unsigned_v<T> ? FieldKind::unsigned_integer : FieldKind::integer;
  f.help = std::move(help), f.min_integer = lo, f.max_integer = hi;
  f.get = [acc](const Experiment& e) { return json(read(acc, e)); };
  f.set = [acc](Experiment& e, const json& v) { acc(e) = v.get<T>(); };
  return f;
}

template <class Acc>
FieldSpec boolean(std::string key, std::string flag, std::string column, std::string help,
                  Acc acc) {
  FieldSpec f;
  f.key = std::move(key), f.flag = std::move(flag), f.column = std::move(column);
  f.kind = FieldKind::boolean, f.help = std::move(help);
  f.get = [acc](const Experiment& e) { return json(read(acc, e)); };
  f.set = [acc](Experiment& e, const json& v) { acc(e) = v.get<bool>(); };
  return f;
}

//! An enum field whose values are 0..n-1 in the order of `names`.
template <class Acc>
FieldSpec choice(std::string key, std::string flag, std::string column, std::string help,
                 std::vector<std::string> names, Acc acc) {
  FieldSpec f;
  f.key = std::move(key), f.flag = std::move(flag), f.column = std::move(column);
  f.kind = FieldKind::choice, f.help = std::move(help), f.choices = names;
  using E = std::remove_reference_t<decltype(acc(std::declval<Experiment&>()))>;
  f.get = [acc, names](const Experiment& e) {
    return json(names.at(static_cast<std::size_t>(read(acc, e))));
  };
  f.set = [acc, names](Experiment& e, const json& v) {
    const auto it = std::find(names.begin(), names.end(), v.get<std::string>());
    acc(e) = static_cast<E>(it - names.begin());
  };
  return f;
}

template <class Acc>
FieldSpec number_list(std::string key, std::string flag, std::string column, std::string unit,
                      std::string help, Acc acc) {
  FieldSpec f;
  f.key = std::move(key), f.flag = std::move(flag), f.column = std::move(column);
  f.kind = FieldKind::number_list, f.unit = std::move(unit), f.help = std::move(help);
  f.get = [acc](const Experiment& e) { return json(read(acc, e)); };
  f.set = [acc](Experiment& e, const json& v) { acc(e) = v.get<std::vector<double>>(); };
  return f;
}

//! A CSV column computed from the experiment, not an input.
FieldSpec derived(std::string column, FieldKind kind, std::string unit, std::string help,
                  std::function<json(const Experiment&)> get) {
  FieldSpec f;
  f.column = std::move(column), f.kind = kind, f.unit = std::move(unit), f.help = std::move(help);
  f.get = std::move(get);
  return f;
}

//! A number that is part of the experiment only when given (std::optional): written back, and
//! shown, only then. The Gilbert-Elliott seconds spelling (model/burst_spelling.h), which
//! resolve_burst_spelling turns into p_gb, p_bg before validation.
template <class Acc>
FieldSpec given_number(std::string key, std::string flag, std::string unit, std::string help,
                       Acc acc) {
  FieldSpec f;
  f.key = std::move(key), f.flag = std::move(flag);
  f.kind = FieldKind::number, f.unit = std::move(unit), f.help = std::move(help);
  f.get = [acc](const Experiment& e) {
    const auto& v = read(acc, e);
    return v ? json(*v) : json(nullptr);
  };
  f.set = [acc](Experiment& e, const json& v) { acc(e) = v.get<double>(); };
  f.present = [acc](const Experiment& e) { return read(acc, e).has_value(); };
  return f;
}

FieldSpec with_present(FieldSpec f, std::function<bool(const Experiment&)> present,
                       std::string mode) {
  f.present = std::move(present);
  f.present_mode = std::move(mode);
  return f;
}

FieldSpec with_implies(FieldSpec f, std::string key, json value) {
  f.implies.emplace_back(std::move(key), std::move(value));
  return f;
}

//! A stage's field (model/channel/stage_field.h) as a registry entry: its mode becomes `implies`,
//! its `moot` and `blank_at_default` carry over (mark_unused_fields, field_csv_cell).
FieldSpec from_stage(const StageField& sf) {
  using E = Experiment;
  FieldSpec f;
  f.key = sf.key, f.flag = sf.flag, f.column = sf.column;
  f.unit = sf.unit, f.help = sf.help;
  switch (sf.kind) {
    case StageFieldKind::number: {
      const auto acc = sf.number;
      f.kind = FieldKind::number;
      f.get = [acc](const E& e) { return json(acc(const_cast<E&>(e).scenario)); };
      f.set = [acc](E& e, const json& x) { acc(e.scenario) = x.get<double>(); };
      break;
    }
    case StageFieldKind::choice: {
      const auto get = sf.get_choice;
      const auto set = sf.set_choice;
      const std::vector<std::string> names = sf.choices;
      f.kind = FieldKind::choice, f.choices = names;
      f.get = [get, names](const E& e) {
        return json(names.at(static_cast<std::size_t>(get(e.scenario))));
      };
      f.set = [set, names](E& e, const json& x) {
        const auto it = std::find(names.begin(), names.end(), x.get<std::string>());
        set(e.scenario, static_cast<int>(it - names.begin()));
      };
      break;
    }
    case StageFieldKind::integer_list: {
      const auto acc = sf.list;
      f.kind = FieldKind::integer_list;
      f.min_integer = sf.list_min, f.max_integer = static_cast<std::uint64_t>(sf.list_max);
      f.get = [acc](const E& e) { return json(acc(const_cast<E&>(e).scenario)); };
      f.set = [acc](E& e, const json& x) { acc(e.scenario) = x.get<std::vector<int>>(); };
      break;
    }
    case StageFieldKind::given_number: {
      const auto acc = sf.given;
      f = given_number(sf.key, sf.flag, sf.unit, sf.help,
                       [acc](E& e) -> std::optional<double>& { return acc(e.scenario); });
      break;
    }
    case StageFieldKind::derived: {
      const auto derive = sf.derive;
      f = derived(sf.column, FieldKind::number, sf.unit, sf.help,
                  [derive](const E& e) { return json(derive(e.scenario)); });
      break;
    }
  }
  if (!sf.mode_key.empty()) f = with_implies(std::move(f), sf.mode_key, sf.mode_value);
  if (sf.moot) f.moot = sf.moot;
  if (sf.present) {
    const auto present = sf.present;
    f = with_present(std::move(f), [present](const E& e) { return present(e.scenario); },
                     sf.present_mode);
  }
  f.blank_at_default = sf.blank_at_default;
  return f;
}

//! The names of a pmf's fields: the cars' (pmf.*, --pmf-*, pmf_*) or the trucks'.
struct PmfNames {
  const char* key;     //!< "pmf", "trucks.pmf"
  const char* flag;    //!< "pmf", "truck-pmf"
  const char* column;  //!< "pmf", "trucks_pmf"
  const char* whose;   //!< "the followers' D_i"
  const char* of;      //!< "" or "the trucks' ": before every help line but the shape's
  //! Whether the pmf is part of the experiment at all (the trucks' only with trucks); null: always.
  bool (*present)(const Experiment&);
};

//! A pmf's fields, the fields of its shape only: the cars' (the paper's, at their places in the
//! column order) and the trucks'.
template <class Acc>
void add_pmf_fields(std::vector<FieldSpec>& v, const PmfNames& n, Acc acc) {
  using E = Experiment;
  using Shape = PmfSpec::Shape;
  const auto name = [&](const char* part, const char* sep, const char* leaf) {
    return std::string(part) + sep + leaf;
  };
  const auto key = [&](const char* leaf) { return name(n.key, ".", leaf); };
  const auto flag = [&](const char* leaf) { return name(n.flag, "-", leaf); };
  const auto column = [&](const char* leaf) { return name(n.column, "_", leaf); };
  const auto help = [&](const char* text) { return std::string(n.of) + text; };
  const auto whole = n.present;
  const auto shaped = [acc, whole](bool (*is)(Shape)) {
    return [acc, whole, is](const E& e) {
      return (!whole || whole(e)) && is(read(acc, e).shape);
    };
  };
  const auto grid = shaped([](Shape x) { return x != Shape::table; });
  const auto table = shaped([](Shape x) { return x == Shape::table; });
  const auto normal = shaped([](Shape x) { return x == Shape::normal; });
  const std::string shape_key = key("shape");
  FieldSpec shape = choice(
      key("shape"), flag("shape"), column("shape"),
      std::string("distribution of ") + n.whose + ": a table, or a normal / uniform grid",
      {"table", "normal", "uniform"}, [acc](E & e) -> auto& { return acc(e).shape; });
  if (whole) shape = with_present(std::move(shape), whole, "trucks.members");
  v.push_back(std::move(shape));
  v.push_back(with_present(number(key("lower"), flag("lower"), column("lower"), "m/s^2",
                                  help("lowest value of the grid"),
                                  [acc](E & e) -> auto& { return acc(e).lower_mps2; }),
                           grid, shape_key));
  v.push_back(with_present(number(key("upper"), flag("upper"), column("upper"), "m/s^2",
                                  help("highest value of the grid"),
                                  [acc](E & e) -> auto& { return acc(e).upper_mps2; }),
                           grid, shape_key));
  v.push_back(with_present(integer(key("count"), flag("count"), column("count"),
                                   help("values on the grid"), 1, kMaxPmfValues,
                                   [acc](E & e) -> auto& { return acc(e).count; }),
                           grid, shape_key));
  v.push_back(with_present(number(key("mean"), flag("mean"), column("mean"), "m/s^2",
                                  help("normal shape's mean"),
                                  [acc](E & e) -> auto& { return acc(e).mean_mps2; }),
                           normal, shape_key));
  v.push_back(with_present(number(key("sigma"), flag("sigma"), column("sigma"), "m/s^2",
                                  help("normal shape's standard deviation"),
                                  [acc](E & e) -> auto& { return acc(e).sigma_mps2; }),
                           normal, shape_key));
  v.push_back(with_implies(
      with_present(number_list(key("values"), flag("values"), column("values"), "m/s^2",
                               help("table shape's values"),
                               [acc](E & e) -> auto& { return acc(e).values_mps2; }),
                   table, shape_key),
      shape_key, "table"));
  v.push_back(with_implies(
      with_present(number_list(key("probabilities"), flag("probabilities"),
                               column("probabilities"), "1",
                               help("table shape's probabilities (summing to 1)"),
                               [acc](E & e) -> auto& { return acc(e).probabilities; }),
                   table, shape_key),
      shape_key, "table"));
}

bool importance(const Experiment& e) {
  return e.scenario.sampling.draws_proposal();
}
bool not_crude(const Experiment& e) {
  return e.scenario.sampling.importance();
}
bool proposal_is(const Experiment& e, ProposalKind k) {
  return importance(e) && e.scenario.sampling.proposal == k;
}

//! Importance sampling and the event (docs/MODEL.md, "Rare events"). Every field but the method
//! exists only under importance, and the method and the event have no CSV column of their own at
//! their defaults (derived columns, empty there), so crude tables keep their columns and bits.
void add_sampling_fields(std::vector<FieldSpec>& v) {
  using E = Experiment;
  FieldSpec method = choice(
      "sampling.method", "sampling", "",
      "crude: plain Monte Carlo from the pmf; importance: D_l from a proposal, each sample "
      "weighted by its likelihood ratio; exact: every combination of the D_l once, weighted by "
      "its probability (D_l the only random inputs, at most 1e7 platoons)",
      {"crude", "importance", "exact"}, [](E & e) -> auto& { return e.scenario.sampling.method; });
  v.push_back(std::move(method));
  FieldSpec method_column = with_present(
      derived("sampling_method", FieldKind::choice, "", "how the samples were drawn",
              [](const E& e) { return json(sampling_method_name(e.scenario.sampling.method)); }),
      not_crude, "sampling.method");
  method_column.blank_at_default = true;  // empty under crude (a figure reads it as crude)
  v.push_back(std::move(method_column));
  const auto under_importance = [](FieldSpec f) {
    return with_implies(with_present(std::move(f), importance, "sampling.method"),
                        "sampling.method", "importance");
  };
  v.push_back(under_importance(choice(
      "sampling.proposal", "proposal", "sampling_proposal",
      "importance: where g_l comes from: cross_entropy (tuned by pilot rounds), tilt or table "
      "(given by hand)",
      {"cross_entropy", "tilt", "table"},
      [](E & e) -> auto& { return e.scenario.sampling.proposal; })));
  v.push_back(under_importance(number(
      "sampling.alpha", "alpha", "sampling_alpha", "1",
      "importance: share of the true pmf in the proposal q_l = alpha p + (1 - alpha) g_l, in "
      "(0, 1]: weights <= alpha^-N",
      [](E & e) -> auto& { return e.scenario.sampling.alpha; })));
  const auto of_proposal = [](FieldSpec f, ProposalKind k, const char* name) {
    f = with_present(std::move(f), [k](const E& e) { return proposal_is(e, k); },
                     "sampling.proposal");
    f.implies = {{"sampling.method", "importance"}, {"sampling.proposal", name}};
    return f;
  };
  v.push_back(of_proposal(
      number("sampling.tilt", "tilt", "sampling_tilt", "s^2/m",
             "tilt: g(D_j) proportional to p_j exp(-tilt (D_j - mean of p)); > 0 favours weak brakes",
             [](E & e) -> auto& { return e.scenario.sampling.tilt_per_mps2; }),
      ProposalKind::tilt, "tilt"));
  v.push_back(of_proposal(
      number_list("sampling.table", "proposal-table", "sampling_table", "1",
                  "table: g over the pmf's values, one row (every follower) or N rows, each "
                  "normalised",
                  [](E & e) -> auto& { return e.scenario.sampling.table; }),
      ProposalKind::table, "table"));
  v.push_back(of_proposal(
      integer("sampling.pilot_samples", "pilot-samples", "sampling_pilot_samples",
              "cross_entropy: platoons per pilot round", 10, 10000000,
              [](E & e) -> auto& { return e.scenario.sampling.pilot_samples; }),
      ProposalKind::cross_entropy, "cross_entropy"));
  v.push_back(of_proposal(
      integer("sampling.pilot_rounds", "pilot-rounds", "sampling_pilot_rounds",
              "cross_entropy: the most pilot rounds", 1, 50,
              [](E & e) -> auto& { return e.scenario.sampling.pilot_rounds; }),
      ProposalKind::cross_entropy, "cross_entropy"));
  v.push_back(of_proposal(
      number("sampling.rho", "rho", "sampling_rho", "1",
             "cross_entropy: the elite fraction of a pilot round, in (0, 0.5]",
             [](E & e) -> auto& { return e.scenario.sampling.rho; }),
      ProposalKind::cross_entropy, "cross_entropy"));
  FieldSpec modes = of_proposal(
      choice(
          "sampling.modes", "modes", "sampling_modes",
          "cross_entropy: single (one product-form proposal for the event) or links (a "
          "mixture of one proposal per link of the event that collides in the pilot)",
          {"single", "links"}, [](E & e) -> auto& { return e.scenario.sampling.modes; }),
      ProposalKind::cross_entropy, "cross_entropy");
  modes.blank_at_default = true;  // empty at single: tables from before keep their columns
  modes.identity_omits_default = true;  // and their jobs their ids
  v.push_back(std::move(modes));
  v.push_back(integer(
      "event.at_or_behind", "at-or-behind", "",
      "the event P counts: a collision of this follower or of one behind it (1: any collision)", 1,
      kMaxFollowers, [](E & e) -> auto& { return e.scenario.event.at_or_behind; }));
  FieldSpec event_column = with_present(
      derived("event_at_or_behind", FieldKind::integer, "1",
              "P counts collisions of this follower and those behind it",
              [](const E& e) { return json(e.scenario.event.at_or_behind); }),
      [](const E& e) { return e.scenario.event.at_or_behind != 1; }, "event.at_or_behind");
  event_column.blank_at_default = true;  // empty at 1 (a figure reads it as 1)
  v.push_back(std::move(event_column));
}

std::vector<FieldSpec> build_fields() {
  using E = Experiment;
  std::vector<FieldSpec> v;
  // The paper's parameters, in the order of the CSV columns they had before the registry.
  v.push_back(choice(
      "coordination", "coordination", "coordination",
      "none: every follower brakes at once (Table I); cacc: the CACC / CACC+ law", {"none", "cacc"},
      [](E & e) -> auto& { return e.scenario.coordination; }));
  v.push_back(integer(
      "r", "r", "r", "predecessors each follower listens to: 1 CACC, >= 2 CACC+ (<= followers)", 0,
      kMaxFollowers, [](E & e) -> auto& { return e.scenario.r; }));
  v.push_back(number(
      "d", "d", "d", "m", "standstill spacing", [](E & e) -> auto& { return e.scenario.d_m; }));
  v.push_back(integer(
      "followers", "followers", "followers", "N, followers behind the leader", 1, kMaxFollowers,
      [](E & e) -> auto& { return e.scenario.followers; }));
  v.push_back(number(
      "tau", "tau", "tau", "s", "actuator lag of every follower (vehicles.tau fixed)",
      [](E & e) -> auto& { return e.scenario.tau_s; }));
  v.push_back(number(
      "tau0", "tau0", "tau0", "s", "lag bound of the string-stability region",
      [](E & e) -> auto& { return e.scenario.tau0_s; }));
  v.push_back(number(
      "ka", "ka", "ka", "1", "gain on each predecessor's acceleration",
      [](E & e) -> auto& { return e.scenario.ka; }));
  v.push_back(number(
      "kv", "kv", "kv", "1/s", "gain on each relative velocity",
      [](E & e) -> auto& { return e.scenario.kv; }));
  v.push_back(number(
      "kp", "kp", "kp", "1/s^2", "gain on each spacing error",
      [](E & e) -> auto& { return e.scenario.kp; }));
  v.push_back(number(
      "hw", "hw", "hw", "s", "time headway", [](E & e) -> auto& { return e.scenario.hw_s; }));
  v.push_back(number(
      "v0", "v0", "v0", "m/s", "initial speed of every vehicle",
      [](E & e) -> auto& { return e.scenario.v0_mps; }));
  v.push_back(number(
      "T", "T", "T", "s", "horizon (a whole number of steps h)",
      [](E & e) -> auto& { return e.scenario.T_s; }));
  v.push_back(number(
      "h", "h", "h", "s", "time step (<= tau/5)", [](E & e) -> auto& { return e.scenario.h_s; }));
  {
    FieldSpec d0 = number_list(
        "D0", "D0", "", "m/s^2",
        "the leader's maximum decelerations: one value or a list (a CSV row "
        "each)",
        [](E & e) -> auto& { return e.D0_mps2; });
    d0.allow_scalar = true;
    v.push_back(std::move(d0));
  }
  // The followers' deceleration pmf: the fields of its shape only.
  add_pmf_fields(v, {"pmf", "pmf", "pmf", "the followers' D_i", "", nullptr},
                 [](E & e) -> PmfSpec& { return e.scenario.decel; });
  // Options beyond the paper's semantics.
  v.push_back(choice(
      "options.integrator", "integrator", "integrator",
      "paper: the paper's scheme (eq. 9); exact: the zero-order-hold solution", {"paper", "exact"},
      [](E & e) -> auto& { return e.scenario.options.integrator; }));
  v.push_back(boolean(
      "options.followers_stop_at_rest", "followers-stop-at-rest", "followers_stop_at_rest",
      "brakes never drive a follower backwards",
      [](E & e) -> auto& { return e.scenario.options.followers_stop_at_rest; }));
  v.push_back(boolean(
      "options.leader_lag", "leader-lag", "leader_lag",
      "the leader's command -D0 passes through the lag tau",
      [](E & e) -> auto& { return e.scenario.options.leader_lag; }));
  v.push_back(derived("semantics", FieldKind::choice, "", "the semantics in one word",
                      [](const E& e) { return json(semantics_name(e.scenario.options)); }));
  v.push_back(integer(
      "seed", "seed", "seed", "key of the counter-based generator", 0, kMaxU64,
      [](E & e) -> auto& { return e.seed; }));
  v.push_back(integer(
      "samples", "samples", "samples", "n, Monte Carlo samples per D0", 1,
      static_cast<std::uint64_t>(kMaxSamples), [](E & e) -> auto& { return e.samples; }));

  // What a follower knows (docs/MODEL.md, "Beyond the paper"): the fields of the channel's
  // stages (model/channel/stages.h), the radar's last, then the lags, then connectivity.
  for (const StageField& f : stage_fields<ExchangeStage, LatencyStage, LossStage, HoldStage,
                                          CompensationStage, RadarStage>())
    v.push_back(from_stage(f));
  // Per-vehicle lag and connectivity.
  v.push_back(choice(
      "vehicles.tau", "tau-model", "vehicles_tau",
      "fixed: every follower has the lag tau; uniform: tau_i ~ U[tau_min, tau_max]",
      {"fixed", "uniform"}, [](E & e) -> auto& { return e.scenario.vehicles.lag; }));
  v.push_back(with_implies(
      number(
          "vehicles.tau_min", "tau-min", "vehicles_tau_min", "s", "uniform: the smallest lag",
          [](E & e) -> auto& { return e.scenario.vehicles.tau_min_s; }),
      "vehicles.tau", "uniform"));
  v.push_back(with_implies(
      number(
          "vehicles.tau_max", "tau-max", "vehicles_tau_max", "s", "uniform: the largest lag",
          [](E & e) -> auto& { return e.scenario.vehicles.tau_max_s; }),
      "vehicles.tau", "uniform"));
  {
    // --tau-range MIN MAX: both bounds of the uniform lag in one flag.
    FieldSpec range;
    range.flag = "tau-range";
    range.kind = FieldKind::number_list;
    range.list_size = 2;
    range.unit = "s";
    range.help = "uniform lag: --tau-range TAU_MIN TAU_MAX (sets vehicles.tau = uniform)";
    range.also_sets = {"vehicles.tau_min", "vehicles.tau_max"};
    range.implies = {{"vehicles.tau", "uniform"}};
    range.get = [](const E& e) {
      return json::array({e.scenario.vehicles.tau_min_s, e.scenario.vehicles.tau_max_s});
    };
    range.set = [](E& e, const json& val) {
      e.scenario.vehicles.tau_min_s = val.at(0).get<double>();
      e.scenario.vehicles.tau_max_s = val.at(1).get<double>();
    };
    v.push_back(std::move(range));
  }
  for (const StageField& f : stage_fields<ConnectivityStage>()) v.push_back(from_stage(f));
  v.push_back(choice(
      "precision", "precision", "precision",
      "arithmetic of the kernel: double (the reference's bits) or single (float lanes, every "
      "mode; validated statistically against double)",
      {"double", "single"}, [](E & e) -> auto& { return e.scenario.precision; }));
  add_sampling_fields(v);
  // How vehicles brake (model/dynamics/stages.h): the fields of its stages and, beside the
  // trucks' other fields, the trucks' pmf. Every one is empty in CSV at its default, so tables
  // that never set them keep their columns.
  for (const StageField& f : dynamics_fields()) v.push_back(from_stage(f));
  const std::size_t first_truck_pmf = v.size();
  add_pmf_fields(v,
                 {"trucks.pmf", "truck-pmf", "trucks_pmf", "the trucks' D_i", "the trucks' pmf: ",
                  [](const E& e) { return e.scenario.trucks.present(); }},
                 [](E & e) -> PmfSpec& { return e.scenario.trucks.decel; });
  for (std::size_t i = first_truck_pmf; i < v.size(); ++i) v[i].blank_at_default = true;
  return v;
}

//! Gives the fields an experiment may leave unused their canonical value (FieldSpec::unused_as)
//! and makes `get` write it: the gains and r, the channel, the radar and the vehicles at their
//! defaults under coordination none; tau as tau0 where no lag reads it (the published lag sweep
//! writes tau = tau0 beside its uniform lags, so their job ids stay); a beacon of one step as 0;
//! how a lost or old message is handled, where every message arrives at once.
void mark_unused_fields(std::vector<FieldSpec>& fields) {
  using Rule = std::function<bool(const Scenario&)>;  // true: unused
  const Rule none = [](const Scenario& s) { return !law_is_used(s); };
  const auto under = [](const std::string& key, const char* group) {
    return key.rfind(std::string(group) + ".", 0) == 0;
  };
  const Experiment defaults;
  for (FieldSpec& f : fields) {
    if (!f.is_input() || !f.get) continue;
    Rule rule;
    std::function<json(const Experiment&)> value;
    if (f.key == "r" || f.key == "ka" || f.key == "kv" || f.key == "kp" ||
        under(f.key, "sensors") || under(f.key, "vehicles") || under(f.key, "comms"))
      rule = none;
    // A stage's field that changes nothing here (model/channel/stage_field.h, `moot`).
    if (rule && f.moot)
      rule = [none, moot = f.moot](const Scenario& s) { return none(s) || moot(s); };
    else if (f.moot)
      rule = f.moot;
    if (f.key == "tau") {
      rule = [](const Scenario& s) { return !tau_is_used(s); };
      value = [](const Experiment& e) { return json(e.scenario.tau0_s); };
    }
    if (!rule) continue;
    if (!value) {
      const json def = f.get(defaults);
      // A field with no default value (the channel in seconds, comms.mean_loss and comms.burst)
      // is resolved into the per-message fields before any job id: it has no canonical value.
      if (def.is_null()) continue;
      value = [def](const Experiment&) { return def; };
    }
    f.unused_as = [rule, value](const Experiment& e) -> std::optional<json> {
      if (rule(e.scenario)) return value(e);
      return std::nullopt;
    };
    f.held = f.get;
    f.get = [get = f.get, unused = f.unused_as](const Experiment& e) {
      if (const std::optional<json> c = unused(e)) return *c;
      return get(e);
    };
  }
}

std::string join(const std::vector<std::string>& v, const char* sep, const char* quote = "") {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : sep) + std::string(quote) + x + quote;
  return s;
}

//! The short form of what a field takes, for "_doc" and --list-fields.
std::string short_allowed(const FieldSpec& f) {
  switch (f.kind) {
    case FieldKind::number:
      return f.unit.empty() || f.unit == "1" ? "number" : f.unit;
    case FieldKind::integer:
    case FieldKind::unsigned_integer:
      return "integer " + integer_range_phrase(f.min_integer, f.max_integer);
    case FieldKind::boolean:
      return "true | false";
    case FieldKind::choice:
      return join(f.choices, " | ");
    case FieldKind::number_list:
      return (f.allow_scalar ? "number or list of " : "list of ") +
             (f.unit.empty() || f.unit == "1" ? std::string("numbers") : f.unit);
    case FieldKind::integer_list:
      return "list of integers " + integer_range_phrase(f.min_integer, f.max_integer);
  }
  return "";
}

std::string number_cell(const json& v) {
  return CsvTable::number(v.get<double>());
}

}  // namespace

std::string FieldSpec::allowed_phrase() const {
  const std::string u = unit.empty() || unit == "1" ? "" : " (" + unit + ")";
  switch (kind) {
    case FieldKind::number:
      return "a number" + u;
    case FieldKind::integer:
    case FieldKind::unsigned_integer:
      return "an integer in " + integer_range_phrase(min_integer, max_integer);
    case FieldKind::boolean:
      return "true or false";
    case FieldKind::choice:
      return "one of " + join(choices, " | ", "\"");
    case FieldKind::number_list:
      if (list_size) return fmt::format("a list of {} numbers{}", list_size, u);
      return (allow_scalar ? "a number or a list of numbers" : std::string("a list of numbers")) +
             u;
    case FieldKind::integer_list:
      return "a list of integers in " + integer_range_phrase(min_integer, max_integer);
  }
  return "";
}

const std::vector<FieldSpec>& experiment_fields() {
  static const std::vector<FieldSpec> fields = [] {
    std::vector<FieldSpec> v = build_fields();
    mark_unused_fields(v);
    return v;
  }();
  return fields;
}

const std::vector<FieldSpelling>& field_spellings() {
  static const std::vector<FieldSpelling> spellings = {{"arithmetic", "arithmetic", "precision"}};
  return spellings;
}

const FieldSpelling* find_spelling_of(const std::string& canonical) {
  for (const auto& s : field_spellings())
    if (s.canonical == canonical) return &s;
  return nullptr;
}

std::string written_key(const std::string& key) {
  for (const auto& s : field_spellings())
    if (s.key == key) return s.canonical;
  return key;
}

const FieldSpec* find_field(const std::string& key) {
  if (key.empty()) return nullptr;
  for (const auto& f : experiment_fields())
    if (f.key == key) return &f;
  for (const auto& s : field_spellings())
    if (s.key == key) return find_field(s.canonical);
  return nullptr;
}

const FieldSpec* find_field_by_flag(const std::string& flag) {
  if (flag.empty()) return nullptr;
  for (const auto& f : experiment_fields())
    if (f.flag == flag) return &f;
  return nullptr;
}

json check_field_value(const FieldSpec& f, const json& v, const std::string& where,
                       const std::string& field) {
  const auto number_at = [&](const json& x, const std::string& name) {
    double d = json_number(x, where, name);
    if (d == 0) d = 0;  // -0.0 and 0 are one experiment
    return d;
  };
  const auto integer_at = [&](const json& x, const std::string& name) -> json {
    if (f.kind == FieldKind::unsigned_integer)
      return json_unsigned(x, where, name, static_cast<std::uint64_t>(f.min_integer),
                           f.max_integer);
    return json_integer(x, where, name, f.min_integer,
                        static_cast<std::int64_t>(std::min<std::uint64_t>(
                            f.max_integer, std::numeric_limits<std::int64_t>::max())));
  };
  switch (f.kind) {
    case FieldKind::number:
      return number_at(v, field);
    case FieldKind::integer:
    case FieldKind::unsigned_integer:
      return integer_at(v, field);
    case FieldKind::boolean:
      if (!v.is_boolean()) json_type_error(where, field, v, "true or false");
      return v;
    case FieldKind::choice:
      return f.choices.at(static_cast<std::size_t>(json_choice(v, where, field, f.choices)));
    case FieldKind::number_list:
    case FieldKind::integer_list: {
      if (f.allow_scalar && v.is_number()) return json::array({number_at(v, field)});
      if (!v.is_array()) json_type_error(where, field, v, f.allowed_phrase());
      if (f.list_size && v.size() != f.list_size)
        throw FieldError(field, where,
                         fmt::format("{} = {} is not allowed: expected {}", field, json_excerpt(v),
                                     f.allowed_phrase()));
      json out = json::array();
      for (std::size_t i = 0; i < v.size(); ++i) {
        const std::string item = fmt::format("{}[{}]", field, i);
        if (f.kind == FieldKind::number_list)
          out.push_back(number_at(v[i], item));
        else
          out.push_back(integer_at(v[i], item));
      }
      if (f.kind == FieldKind::integer_list) std::sort(out.begin(), out.end());
      return out;
    }
  }
  return v;
}

std::string field_value_cell(FieldKind kind, const json& v) {
  switch (kind) {
    case FieldKind::number:
      return number_cell(v);
    case FieldKind::integer:
    case FieldKind::unsigned_integer:
      return v.dump();
    case FieldKind::boolean:
      return v.get<bool>() ? "true" : "false";
    case FieldKind::choice:
      return v.get<std::string>();
    case FieldKind::number_list:
    case FieldKind::integer_list: {
      std::string s;
      for (const auto& x : v)
        s += (s.empty() ? "" : ";") + (kind == FieldKind::number_list ? number_cell(x) : x.dump());
      return s;
    }
  }
  return "";
}

std::string field_csv_cell(const FieldSpec& f, const Experiment& e) {
  if (!f.is_present(e)) return "";
  const json v = f.get(e);
  if (f.blank_at_default && v == f.get(Experiment{})) return "";
  return field_value_cell(f.kind, v);
}

json field_docs() {
  json doc = json::object();
  for (const auto& f : experiment_fields())
    if (f.is_input()) doc[f.key] = short_allowed(f) + " - " + f.help;
  return doc;
}

std::string field_table_text() {
  const Experiment d;
  struct Row {
    std::string key, flag, allowed, def, help;
  };
  std::vector<Row> rows = {{"key", "flag", "takes", "default", "meaning"}};
  for (const auto& f : experiment_fields()) {
    if (!f.is_input() && f.flag.empty()) continue;
    std::string def = f.is_present(d) ? f.get(d).dump() : "-";
    if (def.size() > 24) def = def.substr(0, 21) + "...";
    rows.push_back({f.key.empty() ? "(" + join(f.also_sets, ", ") + ")" : f.key,
                    f.flag.empty() ? "" : "--" + f.flag, short_allowed(f), def, f.help});
    if (const FieldSpelling* sp = find_spelling_of(f.key))
      rows.push_back({sp->key, "--" + sp->flag, short_allowed(f), def,
                      "another spelling of " + f.key + " (read, never written)"});
  }
  std::size_t w[4] = {};
  for (const auto& r : rows) {
    w[0] = std::max(w[0], r.key.size()), w[1] = std::max(w[1], r.flag.size());
    w[2] = std::max(w[2], r.allowed.size()), w[3] = std::max(w[3], r.def.size());
  }
  std::string out;
  for (const auto& r : rows)
    out += fmt::format("{:<{}}  {:<{}}  {:<{}}  {:<{}}  {}\n", r.key, w[0], r.flag, w[1], r.allowed,
                       w[2], r.def, w[3], r.help);
  return out;
}

}  // namespace platoon
