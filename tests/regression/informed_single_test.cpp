// Statistical validation of `precision: single` on the measured feeds (the step body,
// kernel/step_body.inc, in float and gap form) against the double kernel, with a fixed seed,
// as tests/regression/single_precision_test.cpp does for the ideal feed. Every informed mode the
// float body runs (loss, bursty loss, beacons, latency, degrade and compensation, radar noise, a
// radar period, mixed platoons by penetration and by list, a range of lags, the exact integrator,
// the options, everything at once), r = 1, 2, 3, two leader decelerations, n = 1500 samples each,
// d = 4 m, T = 15 s (the collisions happen well before). At every point:
//  - P and N (the collision probability and count) within 4 standard errors of the paired
//    difference (single - double, sample by sample): a systematic flip of k samples in one
//    direction gives |z| ~ sqrt(k);
//  - S (the severity) within 4 of the larger of the two standard errors (the paired spread of
//    impact speeds is rounding, ~1e-6 m/s, and means nothing: see single_precision_test.cpp);
// and over each mode the same per-link collision flags on at least 99.5 % of the samples. The
// radar noise is the same float normals in both; a loss decision differs only where the uniform
// falls within 2^-24 of the probability (float uniforms have 24 bits), so the samples that differ
// are the near-misses, as on the fast path.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "core/parallel.h"
#include "kernel/batch_kernel.h"
#include "regression/precision_comparison.h"

using namespace platoon;
using platoon::testing::compare_precisions;
using PointResult = platoon::testing::PrecisionComparison;

namespace {

struct Mode {
  std::string name;
  void (*set)(Scenario&);
};

const Mode kModes[] = {
    {"bernoulli 0.3",
     [](Scenario& s) {
       s.comms.loss = LossModel::bernoulli;
       s.comms.loss_p = 0.3;
     }},
    {"gilbert_elliott, degrade 0.1",
     [](Scenario& s) {
       s.comms.loss = LossModel::gilbert_elliott;
       s.comms.p_gb = 0.1;
       s.comms.p_bg = 0.3;
       s.comms.e_good = 0.02;
       s.comms.e_bad = 0.9;
       s.comms.on_loss = OnLoss::degrade;
       s.comms.max_age_s = 0.1;
     }},
    {"beacon 0.1", [](Scenario& s) { s.comms.beacon_s = 0.1; }},
    {"latency 0.05", [](Scenario& s) { s.comms.latency_s = 0.05; }},
    {"beacon 0.1 latency 0.15 degrade kinematic",
     [](Scenario& s) {
       s.comms.beacon_s = 0.1;
       s.comms.latency_s = 0.15;
       s.comms.on_loss = OnLoss::degrade;
       s.comms.max_age_s = 0.2;
       s.comms.compensation = Compensation::kinematic;
     }},
    {"noise 0.3 m, 0.2 m/s",
     [](Scenario& s) {
       s.sensors.gap_noise_m = 0.3;
       s.sensors.rel_speed_noise_mps = 0.2;
     }},
    {"radar period 0.05, noise",
     [](Scenario& s) {
       s.sensors.period_s = 0.05;
       s.sensors.gap_noise_m = 0.3;
       s.sensors.rel_speed_noise_mps = 0.2;
     }},
    {"radar period 0.07", [](Scenario& s) { s.sensors.period_s = 0.07; }},
    {"penetration 0.6",
     [](Scenario& s) {
       s.vehicles.connected = Connectivity::penetration;
       s.vehicles.penetration = 0.6;
     }},
    {"list",
     [](Scenario& s) {
       s.vehicles.connected = Connectivity::list;
       s.vehicles.connected_list = {1, 2, 4, 5, 7, 9};
     }},
    {"tau uniform [0.2, 0.6]",
     [](Scenario& s) {
       s.vehicles.lag = LagModel::uniform;
       s.vehicles.tau_min_s = 0.2;
       s.vehicles.tau_max_s = 0.6;
     }},
    {"tau uniform, exact integrator, stop at rest, leader lag",
     [](Scenario& s) {
       s.vehicles.lag = LagModel::uniform;
       s.vehicles.tau_min_s = 0.1;
       s.vehicles.tau_max_s = 0.5;
       s.options.integrator = Integrator::exact;
       s.options.followers_stop_at_rest = true;
       s.options.leader_lag = true;
     }},
    {"everything",
     [](Scenario& s) {
       s.comms.loss = LossModel::gilbert_elliott;
       s.comms.p_gb = 0.1;
       s.comms.p_bg = 0.4;
       s.comms.on_loss = OnLoss::degrade;
       s.comms.max_age_s = 0.2;
       s.comms.compensation = Compensation::kinematic;
       s.comms.beacon_s = 0.02;
       s.comms.latency_s = 0.06;
       s.sensors.gap_noise_m = 0.2;
       s.sensors.rel_speed_noise_mps = 0.1;
       s.sensors.period_s = 0.03;
       s.vehicles.lag = LagModel::uniform;
       s.vehicles.tau_min_s = 0.3;
       s.vehicles.tau_max_s = 0.5;
       s.vehicles.connected = Connectivity::penetration;
       s.vehicles.penetration = 0.7;
       s.options.integrator = Integrator::exact;
     }},
};

struct Point {
  std::size_t mode;
  Scenario scenario;
  double D0;
};

}  // namespace

TEST_CASE("single precision on the informed path agrees with double in every mode",
          "[regression][single][informed]") {
  const int samples = 1500;
  const std::size_t modes = std::size(kModes);
  std::vector<Point> points;
  for (std::size_t m = 0; m < modes; ++m)
    for (int r = 1; r <= 3; ++r)
      for (double D0 : {5.25, 8.75}) {
        Scenario s;
        s.d_m = 4;
        s.T_s = 15;
        s.r = r;
        kModes[m].set(s);
        Scenario single = s;
        single.precision = Precision::single_precision;
        INFO(kModes[m].name);
        REQUIRE(BatchKernel(s, D0, 1, 8).informed());
        REQUIRE(BatchKernel(single, D0, 1, 8).informed());  // the float twin, not the fast path
        points.push_back({m, s, D0});
      }
  std::vector<PointResult> results(points.size());
  parallel_for(static_cast<std::int64_t>(points.size()), 0, [&](std::int64_t i) {
    results[i] = compare_precisions(points[i].scenario, points[i].D0, samples);
  });

  const double n = samples;
  std::vector<long> agree(modes, 0), total(modes, 0);
  double worst_paired_z[2] = {0, 0}, worst_s_z = 0, collisions = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const PointResult& r = results[i];
    agree[points[i].mode] += r.agree;
    total[points[i].mode] += samples;
    collisions += r.dbl[1].sum;
    INFO(kModes[points[i].mode].name << ", r = " << points[i].scenario.r
                                     << ", D0 = " << points[i].D0 << ": agreeing samples "
                                     << r.agree << " / " << samples);
    for (int m = 0; m < 2; ++m) {  // P, N: paired
      const double delta = r.diff[m].mean(n), se = r.diff[m].se(n);
      INFO((m == 0 ? "P" : "N") << ": single - double = " << delta << ", paired se " << se);
      CHECK(std::abs(delta) <= 4 * se);  // se = 0 only when every sample agrees, then delta = 0
      if (se > 0) worst_paired_z[m] = std::max(worst_paired_z[m], std::abs(delta) / se);
    }
    const double delta_s = r.sgl[2].mean(n) - r.dbl[2].mean(n);
    const double se_s = std::max(r.sgl[2].se(n), r.dbl[2].se(n));
    INFO("S: single - double = " << delta_s << ", larger single se " << se_s);
    CHECK(std::abs(delta_s) <= 4 * se_s);
    if (se_s > 0) worst_s_z = std::max(worst_s_z, std::abs(delta_s) / se_s);
  }
  // The points must collide often enough for the comparison to mean something.
  CHECK(collisions > 0.1 * n * static_cast<double>(points.size()));
  double worst_rate = 1;
  for (std::size_t m = 0; m < modes; ++m) {
    const double rate = static_cast<double>(agree[m]) / static_cast<double>(total[m]);
    INFO(kModes[m].name << ": collision sets agree on " << agree[m] << " / " << total[m]);
    CHECK(rate >= 0.995);
    worst_rate = std::min(worst_rate, rate);
  }
  std::cout << "informed single vs double: " << points.size() << " points, worst agreement "
            << worst_rate << ", worst |z|: P " << worst_paired_z[0] << ", N " << worst_paired_z[1]
            << " (paired se), S " << worst_s_z << " (larger single se)\n";
}
