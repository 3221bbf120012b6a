#pragma once
//! The override stage: automatic emergency braking (docs/MODEL.md, "How vehicles brake"). At step
//! k a follower not yet triggered reads its radar gap g = x_{i-1} - x_i and closing speed
//! c = v_i - v_{i-1} (the readings its law uses: with noise and a radar period where set) and is
//! triggered when c > 0 and g < ttc c. From that step on (latched) its command is -D_i, which goes
//! through its dead time and lag like any command, and once its speed would cross 0 it stays at
//! rest (v = a = 0) for good. Without coordination there is no command to override: AEB is moot.
//! At identity (ttc = 0) nothing is overridden.

#include <vector>

#include "core/inline.h"
#include "model/channel/stage_field.h"

namespace platoon {

struct AebStage {
  //! The stage's constants for one batch.
  struct Params {
    double ttc_s = 0;  //!< the threshold (0: off)
    bool on() const { return ttc_s > 0; }
    bool identity() const { return !on(); }
    bool operator==(const Params&) const = default;
  };
  static Params make(const Scenario& s) {
    return {s.coordination == Coordination::cacc ? s.brakes.aeb_ttc_s : 0.0};
  }

  //! Reference and lane code: whether a reading triggers, from the gap and the relative speed
  //! rel = v_{i-1} - v_i the radar gives (so c = -rel), as a bool or a lane mask.
  template <class V, class S>
  static PLATOON_INLINE auto triggers(S ttc, V gap, V rel) {
    const V closing = V{} - rel;
    return (closing > V{}) & (gap < closing * ttc);
  }
  //! Reference and lane code: the command of a follower (triggered or not): -D_i once triggered.
  template <class V, class M>
  static PLATOON_INLINE V command(M triggered, V command, V D) {
    return triggered ? V{} - D : command;
  }

  //! Lane code: a triggered follower at rest stays where it is (x: its position, or 0 where xn
  //! is a displacement), and one whose speed would turn negative stops (v = a = 0), whatever its
  //! command; after the lag's step, before freezing (the reference's order).
  template <class V, class M>
  static PLATOON_INLINE void rest(M triggered, V x, V v, V& xn, V& vn, V& an) {
    const V zero{};
    const auto at_rest = triggered & (v <= zero);
    const auto stops = at_rest | (triggered & (vn < zero));
    xn = at_rest ? x : xn;
    vn = stops ? zero : vn;
    an = stops ? zero : an;
  }

  //! Its registry entry: the threshold.
  static std::vector<StageField> fields() {
    StageField ttc = stage_number(
        "brakes.aeb_ttc", "aeb-ttc", "brakes_aeb_ttc", "s",
        "automatic emergency braking: a follower whose radar time-to-collision gap / closing "
        "speed falls below this brakes at -D_i to rest for good; 0 = off",
        [](Scenario& s) -> double& { return s.brakes.aeb_ttc_s; }, StageRange::non_negative);
    ttc.moot = [](const Scenario& s) { return s.coordination == Coordination::none; };
    ttc.blank_at_default = true;
    return {ttc};
  }
};

}  // namespace platoon
