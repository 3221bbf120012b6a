#pragma once
//! The connectivity stage (docs/MODEL.md, "Mixed platoons"): which followers send and receive V2V
//! messages. A term of follower i about vehicle j = i - q uses V2V only when both are connected
//! (the leader always is): otherwise a q >= 2 term is dropped and a q = 1 term loses its ka part
//! (radar-only ACC). At identity (every follower connected) every link is up.

#include <vector>

#include "core/inline.h"
#include "model/channel/stage_field.h"
#include "model/validate.h"

namespace platoon {

struct ConnectivityStage {
  //! The stage's constants for one batch.
  struct Params {
    bool mixed = false;  //!< some follower may be unconnected in some sample
    bool identity() const { return !mixed; }
  };
  static Params make(const Scenario& s) { return {s.vehicles.mixed()}; }

  //! Reference and lane code: whether the link j -> i is up (connectivity as 1/0 or bools).
  template <class V>
  static PLATOON_INLINE bool linked(V receiver, V sender) {
    return (receiver != V{}) & (sender != V{});
  }

  //! Its registry entries: vehicles.connected and the fields of its modes.
  static std::vector<StageField> fields() {
    StageField list;
    list.key = "vehicles.connected_list", list.flag = "connected-list";
    list.column = "vehicles_connected_list";
    list.kind = StageFieldKind::integer_list;
    list.help = "list: positions 1..N of the connected followers (a set: read sorted)";
    list.list_min = 1, list.list_max = kMaxFollowers;
    list.list = [](Scenario& s) -> std::vector<int>& { return s.vehicles.connected_list; };
    return {stage_choice(
                "vehicles.connected", "connected", "vehicles_connected",
                "which followers are connected: all, a list of positions, or each with "
                "probability penetration",
                {"all", "list", "penetration"},
                [](const Scenario& s) { return static_cast<int>(s.vehicles.connected); },
                [](Scenario& s, int x) { s.vehicles.connected = static_cast<Connectivity>(x); }),
            in_mode(std::move(list), "vehicles.connected", "list"),
            in_mode(stage_number(
                        "vehicles.penetration", "penetration", "vehicles_penetration", "1",
                        "penetration: probability that a follower is connected",
                        [](Scenario& s) -> double& { return s.vehicles.penetration; },
                        StageRange::probability),
                    "vehicles.connected", "penetration")};
  }
};

}  // namespace platoon
