// The sweep file's base (sweep/spec/sweep_spec.h) is kept as given, not in canonical form: a value
// the base's own experiment leaves unused (the gains under coordination none, a beacon of one
// step, a radar period of one step) reaches every job an axis makes use it, and a bad value is
// refused as a flag or a config refuses it (issue 36). Before, the base was made canonical first:
// such a value became its default, silently (ka = 0.5 ran as 0.2 in the cacc jobs), or an
// out-of-range one (comms.beacon = -1) passed unchecked.

#include "sweep/spec/sweep_spec.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "model/validate.h"
#include "sweep/plan/sweep_plan.h"
#include "sweep/spec/json_path.h"

using namespace platoon;
using nlohmann::json;

namespace {

SweepPlan plan_of(const json& j) {
  return plan_sweep(sweep_from_json(j, "t.json"));
}

//! The id of the one job of a sweep whose base is `base`.
std::string id_of_base(const json& base) {
  const SweepPlan p = plan_of({{"name", "t"}, {"base", base}, {"samples", 10}});
  REQUIRE(p.jobs.size() == 1);
  return p.jobs[0].id;
}

struct UnusedCase {
  std::string what;
  json base;         //!< where the fields below are unused
  json fields;       //!< {dotted key: value}, each unused by `base`
  std::string axis;  //!< a field whose second value makes them used
  json values;       //!< [the base's value, the using value]
};

}  // namespace

TEST_CASE("a base's values that its own experiment leaves unused reach the jobs that use them",
          "[sweep][spec]") {
  const std::vector<UnusedCase> cases = {
      {"the law's gains, the channel, the radar and the vehicles under coordination none",
       {{"coordination", "none"}, {"followers", 4}, {"T", 10}},
       {{"ka", 0.5},
        {"kv", 1.1},
        {"kp", 0.05},
        {"r", 2},
        {"comms.latency", 0.02},
        {"comms.beacon", 0.05},
        {"sensors.gap_noise", 0.1},
        {"vehicles.connected", "penetration"},
        {"vehicles.penetration", 0.5}},
       "coordination",
       {"none", "cacc"}},
      {"a beacon of one step (every step) at h = 0.01, two steps at h = 0.005",
       {{"followers", 4}, {"T", 10}, {"h", 0.01}},
       {{"comms.beacon", 0.01}},
       "h",
       {0.01, 0.005}},
      {"a radar period of one step at h = 0.02, two at h = 0.01",
       {{"followers", 4}, {"T", 10}, {"h", 0.02}, {"tau", 0.5}},
       {{"sensors.period", 0.02}},
       "h",
       {0.02, 0.01}},
  };
  for (const UnusedCase& c : cases) {
    INFO(c.what);
    json base = c.base;
    for (auto it = c.fields.begin(); it != c.fields.end(); ++it) set_path(base, it.key(), *it);
    const SweepPlan plan =
        plan_of({{"name", "t"},
                 {"base", base},
                 {"axes", json::array({{{"field", c.axis}, {"values", c.values}}})},
                 {"samples", 10}});
    REQUIRE(plan.jobs.size() == 2);
    // The job that uses them is the experiment given with the axis's value in its base.
    json direct = base;
    set_path(direct, c.axis, c.values[1]);
    CHECK(plan.jobs[1].id == id_of_base(direct));
    for (auto it = c.fields.begin(); it != c.fields.end(); ++it) {
      INFO(it.key());
      const json* held = find_path(plan.jobs[1].canonical, it.key());
      REQUIRE(held != nullptr);
      CHECK(*held == *it);
    }
    // The job that does not use them is written as without them (one spelling, one id).
    json plain = c.base;
    set_path(plain, c.axis, c.values[0]);
    CHECK(plan.jobs[0].id == id_of_base(plain));
  }
}

TEST_CASE("a base's out-of-range value is refused even where the base leaves it unused",
          "[sweep][spec]") {
  struct Bad {
    json base;
    std::string field;
  };
  const std::vector<Bad> bad = {
      {{{"comms", {{"beacon", -1}}}}, "comms.beacon"},      // moot at one step: was 0
      {{{"comms", {{"beacon", 1e300}}}}, "comms.beacon"},   // beyond T
      {{{"sensors", {{"period", -1}}}}, "sensors.period"},  // moot at one step
      {{{"comms", {{"on_loss", "degrade"}, {"max_age", -1}}}}, "comms.max_age"},  // direct feed
  };
  for (const Bad& b : bad) {
    INFO(b.base.dump());
    try {
      plan_of({{"name", "t"}, {"base", b.base}, {"samples", 10}});
      FAIL("accepted");
    } catch (const FieldError& e) {
      CHECK_THAT(e.what(), Catch::Contains(b.field + " = "));
    }
  }
}
