#pragma once
//! JSON adapters of the Experiment (model/scenario.h): the one input format of `platoon run`,
//! of --config files and of the experiments a sweep expands into.
//!
//! The keys are the registry's (io/field_registry.h; `platoon run --list-fields` prints them):
//! followers, coordination, r, tau, tau0, ka, kv, kp, hw, d, v0, T, h, D0 (a number or a list),
//! samples, seed, precision,
//! pmf {shape: "normal" (lower, upper, count, mean, sigma) | "uniform" (lower, upper, count) |
//!      "table" (values, probabilities)},
//! options {integrator, followers_stop_at_rest, leader_lag},
//! comms {beacon, latency, loss, loss_p, p_gb, p_bg, e_good, e_bad, on_loss, max_age,
//! compensation}, sensors {gap_noise, rel_speed_noise}, vehicles {tau, tau_min, tau_max, connected,
//! connected_list, penetration}; a top-level "_doc" object (what --dump-default adds) is ignored.
//! Missing keys take the struct's defaults; unknown keys, wrong types, integers outside their
//! range and malformed text throw ValidationError naming the file, the field (a dotted path like
//! `pmf.sigma`), the value and what is allowed. Rules between fields are model/validate.h's job.

#include <nlohmann/json.hpp>
#include <string>

#include "io/json_text.h"
#include "model/scenario.h"

namespace platoon {

struct FieldSpec;

//! Reads an experiment from a JSON object; `where` names its origin (a file name) in errors.
Experiment experiment_from_json(const nlohmann::json& j, const std::string& where);

//! The top-level key of the field descriptions that --dump-default adds and readers ignore.
inline constexpr const char* kDocKey = "_doc";

//! Reads the registry's fields of one object into `e`: `group` is "" for the top level (which also
//! reads the nested groups), else "pmf", "options", "comms", ...; `path` names the object in
//! errors.
void read_field_group(const nlohmann::json& j, const std::string& where, const std::string& group,
                      const std::string& path, Experiment& e);

//! The canonical JSON of an experiment: every field (the pmf's fields for its shape), keys in a
//! fixed (sorted) order, D0 always a list, so `experiment_to_json(e).dump()` can be hashed as an
//! id.
nlohmann::json experiment_to_json(const Experiment& e);

//! Why field f, absent from `e` (FieldSpec::is_present false: pmf.sigma with shape "table", a
//! truck's lag without trucks), is refused wherever it is given: "pmf.sigma is not used by pmf
//! shape "table": it is used with pmf.shape = normal; pmf shape "table" takes pmf.values, ...".
//! One text for a config, a flag, a sweep's base and an axis (issue 36: one check per field).
std::string unused_field_detail(const FieldSpec& f, const Experiment& e);

//! The same fields with the values the experiment holds, the ones it does not use included (ka
//! under coordination none, a beacon of one step): not a canonical form. A sweep's base is kept
//! so, since an axis may make such a field used (coordination cacc) and each job is validated
//! and made canonical with the axes' values in: the base's value then reaches the job, and a bad
//! one is refused there as a flag or a config refuses it (issue 36).
nlohmann::json experiment_held_json(const Experiment& e);

//! experiment_to_json(e) plus "_doc": {key path: "unit - help"} for every field (--dump-default).
nlohmann::json experiment_json_with_docs(const Experiment& e);

//! experiment_to_json(e).dump(): the whole experiment as text (what results echo).
std::string canonical_experiment_text(const Experiment& e);

//! The experiment's identity: experiment_to_json(e) without every key whose value equals the
//! default experiment's (recursively in nested objects; an object left empty is dropped). It is
//! itself an input that reads back to the same experiment, so two experiments have the same
//! identity only if they are the same; and a field added later with a default leaves the identity
//! of every existing experiment unchanged (the job ids of the paper's sweeps are pinned by a test).
nlohmann::json experiment_identity_json(const Experiment& e);

//! What a cache unit is keyed by: experiment_identity_json(e) without "samples" and "D0", so that
//! raising n or adding a D0 reuses every sample already computed.
nlohmann::json unit_identity_json(const Experiment& e);

//! Parses JSON text (within `limits`) and reads the experiment; malformed JSON and bad fields are
//! reported with `where:line:column` (line and column counted from 1).
Experiment parse_experiment_text(const std::string& text, const std::string& where,
                                 const JsonLimits& limits = {});

}  // namespace platoon
