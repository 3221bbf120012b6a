// model/channel/stages.h: each stage's own answer to "am I the identity?", the fast path as every
// stage at identity, and the stages' fields and modes as the registry and validation read them.
#include "model/channel/stages.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <functional>
#include <set>
#include <string>
#include <vector>

using namespace platoon;

namespace {

//! One change away from the defaults, and the stage it takes off identity (empty: none).
struct Change {
  std::string name;
  std::function<void(Scenario&)> set;
  std::string stage;
};

std::vector<std::string> off_identity(const ChannelStages& c) {
  std::vector<std::string> out;
  if (!c.radar.identity()) out.push_back("radar");
  if (!c.exchange.identity()) out.push_back("exchange");
  if (!c.latency.identity()) out.push_back("latency");
  if (!c.loss.identity()) out.push_back("loss");
  if (!c.hold.identity()) out.push_back("hold");
  if (!c.compensation.identity()) out.push_back("compensation");
  if (!c.connectivity.identity()) out.push_back("connectivity");
  return out;
}

}  // namespace

TEST_CASE("stages: every stage is the identity at the defaults", "[channel]") {
  const ChannelStages c = ChannelStages::make(Scenario{});
  CHECK(off_identity(c).empty());
  CHECK(c.identity());
  CHECK(c.messages_direct());
  CHECK(Scenario{}.ideal_information());
}

TEST_CASE(
    "stages: each change takes exactly its own stage off identity, and the fast path is "
    "every stage at identity",
    "[channel]") {
  const std::vector<Change> changes = {
      {"gap noise", [](Scenario& s) { s.sensors.gap_noise_m = 0.1; }, "radar"},
      {"speed noise", [](Scenario& s) { s.sensors.rel_speed_noise_mps = 0.1; }, "radar"},
      {"radar period 2h", [](Scenario& s) { s.sensors.period_s = 0.02; }, "radar"},
      {"radar period h", [](Scenario& s) { s.sensors.period_s = 0.01; }, ""},
      {"beacon 0.1", [](Scenario& s) { s.comms.beacon_s = 0.1; }, "exchange"},
      {"beacon h", [](Scenario& s) { s.comms.beacon_s = 0.01; }, ""},
      {"latency", [](Scenario& s) { s.comms.latency_s = 0.03; }, "latency"},
      {"bernoulli 0.2",
       [](Scenario& s) {
         s.comms.loss = LossModel::bernoulli;
         s.comms.loss_p = 0.2;
       },
       "loss"},
      {"bernoulli 0", [](Scenario& s) { s.comms.loss = LossModel::bernoulli; }, ""},
      {"gilbert_elliott",
       [](Scenario& s) {
         s.comms.loss = LossModel::gilbert_elliott;
         s.comms.p_gb = 0.1;
       },
       "loss"},
      // Downstream stages alone see only messages of age 0: identity whatever they say.
      {"degrade alone", [](Scenario& s) { s.comms.on_loss = OnLoss::degrade; }, ""},
      {"kinematic alone", [](Scenario& s) { s.comms.compensation = Compensation::kinematic; }, ""},
      {"penetration 0.5",
       [](Scenario& s) {
         s.vehicles.connected = Connectivity::penetration;
         s.vehicles.penetration = 0.5;
       },
       "connectivity"},
      {"penetration 1", [](Scenario& s) { s.vehicles.connected = Connectivity::penetration; }, ""},
      {"list",
       [](Scenario& s) {
         s.vehicles.connected = Connectivity::list;
         s.vehicles.connected_list = {1, 2, 3};
       },
       "connectivity"},
      {"uniform lags (not a channel stage)",
       [](Scenario& s) {
         s.vehicles.lag = LagModel::uniform;
         s.vehicles.tau_min_s = 0.2;
         s.vehicles.tau_max_s = 0.4;
       },
       ""},
  };
  for (const Change& ch : changes) {
    INFO(ch.name);
    Scenario s;
    ch.set(s);
    const ChannelStages c = ChannelStages::make(s);
    const std::vector<std::string> off = off_identity(c);
    if (ch.stage.empty()) {
      CHECK(off.empty());
    } else {
      REQUIRE(off.size() == 1);
      CHECK(off[0] == ch.stage);
    }
    CHECK(c.identity() == ch.stage.empty());
    CHECK(s.ideal_information() == ch.stage.empty());
    // Without coordination nobody listens: ideal whatever the stages say.
    s.coordination = Coordination::none;
    CHECK(s.ideal_information());
  }
}

TEST_CASE("stages: downstream stages leave identity only behind old messages", "[channel]") {
  for (const auto& set_upstream :
       std::vector<std::function<void(Scenario&)>>{[](Scenario& s) { s.comms.beacon_s = 0.1; },
                                                   [](Scenario& s) { s.comms.latency_s = 0.02; },
                                                   [](Scenario& s) {
                                                     s.comms.loss = LossModel::bernoulli;
                                                     s.comms.loss_p = 0.5;
                                                   }}) {
    Scenario s;
    set_upstream(s);
    CHECK_FALSE(ChannelStages::make(s).messages_direct());
    CHECK(ChannelStages::make(s).hold.identity());  // hold uses whatever arrived
    CHECK(ChannelStages::make(s).compensation.identity());
    s.comms.on_loss = OnLoss::degrade;
    CHECK_FALSE(ChannelStages::make(s).hold.identity());
    s.comms.compensation = Compensation::kinematic;
    CHECK_FALSE(ChannelStages::make(s).compensation.identity());
  }
}

TEST_CASE(
    "stages: every field once, each mode a choice of its stages, moot fields unchanged by "
    "their defaults",
    "[channel]") {
  std::set<std::string> keys, flags;
  const Scenario d;
  for (const StageField& f : channel_fields()) {
    INFO(f.key << " " << f.column);
    CHECK(!f.help.empty());
    if (f.kind == StageFieldKind::derived) {
      CHECK(f.derive);
      CHECK(f.key.empty());
      continue;
    }
    CHECK(keys.insert(f.key).second);
    CHECK(flags.insert(f.flag).second);
    if (f.kind == StageFieldKind::number) CHECK(f.number);
    if (f.kind == StageFieldKind::choice) CHECK(f.choices.size() >= 2);
    if (f.range == StageRange::multiple_of_h) CHECK(!f.zero_means.empty());
    if (!f.mode_key.empty()) {
      const StageField* mode = nullptr;
      for (const StageField& m : channel_fields())
        if (m.key == f.mode_key) mode = &m;
      REQUIRE(mode != nullptr);
      CHECK(mode->kind == StageFieldKind::choice);
      CHECK(std::count(mode->choices.begin(), mode->choices.end(), f.mode_value) == 1);
      // The defaults are in the first mode: a field of another mode is off by default.
      CHECK(choice_name(*mode, d) != f.mode_value);
    }
    if (f.moot) CHECK(f.moot(d));  // the defaults change nothing: written as they are
  }
  for (const char* k :
       {"comms.beacon", "comms.latency", "comms.loss", "comms.on_loss", "comms.compensation",
        "sensors.gap_noise", "sensors.period", "vehicles.connected"})
    CHECK(keys.count(k) == 1);
}
