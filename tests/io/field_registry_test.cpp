// The registry of experiment fields (io/field_registry.h): each field once, the drivers (JSON,
// CSV, docs) agree with it, and the identity JSON is injective.

#include "io/field_registry.h"

#include <catch2/catch.hpp>
#include <fstream>
#include <iterator>
#include <random>
#include <set>

#include "io/csv_table.h"
#include "io/experiment_json.h"
#include "io/json_fields.h"
#include "model/validate.h"

using namespace platoon;
using nlohmann::json;

namespace {

//! A value of the field's kind different from `current` (the field need not be valid with it:
//! the identity does not validate).
json other_value(const FieldSpec& f, const json& current, int variant) {
  switch (f.kind) {
    case FieldKind::number:  // null: a field given only when wanted (comms.burst)
      return (current.is_null() ? 0.0 : current.get<double>()) + 0.25 * (variant + 1);
    case FieldKind::integer:
    case FieldKind::unsigned_integer: {
      const auto c = current.get<std::int64_t>();
      return c + 1 + variant <=
                     static_cast<std::int64_t>(std::min<std::uint64_t>(f.max_integer, 1u << 30))
                 ? json(c + 1 + variant)
                 : json(c - 1 - variant);
    }
    case FieldKind::boolean:
      return !current.get<bool>();
    case FieldKind::choice: {
      const auto it = std::find(f.choices.begin(), f.choices.end(), current.get<std::string>());
      const std::size_t i = static_cast<std::size_t>(it - f.choices.begin());
      return f.choices[(i + 1 + static_cast<std::size_t>(variant) % (f.choices.size() - 1)) %
                       f.choices.size()];
    }
    case FieldKind::number_list:
      return variant % 2 ? json::array({5.0, 6.5 + variant}) : json::array({7.0 + variant});
    case FieldKind::integer_list:
      return variant % 2 ? json::array({1, 3 + variant}) : json::array({2 + variant});
  }
  return current;
}

//! The default experiment with field `f` set to another value (the pmf switched to the shape the
//! field belongs to first, so the change is visible).
Experiment changed(const FieldSpec& f, int variant) {
  Experiment e;
  if (f.key == "pmf.values" || f.key == "pmf.probabilities") {
    e.scenario.decel.shape = PmfSpec::Shape::table;
    e.scenario.decel.values_mps2 = {5, 6};
    e.scenario.decel.probabilities = {0.5, 0.5};
  }
  f.set(e, check_field_value(f, other_value(f, f.get(e), variant), "test", f.key));
  return e;
}

std::string canonical(const Experiment& e) {
  return experiment_to_json(e).dump();
}

}  // namespace

TEST_CASE("registry: every field once, with a help line, a unit or kind, get and set", "[io]") {
  std::set<std::string> keys, flags, columns;
  for (const auto& f : experiment_fields()) {
    INFO(f.key << " --" << f.flag << " " << f.column);
    CHECK(!f.help.empty());
    CHECK(f.get);
    if (f.is_input() || !f.flag.empty()) CHECK(f.set);
    if (!f.key.empty()) CHECK(keys.insert(f.key).second);
    if (!f.flag.empty()) CHECK(flags.insert(f.flag).second);
    if (!f.column.empty()) CHECK(columns.insert(f.column).second);
    if (f.kind == FieldKind::choice && f.is_input()) CHECK(f.choices.size() >= 2);
    if (f.kind == FieldKind::integer || f.kind == FieldKind::unsigned_integer)
      CHECK(f.max_integer >= static_cast<std::uint64_t>(std::max<std::int64_t>(f.min_integer, 0)));
    // Setting a field to its own default value changes nothing.
    if (f.set && f.is_present(Experiment{})) {
      Experiment e;
      f.set(e, check_field_value(f, f.get(e), "test", f.key));
      CHECK(canonical(e) == canonical(Experiment{}));
    }
    for (const auto& [k, v] : f.implies) CHECK(find_field(k) != nullptr);
    for (const auto& k : f.also_sets) CHECK(find_field(k) != nullptr);
  }
  // The features' fields are all there, each with the flag named after it.
  for (const auto& [key, flag] : std::vector<std::pair<std::string, std::string>>{
           {"comms.beacon", "beacon"},
           {"comms.latency", "latency"},
           {"comms.loss", "loss"},
           {"comms.loss_p", "loss-p"},
           {"comms.p_gb", "p-gb"},
           {"comms.p_bg", "p-bg"},
           {"comms.e_good", "e-good"},
           {"comms.e_bad", "e-bad"},
           {"comms.on_loss", "on-loss"},
           {"comms.max_age", "max-age"},
           {"comms.compensation", "compensation"},
           {"sensors.gap_noise", "gap-noise"},
           {"sensors.rel_speed_noise", "rel-speed-noise"},
           {"sensors.period", "radar-period"},
           {"vehicles.tau", "tau-model"},
           {"vehicles.tau_min", "tau-min"},
           {"vehicles.tau_max", "tau-max"},
           {"vehicles.connected", "connected"},
           {"vehicles.connected_list", "connected-list"},
           {"vehicles.penetration", "penetration"},
           {"precision", "precision"}}) {
    const FieldSpec* f = find_field(key);
    REQUIRE(f != nullptr);
    CHECK(f->flag == flag);
    CHECK(find_field_by_flag(flag) == f);
  }
  CHECK(find_field_by_flag("tau-range") != nullptr);
  CHECK(find_field("no.such") == nullptr);
}

TEST_CASE("registry: ranges are stated as they are, the seed's full range is read", "[io]") {
  CHECK(integer_range_phrase(1, std::uint64_t{1} << 40) == "1..2^40");
  CHECK(integer_range_phrase(0, ~std::uint64_t{0}) == "0..2^64-1");
  CHECK(integer_range_phrase(1, 100000) == "1..100000");
  const FieldSpec& seed = *find_field("seed");
  CHECK(check_field_value(seed, json(18446744073709551615ull), "x", "seed") ==
        json(18446744073709551615ull));
  CHECK(check_field_value(seed, json(1.8e19), "x", "seed").get<std::uint64_t>() ==
        18000000000000000000ull);
  CHECK_THROWS_WITH(check_field_value(seed, json(-1), "x", "seed"), Catch::Contains("0..2^64-1"));
  CHECK_THROWS_WITH(check_field_value(seed, json(2e19), "x", "seed"), Catch::Contains("0..2^64-1"));
  const FieldSpec& samples = *find_field("samples");
  CHECK_THROWS_WITH(
      check_field_value(samples, json(16.5), "x", "samples"),
      Catch::Contains("samples = 16.5 is not a whole number") && Catch::Contains("1..2^40"));
  CHECK_THROWS_WITH(check_field_value(samples, json(1e13), "x", "samples"),
                    Catch::Contains("out of range") && Catch::Contains("1..2^40"));
  CHECK(check_field_value(samples, json(2e4), "x", "samples") == json(20000));
  // -0.0 reads as 0 (one experiment, one id); a connected list reads as a sorted set.
  const json zero = check_field_value(*find_field("ka"), json(-0.0), "x", "ka");
  CHECK(zero.dump() == "0.0");
  CHECK(check_field_value(*find_field("D0"), json(-0.0), "x", "D0").dump() == "[0.0]");
  CHECK(check_field_value(*find_field("vehicles.connected_list"), json::array({5, 2, 9}), "x",
                          "vehicles.connected_list") == json::array({2, 5, 9}));
  CHECK_THROWS_WITH(check_field_value(*find_field("vehicles.connected_list"), json::array({0}), "x",
                                      "vehicles.connected_list"),
                    Catch::Contains("vehicles.connected_list[0]") && Catch::Contains("1..100000"));
  CHECK_THROWS_WITH(
      check_field_value(*find_field("comms.loss"), json("gilbert"), "x", "comms.loss"),
      Catch::Contains("did you mean \"gilbert_elliott\""));
}

TEST_CASE("registry: the JSON holds every field, and -0.0 and 0 are one experiment", "[io]") {
  const json j = experiment_to_json(Experiment{});
  for (const auto& f : experiment_fields()) {
    if (!f.is_input() || !f.is_present(Experiment{})) continue;
    const auto dot = f.key.find('.');
    const json* v = dot == std::string::npos
                        ? &j.at(f.key)
                        : &j.at(f.key.substr(0, dot)).at(f.key.substr(dot + 1));
    CHECK(*v == f.get(Experiment{}));
  }
  CHECK(j.at("comms").at("loss") == "none");
  CHECK(j.at("vehicles").at("connected_list") == json::array());
  CHECK(j.at("precision") == "double");
  CHECK(canonical(parse_experiment_text(R"({"ka": -0.0, "comms": {"latency": -0.0}})", "x")) ==
        canonical(parse_experiment_text(R"({"ka": 0, "comms": {"latency": 0}})", "x")));
}

TEST_CASE("identity: new fields at their defaults leave every existing identity unchanged",
          "[io]") {
  CHECK(experiment_identity_json(Experiment{}) == json::object());
  Experiment e;
  e.scenario.r = 2;
  e.scenario.d_m = 4;
  CHECK(experiment_identity_json(e) == json({{"r", 2}, {"d", 4.0}}));
  CHECK(unit_identity_json(e) == json({{"r", 2}, {"d", 4.0}}));
  e.scenario.comms.loss = LossModel::bernoulli;
  e.scenario.comms.loss_p = 0.3;
  CHECK(experiment_identity_json(e) ==
        json({{"r", 2}, {"d", 4.0}, {"comms", {{"loss", "bernoulli"}, {"loss_p", 0.3}}}}));
}

TEST_CASE("identity: it reads back to the same experiment, for every field and combinations",
          "[io]") {
  std::vector<Experiment> experiments = {Experiment{}};
  for (const auto& f : experiment_fields()) {
    if (!f.is_input()) continue;
    for (int variant = 0; variant < 3; ++variant) experiments.push_back(changed(f, variant));
  }
  // Combinations: random pairs and triples of single changes applied together (fixed seed).
  std::mt19937 rng(12);
  std::vector<const FieldSpec*> inputs;
  for (const auto& f : experiment_fields())
    if (f.is_input() && f.key.rfind("pmf.", 0) != 0) inputs.push_back(&f);
  for (int k = 0; k < 200; ++k) {
    Experiment e;
    const int n = 2 + k % 3;
    for (int m = 0; m < n; ++m) {
      const FieldSpec& f = *inputs[rng() % inputs.size()];
      f.set(e, check_field_value(f, other_value(f, f.get(e), static_cast<int>(rng() % 3)), "t",
                                 f.key));
    }
    experiments.push_back(e);
  }
  std::map<std::string, std::string> identity_of;  // canonical -> identity
  std::set<std::string> identities;
  for (const auto& e : experiments) {
    const json id = experiment_identity_json(e);
    INFO(id.dump());
    const Experiment back = experiment_from_json(id, "identity");
    CHECK(canonical(back) == canonical(e));
    identity_of[canonical(e)] = id.dump();
    // The unit identity reads back to the experiment less samples and D0.
    Experiment unit = e;
    unit.samples = Experiment{}.samples;
    unit.D0_mps2 = Experiment{}.D0_mps2;
    CHECK(canonical(experiment_from_json(unit_identity_json(e), "unit")) == canonical(unit));
  }
  for (const auto& [c, id] : identity_of) identities.insert(id);
  CHECK(identities.size() == identity_of.size());  // injective: distinct experiments, distinct ids
  CHECK(identity_of.size() > 150);
}

TEST_CASE("registry: CSV columns, one per field, the old names kept", "[io]") {
  const auto cols = experiment_table_columns(Experiment{}.scenario.followers);
  // The columns of the paper's fields, in their order before the registry.
  const std::vector<std::string> old = {"coordination",
                                        "r",
                                        "d",
                                        "followers",
                                        "tau",
                                        "tau0",
                                        "ka",
                                        "kv",
                                        "kp",
                                        "hw",
                                        "v0",
                                        "T",
                                        "h",
                                        "pmf_shape",
                                        "pmf_lower",
                                        "pmf_upper",
                                        "pmf_count",
                                        "pmf_mean",
                                        "pmf_sigma",
                                        "pmf_values",
                                        "pmf_probabilities",
                                        "integrator",
                                        "followers_stop_at_rest",
                                        "leader_lag",
                                        "semantics",
                                        "seed",
                                        "samples"};
  const auto at = std::find(cols.begin(), cols.end(), "coordination");
  REQUIRE(at != cols.end());
  CHECK(std::vector<std::string>(at, at + static_cast<std::ptrdiff_t>(old.size())) == old);
  for (const char* c : {"comms_beacon",
                        "comms_latency",
                        "comms_loss",
                        "comms_loss_p",
                        "comms_p_gb",
                        "comms_p_bg",
                        "comms_e_good",
                        "comms_e_bad",
                        "comms_mean_loss",
                        "comms_on_loss",
                        "comms_max_age",
                        "comms_compensation",
                        "sensors_gap_noise",
                        "sensors_rel_speed_noise",
                        "vehicles_tau",
                        "vehicles_tau_min",
                        "vehicles_tau_max",
                        "vehicles_connected",
                        "vehicles_connected_list",
                        "vehicles_penetration",
                        "precision"})
    CHECK(std::find(cols.begin(), cols.end(), c) != cols.end());
  Experiment e;
  e.D0_mps2 = {6};
  e.scenario.comms.loss = LossModel::gilbert_elliott;
  e.scenario.comms.p_gb = 0.1;
  e.scenario.comms.p_bg = 0.3;
  e.scenario.vehicles.connected = Connectivity::list;
  e.scenario.vehicles.connected_list = {1, 4};
  const CsvTable t = experiment_table(e, {Tally(e.scenario.followers)});
  const auto cell = [&](const char* name) {
    return t.rows()[0][static_cast<std::size_t>(std::find(cols.begin(), cols.end(), name) -
                                                cols.begin())];
  };
  CHECK(cell("comms_loss") == "gilbert_elliott");
  CHECK(cell("comms_p_gb") == "0.1");
  CHECK(std::stod(cell("comms_mean_loss")) == Approx(0.25));  // (0.1 * 1 + 0.3 * 0) / 0.4
  CHECK(cell("vehicles_connected_list") == "1;4");
  CHECK(cell("precision") == "double");
  CHECK(cell("pmf_values") == "");
}

TEST_CASE("registry: --dump-default's _doc describes every field and reads back", "[io]") {
  const json docs = field_docs();
  for (const auto& f : experiment_fields())
    if (f.is_input()) {
      INFO(f.key);
      REQUIRE(docs.contains(f.key));
      CHECK_THAT(docs.at(f.key).get<std::string>(), Catch::Contains(f.help));
    }
  CHECK_THAT(docs.at("comms.latency").get<std::string>(), Catch::StartsWith("s - "));
  const json with_docs = experiment_json_with_docs(Experiment{});
  CHECK(with_docs.contains(kDocKey));
  CHECK(canonical(experiment_from_json(with_docs, "dump")) == canonical(Experiment{}));
  const std::string table = field_table_text();
  for (const char* w :
       {"comms.loss_p", "--loss-p", "--tau-range", "vehicles.connected_list", "0..2^64-1"})
    CHECK_THAT(table, Catch::Contains(w));
}

TEST_CASE("registry: docs/INPUTS.md lists every field's key and flag", "[io][docs]") {
  std::ifstream in(std::string(PLATOON_SOURCE_DIR) + "/docs/INPUTS.md");
  REQUIRE(in.good());
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const auto& f : experiment_fields()) {
    if (f.is_input()) CHECK_THAT(doc, Catch::Contains("`" + f.key + "`"));
    if (!f.flag.empty())
      CHECK_THAT(doc,
                 Catch::Contains("`--" + f.flag + "`") || Catch::Contains("`--" + f.flag + " "));
  }
}

namespace {

//! Experiments that leave fields unused, each with junk (valid, non-default values) in them.
std::vector<std::pair<std::string, Experiment>> experiments_with_unused_fields() {
  std::vector<std::pair<std::string, Experiment>> out;
  Experiment none;
  none.scenario.coordination = Coordination::none;
  none.scenario.r = 3, none.scenario.ka = 0.5, none.scenario.kv = 2, none.scenario.kp = 0.2;
  none.scenario.tau_s = 0.04;
  none.scenario.comms.loss = LossModel::bernoulli, none.scenario.comms.loss_p = 0.3;
  none.scenario.comms.beacon_s = 0.1, none.scenario.comms.latency_s = 0.2;
  none.scenario.sensors.gap_noise_m = 0.5;
  none.scenario.vehicles.lag = LagModel::uniform;
  none.scenario.vehicles.tau_min_s = 0.1, none.scenario.vehicles.tau_max_s = 0.4;
  out.emplace_back("coordination none", none);
  Experiment uniform;
  uniform.scenario.vehicles.lag = LagModel::uniform;
  uniform.scenario.vehicles.tau_min_s = 0.05, uniform.scenario.vehicles.tau_max_s = 0.5;
  uniform.scenario.tau_s = 0.04;
  uniform.scenario.tau0_s = 0.3;
  out.emplace_back("uniform lags", uniform);
  Experiment direct;
  direct.scenario.comms.on_loss = OnLoss::degrade, direct.scenario.comms.max_age_s = 0.1;
  direct.scenario.comms.compensation = Compensation::kinematic;
  direct.scenario.comms.beacon_s = direct.scenario.h_s;
  direct.scenario.sensors.period_s = direct.scenario.h_s;  // every step, as 0
  out.emplace_back("a direct channel", direct);
  return out;
}

}  // namespace

TEST_CASE("unused fields: accepted, written canonically, and the canonical form reads back",
          "[io][registry][robust]") {
  const Experiment defaults;
  for (const auto& [name, e] : experiments_with_unused_fields()) {
    INFO(name);
    REQUIRE_NOTHROW(validate(e, "test"));
    const json j = experiment_to_json(e);
    const Experiment back = experiment_from_json(j, "test");
    REQUIRE_NOTHROW(validate(back, "test"));
    CHECK(experiment_to_json(back) == j);  // one canonical form, a fixed point
    CHECK(unit_identity_json(back) == unit_identity_json(e));
    std::size_t unused = 0;
    for (const FieldSpec& f : experiment_fields()) {
      if (!f.unused_as) continue;
      if (const std::optional<json> c = f.unused_as(e)) {
        ++unused;
        CHECK(f.get(e) == *c);
        if (f.key != "tau") CHECK(*c == f.get(defaults));  // the default, tau as tau0
      }
    }
    CHECK(unused > 0);
  }
}

TEST_CASE("unused fields: which fields a mode leaves unused", "[io][registry][robust]") {
  const auto unused_in = [](const Experiment& e) {
    std::set<std::string> keys;
    for (const FieldSpec& f : experiment_fields())
      if (f.unused_as && f.unused_as(e)) keys.insert(f.key);
    return keys;
  };
  const std::set<std::string> in_defaults = unused_in(Experiment{});
  // The default experiment: CACC, fixed lag, a direct channel: only the handling of old messages
  // (and the beacon and the radar period, at one step) and a leader's stage deceleration without
  // a stage are unused.
  CHECK(in_defaults == std::set<std::string>{"comms.beacon", "comms.on_loss", "comms.max_age",
                                             "comms.compensation", "sensors.period",
                                             "leader.stage_decel"});
  Experiment staged;
  staged.scenario.leader.stage_time_s = 0.3;
  CHECK(unused_in(staged).count("leader.stage_decel") == 0);
  Experiment lagged;
  lagged.scenario.vehicles.lag = LagModel::uniform;
  lagged.scenario.vehicles.tau_min_s = 0.05, lagged.scenario.vehicles.tau_max_s = 0.5;
  CHECK(unused_in(lagged).count("tau") == 1);
  lagged.scenario.options.leader_lag = true;  // the leader's lag reads tau
  CHECK(unused_in(lagged).count("tau") == 0);
  Experiment beacon;
  beacon.scenario.comms.beacon_s = 2 * beacon.scenario.h_s;
  CHECK(unused_in(beacon).count("comms.beacon") == 0);
  CHECK(unused_in(beacon).count("comms.compensation") == 0);
  Experiment radar;
  radar.scenario.sensors.period_s = 2 * radar.scenario.h_s;
  CHECK(unused_in(radar).count("sensors.period") == 0);
  Experiment none;
  none.scenario.coordination = Coordination::none;
  const std::set<std::string> n = unused_in(none);
  for (const char* k : {"r", "ka", "kv", "kp", "tau", "comms.loss", "sensors.gap_noise",
                        "vehicles.tau", "vehicles.connected", "brakes.aeb_ttc"})
    CHECK(n.count(k) == 1);
  // Without coordination a dead time still delays -D_i, and trucks still have their own pmf.
  for (const char* k : {"brakes.dead_time", "trucks.members", "trucks.share"})
    CHECK(n.count(k) == 0);
  CHECK(in_defaults.count("brakes.aeb_ttc") == 0);
  for (const char* k : {"d", "hw", "v0", "T", "h", "followers", "tau0", "seed"})
    CHECK(n.count(k) == 0);
}

TEST_CASE("sensors.period: its CSV cell is empty at its default, so old tables keep their columns",
          "[io][registry]") {
  const FieldSpec& f = *find_field("sensors.period");
  Experiment e;
  CHECK(field_csv_cell(f, e).empty());
  e.scenario.sensors.period_s = e.scenario.h_s;  // every step: the default, written as 0
  CHECK(field_csv_cell(f, e).empty());
  CHECK(f.get(e) == json(0.0));
  CHECK(unit_identity_json(e) == unit_identity_json(Experiment{}));
  e.scenario.sensors.period_s = 0.05;
  CHECK(field_csv_cell(f, e) == "0.05");
  CHECK(unit_identity_json(e) != unit_identity_json(Experiment{}));
  // --radar-period 0.05 through the flag's own check, and a bad value named by its key.
  CHECK(check_field_value(f, json(0.05), "x", f.key) == json(0.05));
  CHECK_THROWS_WITH(check_field_value(f, json("fast"), "x", f.key),
                    Catch::Contains("sensors.period"));
}

TEST_CASE("registry: a second spelling names one field and clashes with no key or flag",
          "[io][registry]") {
  REQUIRE_FALSE(field_spellings().empty());
  for (const FieldSpelling& sp : field_spellings()) {
    INFO(sp.key);
    const FieldSpec* f = find_field(sp.canonical);
    REQUIRE(f != nullptr);
    CHECK(find_field(sp.key) == f);
    CHECK(find_spelling_of(sp.canonical) == &sp);
    CHECK(find_field_by_flag(sp.flag) == nullptr);  // its flag is nobody's own
    for (const FieldSpec& g : experiment_fields()) {
      CHECK(g.key != sp.key);
      CHECK(g.flag != sp.flag);
    }
  }
  CHECK(find_field("arithmetic") == find_field("precision"));
  CHECK(find_spelling_of("kp") == nullptr);
}
