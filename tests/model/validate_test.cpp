#include "model/validate.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <limits>

using namespace platoon;

namespace {

//! The message validate throws for the default experiment changed by `edit` ("" if it passes).
std::string error_after(const std::function<void(Experiment&)>& edit) {
  Experiment e;
  edit(e);
  try {
    validate(e, "exp.json");
  } catch (const FieldError& err) {
    CHECK_THAT(err.what(), Catch::StartsWith("exp.json: "));
    return err.field() + " | " + err.what();
  }
  return "";
}

bool has_warning(const Experiment& e, const std::string& word) {
  for (const auto& w : warnings(e))
    if (w.find(word) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST_CASE("validate: the defaults and the paper's grid are valid", "[validate]") {
  CHECK(error_after([](Experiment&) {}) == "");
  CHECK(error_after([](Experiment& e) { e.scenario.coordination = Coordination::none; }) == "");
  CHECK(error_after([](Experiment& e) {
          e.scenario.r = 3;
          e.scenario.d_m = 2;
        }) == "");
  CHECK(error_after([](Experiment& e) { e.scenario.options.integrator = Integrator::exact; }) ==
        "");
  CHECK(warnings(Experiment{}).empty());
}

TEST_CASE("validate: each rule names the field, the value and what is allowed", "[validate]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    const char* name;
    std::function<void(Experiment&)> edit;
    std::vector<std::string> words;
  };
  const std::vector<Case> cases = {
      {"N < 1", [](Experiment& e) { e.scenario.followers = 0; }, {"followers", "= 0", "1.."}},
      {"r < 1", [](Experiment& e) { e.scenario.r = 0; }, {"r = 0", "1..followers"}},
      {"r > N", [](Experiment& e) { e.scenario.r = 11; }, {"r = 11", "1..10"}},
      {"r < 0 without coordination",
       [](Experiment& e) {
         e.scenario.coordination = Coordination::none;
         e.scenario.r = -1;
       },
       {"r = -1"}},
      {"tau = 0", [](Experiment& e) { e.scenario.tau_s = 0; }, {"tau = 0", "> 0"}},
      {"tau < 0", [](Experiment& e) { e.scenario.tau_s = -0.5; }, {"tau = -0.5", "> 0"}},
      {"tau0 <= 0", [](Experiment& e) { e.scenario.tau0_s = 0; }, {"tau0", "> 0"}},
      {"h = 0", [](Experiment& e) { e.scenario.h_s = 0; }, {"h = 0", "> 0"}},
      {"h too large",
       [](Experiment& e) {
         e.scenario.h_s = 0.2;
         e.scenario.T_s = 50;
       },
       {"h = 0.2", "tau/5"}},
      {"T <= 0", [](Experiment& e) { e.scenario.T_s = -1; }, {"T = -1", "> 0"}},
      {"T/h not whole", [](Experiment& e) { e.scenario.T_s = 50.005; }, {"T", "whole number"}},
      {"T/h huge", [](Experiment& e) { e.scenario.T_s = 1e12; }, {"T", "at most"}},
      {"v0 < 0", [](Experiment& e) { e.scenario.v0_mps = -1; }, {"v0 = -1", ">= 0"}},
      {"d < 0", [](Experiment& e) { e.scenario.d_m = -2; }, {"d = -2", ">= 0"}},
      {"hw < 0", [](Experiment& e) { e.scenario.hw_s = -0.1; }, {"hw = -0.1", ">= 0"}},
      {"D0 empty", [](Experiment& e) { e.D0_mps2.clear(); }, {"D0", "at least one"}},
      {"D0 <= 0", [](Experiment& e) { e.D0_mps2 = {0}; }, {"D0 = 0", "> 0"}},
      {"D0[i] <= 0",
       [](Experiment& e) {
         e.D0_mps2 = {5, -3};
       },
       {"D0[1] = -3", "> 0"}},
      {"D0 nan", [nan](Experiment& e) { e.D0_mps2 = {nan}; }, {"D0", "finite"}},
      {"kv inf", [inf](Experiment& e) { e.scenario.kv = inf; }, {"kv = inf", "finite"}},
      {"d nan", [nan](Experiment& e) { e.scenario.d_m = nan; }, {"d = nan", "finite"}},
      {"samples < 1", [](Experiment& e) { e.samples = 0; }, {"samples = 0", "1..2^40"}},
      {"samples > 2^40",
       [](Experiment& e) { e.samples = (std::int64_t{1} << 40) + 1; },
       {"samples", "1..2^40"}},
      {"pmf sigma",
       [](Experiment& e) { e.scenario.decel.sigma_mps2 = 0; },
       {"pmf.sigma = 0", "> 0"}},
      {"pmf count", [](Experiment& e) { e.scenario.decel.count = 0; }, {"pmf.count = 0", "1.."}},
      {"pmf count huge",
       [](Experiment& e) { e.scenario.decel.count = 2000000000; },
       {"pmf.count", "1.."}},
      {"pmf lower",
       [](Experiment& e) { e.scenario.decel.lower_mps2 = -1; },
       {"pmf.lower = -1", "> 0"}},
      {"pmf upper < lower",
       [](Experiment& e) { e.scenario.decel.upper_mps2 = 3; },
       {"pmf.upper = 3", ">= pmf.lower"}},
      {"table negative",
       [](Experiment& e) {
         e.scenario.decel = {PmfSpec::Shape::table, {5, 6}, {1.5, -0.5}};
       },
       {"pmf.probabilities[1] = -0.5", ">= 0"}},
      {"table sum",
       [](Experiment& e) {
         e.scenario.decel = {PmfSpec::Shape::table, {5, 6}, {0.5, 0.4}};
       },
       {"pmf.probabilities", "sum to 1 within 1e-9"}},
      {"table lengths",
       [](Experiment& e) {
         e.scenario.decel = {PmfSpec::Shape::table, {5, 6, 7}, {0.5, 0.5}};
       },
       {"pmf.probabilities", "same length"}},
      {"table value <= 0",
       [](Experiment& e) {
         e.scenario.decel = {PmfSpec::Shape::table, {0, 6}, {0.5, 0.5}};
       },
       {"pmf.values[0] = 0", "> 0"}},
      {"table empty",
       [](Experiment& e) {
         e.scenario.decel = {PmfSpec::Shape::table, {}, {}};
       },
       {"pmf.values", "at least one"}},
  };
  for (const auto& c : cases) {
    INFO(c.name);
    const std::string msg = error_after(c.edit);
    REQUIRE(msg != "");
    for (const auto& w : c.words) CHECK_THAT(msg, Catch::Contains(w));
  }
}

TEST_CASE("validate: the information extensions' rules", "[validate]") {
  struct Case {
    const char* name;
    std::function<void(Experiment&)> edit;
    std::vector<std::string> words;
  };
  using L = LossModel;
  const std::vector<Case> cases = {
      {"latency not a multiple",
       [](Experiment& e) { e.scenario.comms.latency_s = 0.015; },
       {"comms.latency = 0.015", "multiple of h"}},
      {"latency < 0",
       [](Experiment& e) { e.scenario.comms.latency_s = -0.01; },
       {"comms.latency", ">= 0"}},
      {"latency > T",
       [](Experiment& e) { e.scenario.comms.latency_s = 60; },
       {"comms.latency = 60", "at most T"}},
      {"beacon not a multiple",
       [](Experiment& e) { e.scenario.comms.beacon_s = 0.013; },
       {"comms.beacon = 0.013", "multiple of h"}},
      {"loss_p > 1",
       [](Experiment& e) {
         e.scenario.comms.loss = L::bernoulli;
         e.scenario.comms.loss_p = 1.5;
       },
       {"comms.loss_p = 1.5", "[0, 1]"}},
      {"loss_p with none",
       [](Experiment& e) { e.scenario.comms.loss_p = 0.2; },
       {"comms.loss_p = 0.2", "used only with comms.loss = bernoulli"}},
      {"e_good with bernoulli",
       [](Experiment& e) {
         e.scenario.comms.loss = L::bernoulli;
         e.scenario.comms.e_good = 0.1;
       },
       {"comms.e_good", "gilbert_elliott"}},
      {"loss_p with gilbert_elliott",
       [](Experiment& e) {
         e.scenario.comms.loss = L::gilbert_elliott;
         e.scenario.comms.loss_p = 0.1;
       },
       {"comms.loss_p", "bernoulli"}},
      {"p_gb + p_bg = 0",
       [](Experiment& e) {
         e.scenario.comms.loss = L::gilbert_elliott;
         e.scenario.comms.p_bg = 0;
       },
       {"comms.p_gb + comms.p_bg", "> 0"}},
      {"e_bad nan",
       [](Experiment& e) {
         e.scenario.comms.loss = L::gilbert_elliott;
         e.scenario.comms.e_bad = std::nan("");
       },
       {"comms.e_bad", "finite"}},
      {"max_age with hold",
       [](Experiment& e) { e.scenario.comms.max_age_s = 1; },
       {"comms.max_age = 1", "comms.on_loss = degrade"}},
      {"max_age < 0",
       [](Experiment& e) {
         e.scenario.comms.on_loss = OnLoss::degrade;
         e.scenario.comms.max_age_s = -1;
       },
       {"comms.max_age = -1", ">= 0"}},
      {"gap noise < 0",
       [](Experiment& e) { e.scenario.sensors.gap_noise_m = -1; },
       {"sensors.gap_noise = -1", ">= 0"}},
      {"speed noise inf",
       [](Experiment& e) {
         e.scenario.sensors.rel_speed_noise_mps = std::numeric_limits<double>::infinity();
       },
       {"sensors.rel_speed_noise", "finite"}},
      {"tau_min > tau_max",
       [](Experiment& e) {
         e.scenario.vehicles.lag = LagModel::uniform;
         e.scenario.vehicles.tau_min_s = 0.5;
         e.scenario.vehicles.tau_max_s = 0.2;
       },
       {"vehicles.tau_min = 0.5", "<= vehicles.tau_max = 0.2"}},
      {"tau_min = 0",
       [](Experiment& e) {
         e.scenario.vehicles.lag = LagModel::uniform;
         e.scenario.vehicles.tau_max_s = 0.2;
       },
       {"vehicles.tau_min = 0", "> 0"}},
      {"h against tau_min",
       [](Experiment& e) {
         e.scenario.vehicles.lag = LagModel::uniform;
         e.scenario.vehicles.tau_min_s = 0.03;
         e.scenario.vehicles.tau_max_s = 0.5;
       },
       {"h = 0.01", "vehicles.tau_min/5"}},
      {"tau_max with fixed",
       [](Experiment& e) { e.scenario.vehicles.tau_max_s = 0.3; },
       {"vehicles.tau_max = 0.3", "vehicles.tau = uniform"}},
      {"penetration > 1",
       [](Experiment& e) {
         e.scenario.vehicles.connected = Connectivity::penetration;
         e.scenario.vehicles.penetration = 1.1;
       },
       {"vehicles.penetration = 1.1", "[0, 1]"}},
      {"penetration with all",
       [](Experiment& e) { e.scenario.vehicles.penetration = 0.5; },
       {"vehicles.penetration = 0.5", "vehicles.connected = penetration"}},
      {"list out of range",
       [](Experiment& e) {
         e.scenario.vehicles.connected = Connectivity::list;
         e.scenario.vehicles.connected_list = {2, 11};
       },
       {"vehicles.connected_list[1] = 11", "1..followers (1..10)"}},
      {"list repeats",
       [](Experiment& e) {
         e.scenario.vehicles.connected = Connectivity::list;
         e.scenario.vehicles.connected_list = {3, 2, 3};
       },
       {"vehicles.connected_list = 3", "more than once"}},
      {"list with all",
       [](Experiment& e) { e.scenario.vehicles.connected_list = {1}; },
       {"vehicles.connected_list", "vehicles.connected = list"}},
  };
  for (const auto& c : cases) {
    INFO(c.name);
    const std::string msg = error_after(c.edit);
    REQUIRE(msg != "");
    for (const auto& w : c.words) CHECK_THAT(msg, Catch::Contains(w));
  }
  // Legal uses of each extension pass.
  CHECK(error_after([](Experiment& e) {
          auto& c = e.scenario.comms;
          c.beacon_s = 0.1, c.latency_s = 0.05, c.loss = L::gilbert_elliott, c.p_gb = 0.1;
          c.p_bg = 0.4, c.e_good = 0.01, c.e_bad = 0.9, c.on_loss = OnLoss::degrade;
          c.max_age_s = 0.3, c.compensation = Compensation::kinematic;
          e.scenario.sensors = {0.2, 0.05};
          auto& v = e.scenario.vehicles;
          v.lag = LagModel::uniform, v.tau_min_s = 0.1, v.tau_max_s = 0.5;
          v.connected = Connectivity::list, v.connected_list = {1, 5, 10};
        }) == "");
  CHECK(error_after([](Experiment& e) { e.scenario.precision = Precision::single_precision; }) ==
        "");
  // Single precision runs the informed path too (its float twin): every extension with it.
  CHECK(error_after([](Experiment& e) {
          e.scenario.precision = Precision::single_precision;
          auto& c = e.scenario.comms;
          c.beacon_s = 0.1, c.latency_s = 0.05, c.loss = L::gilbert_elliott, c.p_gb = 0.1;
          c.p_bg = 0.4, c.on_loss = OnLoss::degrade, c.max_age_s = 0.3;
          c.compensation = Compensation::kinematic;
          e.scenario.sensors = {0.2, 0.05};
          e.scenario.sensors.period_s = 0.05;
          auto& v = e.scenario.vehicles;
          v.lag = LagModel::uniform, v.tau_min_s = 0.1, v.tau_max_s = 0.5;
          v.connected = Connectivity::penetration, v.penetration = 0.6;
        }) == "");
}

TEST_CASE("validate: derived quantities that would overflow are refused", "[validate]") {
  CHECK_THAT(error_after([](Experiment& e) {
               e.scenario.d_m = 1e307;
               e.scenario.followers = 30;
             }),
             Catch::StartsWith("d | ") && Catch::Contains("positions span"));
  CHECK_THAT(error_after([](Experiment& e) { e.scenario.v0_mps = 1e7; }),
             Catch::StartsWith("v0 | ") && Catch::Contains("4e+06 m/s"));
  CHECK_THAT(error_after([](Experiment& e) { e.scenario.T_s = 3e5; }),
             Catch::StartsWith("T | ") && Catch::Contains("2 (v0 + Dmax T)"));
  CHECK_THAT(error_after([](Experiment& e) {
               e.scenario.coordination = Coordination::none;
               e.scenario.decel = {PmfSpec::Shape::table, {5, 1e9}, {0.5, 0.5}};
             }),
             Catch::StartsWith("pmf | ") && Catch::Contains("1000000000 m/s^2"));
  CHECK_THAT(error_after([](Experiment& e) { e.D0_mps2 = {5, 1e6}; }), Catch::StartsWith("D0 | "));
  CHECK_THAT(error_after([](Experiment& e) { e.scenario.kv = 1e300; }),
             Catch::StartsWith("kv | ") && Catch::Contains("overflow"));
  // The bound itself: 2 (v0 + Dmax T) just under and just over kMaxSpeedBound_mps.
  CHECK(error_after([](Experiment& e) {
          e.scenario.v0_mps = kMaxSpeedBound_mps / 2 - 9.75 * 50 - 1;
          e.scenario.T_s = 50;
          e.scenario.followers = 1;
          e.scenario.hw_s = 0;
        }) == "");
  CHECK(error_after([](Experiment& e) {
          e.scenario.v0_mps = kMaxSpeedBound_mps / 2 - 9.75 * 50 + 1;
          e.scenario.followers = 1;
          e.scenario.hw_s = 0;
        }) != "");
}

TEST_CASE("validate: T/h within 1e-9 relative counts as whole", "[validate]") {
  CHECK(error_after([](Experiment& e) {
          e.scenario.T_s = 0.3;
          e.scenario.h_s = 0.1 / 10;
        }) == "");
  CHECK(error_after([](Experiment& e) { e.scenario.T_s = 50 * (1 + 1e-12); }) == "");
}

TEST_CASE("warnings: legal but unwise choices", "[validate]") {
  Experiment coarse;
  coarse.scenario.h_s = 0.05;  // tau/10: legal, but close to tau
  CHECK(error_after([](Experiment& e) { e.scenario.h_s = 0.05; }) == "");
  CHECK(has_warning(coarse, "close to tau"));
  Experiment short_horizon;
  short_horizon.scenario.T_s = 8;
  CHECK(has_warning(short_horizon, "too short"));
  Experiment few;
  few.samples = 10;
  CHECK(has_warning(few, "samples = 10"));
  Experiment dup;
  dup.D0_mps2 = {5, 5};
  CHECK(has_warning(dup, "more than once"));
  Experiment lag;
  lag.scenario.tau_s = 0.6;
  CHECK(has_warning(lag, "tau0"));
  Experiment lags;
  lags.scenario.vehicles.lag = LagModel::uniform;
  lags.scenario.vehicles.tau_min_s = 0.1;
  lags.scenario.vehicles.tau_max_s = 0.7;
  CHECK(has_warning(lags, "vehicles.tau_max = 0.7"));
  Experiment deaf;
  deaf.scenario.coordination = Coordination::none;
  deaf.scenario.comms.latency_s = 0.1;
  CHECK(has_warning(deaf, "no effect"));
  deaf.scenario.comms.latency_s = 0;
  CHECK(warnings(deaf).empty());
}
