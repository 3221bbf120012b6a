#pragma once
//! `platoon sweep FILE --seed N --set key=value` (issue 35): changes to a sweep file made on the
//! command line, applied to its JSON before it is read, so that the changed sweep is the sweep a
//! file saying so would be: the same checks, jobs, job ids and results.
//!
//! A key is a field of the experiment (a dotted path such as d, pmf.sigma or comms.mean_loss, or a
//! second spelling: set in the base), "seed" or "samples" (the sweep's own, which override the
//! base's), or a path into the sweep's "precision" or "threshold" target ("threshold.p0"). A field
//! an axis or group varies cannot be set (the axis would override it). The value is JSON (3, 0.5,
//! true, [1, 2], "text"); a value that is not JSON is taken as a string (--set
//! comms.loss=bernoulli).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace platoon {

struct SweepOverride {
  std::string key;       //!< the dotted path
  nlohmann::json value;  //!< as JSON
  std::string origin;    //!< "--set d=3" or "--seed 7", for messages
};

//! "key=value" of --set; a text without '=' or with an empty key is refused (FieldError "set").
SweepOverride parse_set_override(const std::string& text);

//! The --seed value as an override of the sweep's "seed" (a whole number in 0..2^64 - 1).
SweepOverride seed_override(const std::string& text);

//! The sweep file's JSON with the overrides applied, in order; a key that names nothing is refused
//! with the nearest name (a field or a field's last component: "sigma" -> pmf.sigma), as is a key
//! an axis or group varies, and a field value of the wrong kind or range (FieldError naming the
//! override). `where` names the file.
nlohmann::json apply_sweep_overrides(nlohmann::json sweep,
                                     const std::vector<SweepOverride>& overrides,
                                     const std::string& where);

}  // namespace platoon
