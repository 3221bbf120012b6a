#pragma once
//! The hold-or-degrade stage (docs/MODEL.md, `on_loss`): what the law does with an old message.
//! `hold` uses the newest message received, however old; `degrade` drops a term whose newest
//! message is older than max_age (for q = 1 only its ka a_{i-1} part). At identity (hold, or
//! messages that are never old: delivery.h) every message is used.

#include <cstdint>
#include <vector>

#include "core/inline.h"
#include "model/channel/delivery.h"

namespace platoon {

struct HoldStage {
  //! The stage's constants for one batch.
  struct Params {
    bool degrade = false;
    std::int64_t max_age_steps = 0;  //!< floor(max_age / h)
    bool direct = true;              //!< messages are never old (delivery.h)
    bool identity() const { return !degrade || direct; }
  };
  static Params make(const Scenario& s) {
    return {s.comms.on_loss == OnLoss::degrade, s.max_age_steps(), messages_direct(s)};
  }

  //! Whether a message of this age (in steps) is used: always with hold, iff age <= max_age with
  //! degrade. Reference and lane code alike (age and max_age as doubles in the lanes; `|` so that
  //! it is a select, not a branch).
  template <class V>
  static PLATOON_INLINE bool usable(bool degrade, V age_steps, V max_age_steps) {
    return !degrade | (age_steps <= max_age_steps);
  }

  //! Its registry entries: comms.on_loss and comms.max_age (written as their defaults where
  //! messages are never old).
  static std::vector<StageField> fields() {
    const auto moot = [](const Scenario& s) { return messages_direct(s); };
    StageField on_loss = stage_choice(
        "comms.on_loss", "on-loss", "comms_on_loss",
        "hold: use the newest message; degrade: drop a term older than max_age",
        {"hold", "degrade"}, [](const Scenario& s) { return static_cast<int>(s.comms.on_loss); },
        [](Scenario& s, int x) { s.comms.on_loss = static_cast<OnLoss>(x); });
    on_loss.moot = moot;
    StageField max_age = in_mode(
        stage_number(
            "comms.max_age", "max-age", "comms_max_age", "s",
            "degrade: a message older than this is not used",
            [](Scenario& s) -> double& { return s.comms.max_age_s; }, StageRange::non_negative),
        "comms.on_loss", "degrade");
    max_age.moot = moot;
    return {on_loss, max_age};
  }
};

}  // namespace platoon
