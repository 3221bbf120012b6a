// model/channel/radar.h: the radar period (sensors.period): a reading at steps 0, P, 2P, ... from
// the state at that step, noise drawn with that step's index, held unchanged between; its rules
// (a whole multiple of h, at most T); P = 1 is the radar of every step, bit for bit.
#include "model/channel/radar.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <map>
#include <vector>

#include "kernel/reference.h"
#include "model/validate.h"

using namespace platoon;

namespace {

//! The reference's states [k][vehicle] and what the law read of q = 1, [k][follower].
struct Seen {
  std::vector<std::vector<double>> x, v;
  std::map<std::pair<std::int64_t, int>, MeasuredTerm> q1;
};

Seen run(const Scenario& s, std::uint64_t sample) {
  Seen r;
  std::vector<double> x0(s.followers + 1), v0(s.followers + 1, s.v0_mps);
  for (int i = 0; i <= s.followers; ++i) x0[i] = -i * (s.d_m + s.hw_s * s.v0_mps);
  r.x.push_back(x0);
  r.v.push_back(v0);
  ReferenceHooks hooks;
  hooks.observer = [&](std::int64_t, const auto& x, const auto& v, const auto&) {
    r.x.push_back(x);
    r.v.push_back(v);
  };
  hooks.measured = [&](std::int64_t k, int i, int q, const MeasuredTerm& t) {
    if (q == 1) r.q1[{k, i}] = t;
  };
  const std::vector<FollowerParams> f(static_cast<std::size_t>(s.followers),
                                      FollowerParams{8.0, s.tau_s, true});
  reference_run(s, 7.0, f, 5, sample, hooks);
  return r;
}

Scenario small() {
  Scenario s;
  s.followers = 3;
  s.r = 2;
  s.d_m = 30;
  s.T_s = 1.0;
  return s;
}

}  // namespace

TEST_CASE("radar: P = period / h, 0 and h both every step", "[channel][radar]") {
  Scenario s;
  for (const auto& [period, steps] : std::vector<std::pair<double, std::int64_t>>{
           {0, 1}, {0.01, 1}, {0.02, 2}, {0.05, 5}, {0.07, 7}, {0.3, 30}}) {
    s.sensors.period_s = period;
    INFO("period " << period);
    CHECK(RadarStage::period_steps(s) == steps);
    const RadarStage::Params p = RadarStage::make(s);
    CHECK(p.sampled() == (steps > 1));
    CHECK(p.identity() == (steps == 1));
    for (std::int64_t k = 0; k < 40; ++k) CHECK(RadarStage::measures_at(p, k) == (k % steps == 0));
  }
}

TEST_CASE("radar: a reading at every P-th step, held unchanged between, noise of its own step",
          "[channel][radar]") {
  for (const std::int64_t P : {2, 5, 7}) {
    for (const bool noisy : {false, true}) {
      Scenario s = small();
      s.sensors.period_s = static_cast<double>(P) * s.h_s;
      if (noisy) {
        s.sensors.gap_noise_m = 0.4;
        s.sensors.rel_speed_noise_mps = 0.3;
      }
      INFO("P = " << P << (noisy ? ", noisy" : ""));
      const Seen r = run(s, 11);
      std::int64_t changes = 0;
      for (std::int64_t k = 0; k < s.steps(); ++k)
        for (int i = 1; i <= s.followers; ++i) {
          const std::int64_t m = k - k % P;  // the last measurement step
          const RadarNoise n = radar_noise(s.sensors, 5, 11, i, m);
          const MeasuredTerm& t = r.q1.at({k, i});
          CHECK(t.gap_m == (r.x[m][i - 1] - r.x[m][i]) + n.gap_m);
          CHECK(t.rel_speed_mps == (r.v[m][i - 1] - r.v[m][i]) + n.rel_speed_mps);
          if (k % P != 0) {
            CHECK(t.gap_m == r.q1.at({k - 1, i}).gap_m);  // held: not the state now
            changes += r.x[k][i - 1] - r.x[k][i] != t.gap_m;
          }
        }
      CHECK(changes > 0);  // the true gap did move while the reading was held
    }
  }
}

TEST_CASE("radar: a period of h is the radar of every step, bit for bit", "[channel][radar]") {
  Scenario every = small();
  every.sensors.gap_noise_m = 0.4;
  Scenario period_h = every;
  period_h.sensors.period_s = every.h_s;
  const Seen a = run(every, 3), b = run(period_h, 3);
  REQUIRE(a.q1.size() == b.q1.size());
  for (const auto& [key, t] : a.q1) {
    CHECK(b.q1.at(key).gap_m == t.gap_m);
    CHECK(b.q1.at(key).rel_speed_mps == t.rel_speed_mps);
  }
  CHECK(a.x == b.x);
}

TEST_CASE("radar: sensors.period must be a whole multiple of h, at most T, and finite",
          "[channel][radar]") {
  struct Bad {
    double period;
    std::vector<const char*> words;
  };
  for (const Bad& b :
       std::vector<Bad>{{-0.01, {"sensors.period = -0.01", ">= 0"}},
                        {0.015, {"sensors.period = 0.015", "multiple of h"}},
                        {0.0333, {"sensors.period = 0.0333", "multiple of h"}},
                        {60, {"sensors.period = 60", "at most T"}},
                        {std::numeric_limits<double>::infinity(), {"sensors.period", "finite"}},
                        {std::nan(""), {"sensors.period", "finite"}}}) {
    Experiment e;
    e.scenario.sensors.period_s = b.period;
    INFO("period " << b.period);
    try {
      validate(e, "test");
      FAIL("accepted");
    } catch (const FieldError& err) {
      CHECK(err.field() == "sensors.period");
      for (const char* w : b.words) CHECK_THAT(err.what(), Catch::Contains(w));
    }
  }
  for (const double ok : {0.0, 0.01, 0.05, 0.07, 1.0, 50.0}) {
    Experiment e;
    e.scenario.sensors.period_s = ok;
    CHECK_NOTHROW(validate(e, "test"));
  }
}
