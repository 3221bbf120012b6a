// A sweep's "search" key: read with its defaults (want smallest, the sweep's threshold), and
// refused naming the key when it cannot be run: an unknown or non-numeric field, D0, a field an
// axis or group also varies, a grid that is not strictly increasing, no threshold, a cap that is
// not whole blocks, a search beside what a search sweep cannot also do.

#include "sweep/spec/search_spec.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "model/validate.h"
#include "sweep/spec/sweep_spec.h"

using namespace platoon;
using nlohmann::json;

namespace {

json sweep_with(const json& search) {
  json j = json::parse(R"({"name": "s", "base": {"coordination": "cacc", "followers": 4},
    "axes": [{"field": "r", "values": [1, 2]}, {"field": "D0", "values": [5, 6]}],
    "groups": [{"fields": ["kv", "kp"], "values": [[0.5, 0.02], [0.9, 0.03]]}]})");
  j["search"] = search;
  return j;
}

//! The field named by the FieldError that reading `j` throws ("" if none is thrown).
std::string refused_field(const json& j) {
  try {
    sweep_from_json(j, "s.json");
  } catch (const FieldError& e) {
    return e.field();
  }
  return "";
}

}  // namespace

TEST_CASE("a sweep's search is read with its defaults", "[sweep][search]") {
  json j = sweep_with({{"field", "d"}, {"values", {2, 4, 8}}});
  j["threshold"] = {{"at_most", 0.01}, {"max_samples", 5000}};
  const SweepSpec s = sweep_from_json(j, "s.json");
  REQUIRE(s.searches.size() == 1u);
  CHECK(s.searches[0].field == "d");
  CHECK(s.searches[0].grid == std::vector<double>{2, 4, 8});
  CHECK(s.searches[0].want == SearchWant::smallest);
  CHECK(s.searches[0].threshold.p0 == 0.01);  // the sweep's threshold
  CHECK(s.searches[0].threshold.max_samples == 5000);
  CHECK(s.searches[0].name == "smallest d with P <= 0.01");
  CHECK(search_to_json(s.searches[0])["want"] == "smallest");
  // A list, each with its own target and want; a field in a subobject.
  const SweepSpec l = sweep_from_json(
      sweep_with(json::array(
          {{{"field", "hw"}, {"values", {0.2, 0.5}}, {"threshold", {{"at_least", 0.3}}}},
           {{"field", "comms.beacon"},
            {"values", {0.01, 0.1}},
            {"want", "largest"},
            {"name", "slowest beacon"},
            {"threshold", {{"at_most", 0.1}}}}})),
      "s.json");
  REQUIRE(l.searches.size() == 2u);
  CHECK(l.searches[0].threshold.side == ThresholdSide::at_least);
  CHECK(l.searches[1].want == SearchWant::largest);
  CHECK(l.searches[1].name == "slowest beacon");
  CHECK(l.searches[1].origin == "search[1]");
}

TEST_CASE("searches that cannot be run are refused naming the key", "[sweep][search]") {
  const json t = {{"at_most", 0.01}};
  const auto s = [&](const std::string& field, json values) {
    return json{{"field", field}, {"values", std::move(values)}, {"threshold", t}};
  };
  CHECK(refused_field(sweep_with(s("dd", {1, 2}))) == "search.field");
  CHECK(refused_field(sweep_with(s("pmf.shape", {1, 2}))) == "search.field");
  CHECK(refused_field(sweep_with(s("D0", {1, 2}))) == "search.field");
  CHECK(refused_field(sweep_with(s("pmf.values", {1, 2}))) == "search.field");  // not this shape
  CHECK(refused_field(sweep_with(s("samples", {1, 2}))) == "search.field");
  CHECK(refused_field(sweep_with(s("r", {1, 2}))) == "search.field");         // an axis
  CHECK(refused_field(sweep_with(s("kp", {0.01, 0.02}))) == "search.field");  // a group
  CHECK(refused_field(sweep_with(s("d", {2, 4, 3}))) == "search.values[2]");
  CHECK(refused_field(sweep_with(s("d", {2, 2}))) == "search.values[1]");
  CHECK(refused_field(sweep_with(s("d", json::array()))) == "search.values");
  CHECK(refused_field(sweep_with(s("d", {2, "x"}))) == "search.values[1]");
  CHECK(refused_field(sweep_with({{"field", "d"}, {"values", {1, 2}}})) == "search.threshold");
  CHECK(refused_field(sweep_with({{"field", "d"},
                                  {"values", {1, 2}},
                                  {"threshold", {{"at_most", 0.01}, {"max_samples", 700}}}})) ==
        "search.threshold.max_samples");
  CHECK(refused_field(
            sweep_with({{"field", "d"}, {"values", {1, 2}}, {"threshold", t}, {"want", "most"}})) ==
        "search.want");
  CHECK(refused_field(sweep_with(
            {{"field", "d"}, {"values", {1}}, {"threshold", t}, {"step", 1}})) == "search.step");
  CHECK(refused_field(sweep_with(json::array())) == "search");
  CHECK(refused_field(sweep_with(json::array({s("d", {1, 2}), s("d", {1, 2})}))) ==
        "search[1].name");
  json with_precision = sweep_with(s("d", {1, 2}));
  with_precision["precision"] = {{"halfwidth", 0.01}};
  CHECK(refused_field(with_precision) == "precision");
  json with_contrast = sweep_with(s("d", {1, 2}));
  with_contrast["figures"] = json::array();
  CHECK(refused_field(with_contrast) == "figures");
  CHECK(refused_field(sweep_with(s("d", {1, 2}))).empty());
}
