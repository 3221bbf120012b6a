#include "io/experiment_json.h"

#include <catch2/catch.hpp>

#include "io/json_fields.h"
#include "io/json_text.h"
#include "io/pmf_json.h"
#include "model/validate.h"

using namespace platoon;
using nlohmann::json;

namespace {

//! The message a parse of `text` throws ("" if none).
std::string error_of(const std::string& text) {
  try {
    parse_experiment_text(text, "cfg.json");
  } catch (const ValidationError& e) {
    return e.what();
  }
  return "";
}

bool same(const Experiment& a, const Experiment& b) {
  return experiment_to_json(a) == experiment_to_json(b);
}

}  // namespace

TEST_CASE("experiment: defaults round-trip through JSON", "[io]") {
  const Experiment d;
  const json j = experiment_to_json(d);
  CHECK(j.at("followers") == 10);
  CHECK(j.at("coordination") == "cacc");
  CHECK(j.at("D0").size() == 11);
  CHECK(j.at("pmf").at("shape") == "normal");
  CHECK(j.at("options").at("integrator") == "paper");
  const Experiment back = experiment_from_json(j, "x");
  CHECK(same(back, d));
  CHECK(back.D0_mps2 == d.D0_mps2);
  CHECK(back.scenario.decel.sigma_mps2 == d.scenario.decel.sigma_mps2);
  // An empty object is the defaults too.
  CHECK(same(experiment_from_json(json::object(), "x"), d));
}

TEST_CASE("experiment: every field round-trips", "[io]") {
  Experiment e;
  Scenario& s = e.scenario;
  s.followers = 7;
  s.coordination = Coordination::none;
  s.r = 3;
  s.tau_s = 0.4;
  s.tau0_s = 0.45;
  s.ka = 0.1;
  s.kv = 0.7;
  s.kp = 0.05;
  s.hw_s = 1.1;
  s.d_m = 2;
  s.v0_mps = 30;
  s.T_s = 40;
  s.h_s = 0.005;
  s.decel.shape = PmfSpec::Shape::table;
  s.decel.values_mps2 = {5, 6, 7.5};
  s.decel.probabilities = {0.25, 0.5, 0.25};
  s.options = {Integrator::exact, true, true};
  e.D0_mps2 = {4.75, 9.75};
  e.samples = 123456789012;
  e.seed = 18446744073709551615ull;
  const Experiment back = experiment_from_json(experiment_to_json(e), "x");
  CHECK(same(back, e));
  CHECK(back.seed == e.seed);
  CHECK(back.samples == e.samples);
  CHECK(back.scenario.options.integrator == Integrator::exact);
  CHECK(back.scenario.options.followers_stop_at_rest);
  CHECK(back.scenario.options.leader_lag);
  CHECK(back.scenario.decel.values_mps2 == s.decel.values_mps2);
  CHECK(back.scenario.decel.probabilities == s.decel.probabilities);
  CHECK(back.scenario.h_s == 0.005);
  // Text round trip too (dump, parse).
  CHECK(same(parse_experiment_text(experiment_to_json(e).dump(2), "x"), e));
}

TEST_CASE("experiment: canonical text is stable and independent of key order", "[io]") {
  const std::string a = R"({"r": 2, "d": 4, "pmf": {"sigma": 1.0, "shape": "normal"}, "D0": 5.25})";
  const std::string b =
      R"({"D0": [5.25], "pmf": {"shape": "normal", "sigma": 1}, "d": 4.0, "r": 2})";
  const Experiment ea = parse_experiment_text(a, "a"), eb = parse_experiment_text(b, "b");
  CHECK(canonical_experiment_text(ea) == canonical_experiment_text(eb));
  CHECK(canonical_experiment_text(ea) ==
        canonical_experiment_text(parse_experiment_text(canonical_experiment_text(ea), "c")));
  CHECK(canonical_experiment_text(ea) != canonical_experiment_text(Experiment{}));
  // The default's canonical text is pinned: a change here changes every cache id.
  const std::string def = canonical_experiment_text(Experiment{});
  CHECK(def.find(R"("D0":[4.75,5.25,5.75,6.25,6.75,7.25,7.75,8.25,8.75,9.25,9.75])") !=
        std::string::npos);
  CHECK(def.rfind(R"({"D0":)", 0) == 0);
  CHECK(
      def.find(
          R"("pmf":{"count":11,"lower":4.75,"mean":7.25,"shape":"normal","sigma":1.2,"upper":9.75})") !=
      std::string::npos);
}

TEST_CASE("experiment: D0 as a number or a list, integers where numbers go", "[io]") {
  CHECK(parse_experiment_text(R"({"D0": 6})", "x").D0_mps2 == std::vector<double>{6.0});
  CHECK(parse_experiment_text(R"({"D0": [6, 7.5]})", "x").D0_mps2 == std::vector<double>{6.0, 7.5});
  CHECK(parse_experiment_text(R"({"samples": 1e6})", "x").samples == 1000000);
  CHECK(parse_experiment_text(R"({"followers": 4.0})", "x").scenario.followers == 4);
}

TEST_CASE("experiment: malformed JSON names line and column", "[io]") {
  const std::string msg = error_of("{\n  \"r\": 2,\n  \"d\": ,\n}");
  CHECK_THAT(msg, Catch::Contains("cfg.json:3:8"));
  CHECK_THAT(msg, Catch::Contains("malformed JSON"));
  CHECK_THAT(error_of(""), Catch::Contains("cfg.json:1:1"));
  CHECK_THAT(error_of("{\"d\": 1e999}"), Catch::Contains("cfg.json"));
}

TEST_CASE("experiment: unknown keys suggest the nearest known key, with the line", "[io]") {
  const std::string msg = error_of("{\n \"r\": 2,\n \"tua\": 0.5\n}");
  CHECK_THAT(msg, Catch::Contains("cfg.json:3"));
  CHECK_THAT(msg, Catch::Contains("unknown key \"tua\""));
  CHECK_THAT(msg, Catch::Contains("did you mean \"tau\""));
  CHECK_THAT(error_of(R"({"pmf": {"sgima": 1}})"), Catch::Contains("did you mean \"pmf.sigma\""));
  CHECK_THAT(error_of(R"({"options": {"integrater": "exact"}})"),
             Catch::Contains("options.integrator"));
  CHECK_THAT(error_of(R"({"pmf": {"shape": "table", "sigma": 1}})"),
             Catch::Contains("pmf.sigma is not used by pmf shape \"table\""));
}

TEST_CASE("experiment: wrong types name the field and the expected type", "[io]") {
  CHECK_THAT(error_of(R"({"tau": "0.5"})"),
             Catch::Contains("tau") && Catch::Contains("expected a number"));
  CHECK_THAT(error_of(R"({"followers": 2.5})"),
             Catch::Contains("followers") && Catch::Contains("whole number"));
  CHECK_THAT(error_of(R"({"coordination": "cac"})"), Catch::Contains("coordination") &&
                                                         Catch::Contains("\"none\" | \"cacc\"") &&
                                                         Catch::Contains("did you mean \"cacc\""));
  CHECK_THAT(error_of(R"({"options": {"leader_lag": 1}})"),
             Catch::Contains("options.leader_lag") && Catch::Contains("true or false"));
  CHECK_THAT(error_of(R"({"D0": [5, "x"]})"), Catch::Contains("D0[1]"));
  CHECK_THAT(error_of(R"({"pmf": 3})"),
             Catch::Contains("pmf") && Catch::Contains("expected an object"));
  CHECK_THAT(error_of(R"([1, 2])"), Catch::Contains("expected an object"));
  CHECK_THAT(error_of(R"({"seed": -1})"), Catch::Contains("seed"));
  CHECK_THAT(error_of(R"({"samples": 1e30})"), Catch::Contains("samples"));
}

TEST_CASE("edit distance and nearest key", "[io]") {
  CHECK(edit_distance("tau", "tau") == 0);
  CHECK(edit_distance("tua", "tau") == 1);  // a transposition
  CHECK(edit_distance("kitten", "sitting") == 3);
  CHECK(edit_distance("Tau", "tau") == 0);
  CHECK(edit_distance("", "abc") == 3);
  CHECK(nearest_key("folowers", {"r", "followers", "seed"}) == "followers");
}

TEST_CASE("line_of_field finds the key's line", "[io]") {
  const std::string t = "{\n  \"pmf\": {\n    \"sigma\": -1\n  }\n}";
  CHECK(line_of_field(t, "pmf.sigma") == 3);
  CHECK(line_of_field(t, "pmf") == 2);
  CHECK(line_of_field(t, "tau") == 0);
  CHECK(line_and_column("ab\ncd", 4) == std::pair<int, int>{2, 2});
}

TEST_CASE("experiment: arithmetic is a second spelling of precision, read and never written",
          "[io]") {
  for (const char* value : {"double", "single"}) {
    INFO(value);
    const std::string v = std::string("\"") + value + "\"";
    const Experiment a = parse_experiment_text("{\"arithmetic\": " + v + "}", "cfg.json");
    const Experiment p = parse_experiment_text("{\"precision\": " + v + "}", "cfg.json");
    CHECK(same(a, p));
    CHECK(canonical_experiment_text(a) == canonical_experiment_text(p));
    const json j = experiment_to_json(a);
    CHECK(j.at("precision") == value);  // the written name: the published tables carry it
    CHECK_FALSE(j.contains("arithmetic"));
  }
  CHECK(parse_experiment_text(R"({"arithmetic": "single"})", "c").scenario.precision ==
        Precision::single_precision);
  // The default stays out of the identity whichever spelling gives it.
  CHECK(unit_identity_json(parse_experiment_text(R"({"arithmetic": "double"})", "c")) ==
        unit_identity_json(Experiment{}));
  const std::string bad = error_of(R"({"arithmetic": "quad"})");
  CHECK_THAT(bad, Catch::Contains("arithmetic = \"quad\"") && Catch::Contains("\"single\""));
  const std::string both = error_of(R"({"arithmetic": "single", "precision": "single"})");
  CHECK_THAT(both, Catch::Contains("arithmetic and precision are two spellings of one field"));
}
