#pragma once
//! The vehicle classes (docs/MODEL.md, "How vehicles brake"): a platoon may mix cars (the
//! scenario's own pmf, lag model and dead time) and trucks (TruckSpec: their own deceleration pmf,
//! lag and dead time). Which followers are trucks: a list of positions, or each follower
//! independently with probability `share`, a pure function of (seed, sample, vehicle) on its own
//! Philox stream (Stream::vehicle_class). A truck's D_i is drawn from the trucks' pmf with the same
//! uniform a car's would use (model/vehicle_draw.h), so with one class the D_i keep their values.
//! At identity (no trucks) the platoon is the paper's one class.

#include <cstdint>
#include <vector>

#include "core/rng.h"
#include "model/channel/stage_field.h"
#include "model/validate.h"

namespace platoon {

struct ClassStage {
  //! The stage's constants for one batch.
  struct Params {
    TruckMembers members = TruckMembers::none;
    double share = 0;
    std::vector<int> positions;
    PmfSpec decel;
    double tau_s = 0;
    //! Some follower may be a truck in some sample.
    bool mixed() const {
      return members == TruckMembers::share ? share > 0
                                            : members == TruckMembers::positions && !positions.empty();
    }
    bool identity() const { return !mixed(); }
    bool operator==(const Params&) const = default;
  };
  static Params make(const Scenario& s) {
    Params p;
    if (!s.trucks.present()) return p;
    p.members = s.trucks.members;
    p.share = s.trucks.share;
    p.positions = s.trucks.positions;
    p.decel = s.trucks.decel;
    p.tau_s = s.trucks.tau_s;
    return p;
  }

  //! Reference (and model/vehicle_draw.h, which both paths share): whether follower l is a truck in
  //! sample `sample`; `listed[l]` marks the positions.
  static bool is_truck(const Params& p, const std::vector<char>& listed, std::uint64_t seed,
                       std::uint64_t sample, int l) {
    switch (p.members) {
      case TruckMembers::none:
        return false;
      case TruckMembers::positions:
        return l < static_cast<int>(listed.size()) && listed[static_cast<std::size_t>(l)] != 0;
      case TruckMembers::share:
        return uniform01(seed, sample, static_cast<std::uint32_t>(l), Stream::vehicle_class) <
               p.share;
    }
    return false;
  }

  //! Its registry entries: which followers are trucks, and the trucks' lag and dead time (the
  //! trucks' pmf, trucks.pmf.*, is registered beside the cars' by io/field_registry.cpp). The
  //! trucks' own fields are part of an experiment only with trucks (`present`).
  static std::vector<StageField> fields() {
    StageField members = stage_choice(
        "trucks.members", "trucks", "trucks_members",
        "which followers are trucks: none, a list of positions, or each with probability "
        "trucks.share",
        {"none", "positions", "share"},
        [](const Scenario& s) { return static_cast<int>(s.trucks.members); },
        [](Scenario& s, int x) { s.trucks.members = static_cast<TruckMembers>(x); });
    StageField list;
    list.key = "trucks.positions", list.flag = "truck-positions";
    list.column = "trucks_positions";
    list.kind = StageFieldKind::integer_list;
    list.help = "positions: the positions 1..N of the trucks (a set: read sorted)";
    list.list_min = 1, list.list_max = kMaxFollowers;
    list.list = [](Scenario& s) -> std::vector<int>& { return s.trucks.positions; };
    StageField share = stage_number(
        "trucks.share", "truck-share", "trucks_share", "1",
        "share: the probability that a follower is a truck, per sample and follower",
        [](Scenario& s) -> double& { return s.trucks.share; }, StageRange::probability);
    StageField tau = stage_number(
        "trucks.tau", "truck-tau", "trucks_tau", "s", "the trucks' actuator lag",
        [](Scenario& s) -> double& { return s.trucks.tau_s; }, StageRange::any);
    StageField dead = stage_steps(
        "trucks.dead_time", "truck-dead-time", "trucks_dead_time",
        "the trucks' brake dead time, a multiple of h; 0 = none",
        [](Scenario& s) -> double& { return s.trucks.dead_time_s; }, "0 = none");
    for (StageField* f : {&tau, &dead}) {
      f->present = [](const Scenario& s) { return s.trucks.present(); };
      f->present_mode = "trucks.members";
    }
    std::vector<StageField> out{members, in_mode(std::move(list), "trucks.members", "positions"),
                                in_mode(std::move(share), "trucks.members", "share"), tau, dead};
    for (StageField& f : out) f.blank_at_default = true;
    return out;
  }
};

}  // namespace platoon
