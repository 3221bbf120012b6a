// model/information_channel.h by hand: latency, beacons, hold and degrade on scripted losses,
// compensation, the steady past, total loss as a radar-only platoon, unconnected vehicles.
#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <vector>

#include "kernel/reference.h"
#include "model/radar_noise.h"

using namespace platoon;

namespace {

//! A short platoon far apart (no collisions), with its true trajectory and what the law read.
struct Run {
  std::vector<std::vector<double>> x, v, a;  //!< [k][vehicle], k = 0..K
  std::map<std::pair<std::int64_t, std::pair<int, int>>, MeasuredTerm> seen;  //!< (k, (i, q))
  SampleOutcome out;

  const MeasuredTerm& at(std::int64_t k, int i, int q) const { return seen.at({k, {i, q}}); }
};

Scenario small(int followers, int r) {
  Scenario s;
  s.followers = followers;
  s.r = r;
  s.d_m = 30;
  s.T_s = 1.0;
  return s;
}

Run run(const Scenario& s, std::vector<FollowerParams> f = {}, LossOverride lost = {},
        std::uint64_t sample = 0) {
  if (f.empty())
    f.assign(static_cast<std::size_t>(s.followers), FollowerParams{8.0, s.tau_s, true});
  Run r;
  // The state at step 0, as the reference sets it up.
  std::vector<double> x0(s.followers + 1), v0(s.followers + 1, s.v0_mps), a0(s.followers + 1, 0.0);
  for (int i = 0; i <= s.followers; ++i) x0[i] = -i * (s.d_m + s.hw_s * s.v0_mps);
  a0[0] = -7.0;
  r.x.push_back(x0);
  r.v.push_back(v0);
  r.a.push_back(a0);
  ReferenceHooks hooks;
  hooks.observer = [&](std::int64_t, const auto& x, const auto& v, const auto& a) {
    r.x.push_back(x);
    r.v.push_back(v);
    r.a.push_back(a);
  };
  hooks.measured = [&](std::int64_t k, int i, int q, const MeasuredTerm& t) {
    r.seen[{k, {i, q}}] = t;
  };
  hooks.lost = std::move(lost);
  r.out = reference_run(s, 7.0, f, 3, sample, hooks);
  return r;
}

}  // namespace

TEST_CASE("a latency of L steps: the law reads the predecessor's a of L steps ago", "[channel]") {
  Scenario s = small(2, 2);
  s.comms.latency_s = 0.05;  // 5 steps
  const Run r = run(s);
  for (std::int64_t k = 0; k < 100; ++k) {
    INFO("step " << k);
    // q = 1: radar now, acceleration by V2V 5 steps late (0 before t = 0: the steady past).
    const MeasuredTerm& t1 = r.at(k, 1, 1);
    CHECK(t1.gap_m == r.x[k][0] - r.x[k][1]);
    CHECK(t1.rel_speed_mps == r.v[k][0] - r.v[k][1]);
    CHECK(t1.a_pred_mps2 == (k >= 5 ? r.a[k - 5][0] : 0.0));
    CHECK(t1.available);
    CHECK(t1.accel_available);
    // q = 2 (follower 2 hears the leader): everything 5 steps late.
    const MeasuredTerm& t2 = r.at(k, 2, 2);
    const double x_sent =
        k >= 5 ? r.x[k - 5][0] : r.x[0][0] + s.v0_mps * (static_cast<double>(k - 5) * s.h_s);
    const double v_sent = k >= 5 ? r.v[k - 5][0] : s.v0_mps;
    CHECK(t2.gap_m == x_sent - r.x[k][2]);
    CHECK(t2.rel_speed_mps == v_sent - r.v[k][2]);
    CHECK(t2.a_pred_mps2 == (k >= 5 ? r.a[k - 5][0] : 0.0));
  }
}

TEST_CASE("beacons every B steps: the newest beacon received, held between beacons", "[channel]") {
  Scenario s = small(1, 1);
  s.comms.beacon_s = 0.03;   // B = 3
  s.comms.latency_s = 0.02;  // L = 2
  const Run r = run(s);
  for (std::int64_t k = 0; k < 100; ++k) {
    // The newest message m with m B + L <= k, sent at m B.
    const std::int64_t m = (k - 2) >= 0 ? (k - 2) / 3 : -1;
    INFO("step " << k << " message " << m);
    CHECK(r.at(k, 1, 1).a_pred_mps2 == (m >= 0 ? r.a[m * 3][0] : 0.0));
  }
}

TEST_CASE("hold and degrade on a scripted loss pattern", "[channel]") {
  Scenario s = small(2, 2);
  // Messages 3, 4, 5 and 6 (sent at those steps) lost on both links to follower 2, and 4 on the
  // link 0 -> 1.
  const LossOverride lost = [](int i, int, std::int64_t m) {
    return (i == 2 && m >= 3 && m <= 6) || (i == 1 && m == 4);
  };
  s.comms.on_loss = OnLoss::hold;
  const Run hold = run(s, {}, lost);
  for (std::int64_t k = 3; k <= 6; ++k) {
    INFO("step " << k);
    CHECK(hold.at(k, 2, 1).a_pred_mps2 == hold.a[2][1]);  // held since step 2
    CHECK(hold.at(k, 2, 2).gap_m == hold.x[2][0] - hold.x[k][2]);
    CHECK(hold.at(k, 2, 2).available);
  }
  CHECK(hold.at(7, 2, 1).a_pred_mps2 == hold.a[7][1]);
  CHECK(hold.at(4, 1, 1).a_pred_mps2 == hold.a[3][0]);

  s.comms.on_loss = OnLoss::degrade;
  s.comms.max_age_s = 0.02;  // 2 steps
  const Run degrade = run(s, {}, lost);
  for (std::int64_t k = 3; k <= 7; ++k) {
    INFO("step " << k);
    const bool fresh = k - 2 <= 2 || k == 7;  // the message of step 2 serves steps 3 and 4
    CHECK(degrade.at(k, 2, 1).available);     // the radar still gives gap and speed
    CHECK(degrade.at(k, 2, 1).accel_available == fresh);
    CHECK(degrade.at(k, 2, 1).a_pred_mps2 ==
          (fresh ? (k == 7 ? degrade.a[7][1] : degrade.a[2][1]) : 0.0));
    CHECK(degrade.at(k, 2, 2).available == fresh);
  }
  CHECK(degrade.at(4, 1, 1).accel_available);  // age 1 <= 2
  // Until step 3 both runs are the same platoon; from then on follower 2 knows less with degrade.
  CHECK(degrade.x[3] == hold.x[3]);
  CHECK(degrade.a[6][2] != hold.a[6][2]);
}

TEST_CASE("compensation kinematic advances a held message by its age", "[channel]") {
  Scenario s = small(2, 2);
  s.comms.latency_s = 0.1;  // 10 steps
  s.comms.compensation = Compensation::kinematic;
  const Run r = run(s);
  for (std::int64_t k = 10; k < 100; k += 7) {
    const double age = 10 * s.h_s;
    const double x = r.x[k - 10][0], v = r.v[k - 10][0], a = r.a[k - 10][0];
    const MeasuredTerm& t = r.at(k, 2, 2);
    INFO("step " << k);
    CHECK(t.gap_m == (x + v * age + 0.5 * a * age * age) - r.x[k][2]);
    CHECK(t.rel_speed_mps == (v + a * age) - r.v[k][2]);
    CHECK(t.a_pred_mps2 == a);
    // q = 1: the radar's gap and speed, the acceleration as received.
    CHECK(r.at(k, 1, 1).gap_m == r.x[k][0] - r.x[k][1]);
    CHECK(r.at(k, 1, 1).a_pred_mps2 == a);
  }
}

TEST_CASE("messages sent before t = 0 are never lost: total loss holds the steady past",
          "[channel]") {
  Scenario s = small(2, 2);
  s.comms.latency_s = 0.2;  // 20 steps: messages of steps -20 .. -1 arrive at steps 0 .. 19
  s.comms.loss = LossModel::bernoulli;
  s.comms.loss_p = 1;
  const Run r = run(s);
  for (std::int64_t k = 0; k < 100; ++k) {
    const std::int64_t sent = std::min<std::int64_t>(k - 20, -1);
    const double x_sent = r.x[0][0] + s.v0_mps * (static_cast<double>(sent) * s.h_s);
    INFO("step " << k);
    CHECK(r.at(k, 2, 2).gap_m == x_sent - r.x[k][2]);
    CHECK(r.at(k, 2, 2).rel_speed_mps == s.v0_mps - r.v[k][2]);
    CHECK(r.at(k, 2, 2).a_pred_mps2 == 0.0);
  }
}

TEST_CASE("total loss with degrade and max_age 0 is the radar-only platoon", "[channel]") {
  for (int r = 1; r <= 3; ++r) {
    Scenario lossy;
    lossy.r = r;
    lossy.d_m = 2;
    lossy.T_s = 20;
    lossy.comms.loss = LossModel::bernoulli;
    lossy.comms.loss_p = 1;
    lossy.comms.on_loss = OnLoss::degrade;
    lossy.comms.max_age_s = 0;
    Scenario radar_only;
    radar_only.r = r;
    radar_only.d_m = 2;
    radar_only.T_s = 20;
    radar_only.vehicles.connected =
        Connectivity::list;  // nobody listed: every follower unconnected
    const Pmf pmf(lossy.decel);
    int collisions = 0;
    for (std::uint64_t sample = 0; sample < 40; ++sample) {
      const SampleOutcome a = reference_sample(lossy, pmf, 8.25, 5, sample);
      const SampleOutcome b = reference_sample(radar_only, pmf, 8.25, 5, sample);
      INFO("r = " << r << " sample " << sample);
      REQUIRE(a.collided == b.collided);
      REQUIRE(a.rv_mps == b.rv_mps);  // bit for bit
      REQUIRE(a.collision_step == b.collision_step);
      collisions += a.collisions();
    }
    CHECK(collisions > 0);
  }
}

TEST_CASE("a follower behind an unconnected vehicle, and an unconnected follower", "[channel]") {
  Scenario s = small(3, 2);
  std::vector<FollowerParams> f(3, FollowerParams{8.0, s.tau_s, true});
  f[1].connected = false;  // follower 2
  const Run r = run(s, f);
  for (std::int64_t k = 0; k < 100; k += 9) {
    INFO("step " << k);
    // Follower 1 behind the leader: the full CACC term.
    CHECK(r.at(k, 1, 1).accel_available);
    // Follower 2, unconnected: radar-only ACC on q = 1, nothing from the leader.
    CHECK(r.at(k, 2, 1).available);
    CHECK_FALSE(r.at(k, 2, 1).accel_available);
    CHECK(r.at(k, 2, 1).a_pred_mps2 == 0.0);
    CHECK_FALSE(r.at(k, 2, 2).available);
    // Follower 3 behind it: radar on q = 1 without its ka part, V2V from follower 1 on q = 2.
    CHECK(r.at(k, 3, 1).available);
    CHECK_FALSE(r.at(k, 3, 1).accel_available);
    CHECK(r.at(k, 3, 1).gap_m == r.x[k][2] - r.x[k][3]);
    CHECK(r.at(k, 3, 2).available);
    CHECK(r.at(k, 3, 2).gap_m == r.x[k][1] - r.x[k][3]);
    CHECK(r.at(k, 3, 2).a_pred_mps2 == r.a[k][1]);
  }
}

TEST_CASE("radar noise is added to the gap and relative speed of q = 1 only", "[channel]") {
  Scenario s = small(2, 2);
  s.sensors.gap_noise_m = 0.5;
  s.sensors.rel_speed_noise_mps = 0.2;
  const Run r = run(s, {}, {}, 12);
  for (std::int64_t k = 0; k < 100; k += 11) {
    const RadarNoise n = radar_noise(s.sensors, 3, 12, 2, k);
    INFO("step " << k);
    CHECK(n.gap_m != 0.0);
    CHECK(r.at(k, 2, 1).gap_m == (r.x[k][1] - r.x[k][2]) + n.gap_m);
    CHECK(r.at(k, 2, 1).rel_speed_mps == (r.v[k][1] - r.v[k][2]) + n.rel_speed_mps);
    CHECK(r.at(k, 2, 2).gap_m == r.x[k][0] - r.x[k][2]);
  }
}
