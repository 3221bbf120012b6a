#pragma once
//! A sweep file, read and checked: a base experiment, the axes and lock-step groups to expand, the
//! derived outputs to make, and n and the seed. Format (docs/SWEEPS.md):
//!
//!   {"name": "paper_fig5-13", "description": "...",
//!    "base": {<an experiment, as `platoon run` reads it>},
//!    "axes": [{"field": "d", "values": [2, 4, 6]}, {"field": "D0", "values": [4.75, ...]}],
//!    "groups": [{"fields": ["r", "kv", "kp"], "values": [[1, 0.92, 0.03], [2, 0.5, 0.02]]}],
//!    "outputs": ["paper_figs_5_13"], "samples": 2000, "seed": 1,
//!    "figures": [{"name": "P_by_d", "x": "D0", "y": "p_collision", "color": "r", "facet": "d"}]}
//!
//! "samples" is a whole number in 1..2^40, "seed" one in 0..2^64 - 1 (both override the base's).
//! Optional "contrasts" (contrast_spec.h) and "precision" (precision_spec.h; it replaces
//! "samples": n is then chosen per (job, D0) up to precision.max_samples).
//! n is the same for every job: an axis or group over "samples" is an error (see cache_layout.h).
//!
//! Fields are dotted paths into the experiment ("pmf.sigma", "options.integrator"). D0 is special:
//! an axis over D0 does not multiply jobs, it sets the D0 list every job runs over (one job = one
//! experiment over a list of D0 values), so results are per job and D0. An optional "kind" is
//! "monte_carlo" (the default) or "stability" (Fig. 4's sweep, run by stability_sweep.h).

#include <cstdint>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sweep/spec/contrast_spec.h"
#include "sweep/spec/figure_spec.h"
#include "sweep/spec/precision_spec.h"
#include "sweep/spec/search_spec.h"
#include "sweep/spec/threshold_spec.h"

namespace platoon {

//! One dimension of the product: a single field (an axis) or fields varying together (a group).
struct SweepAxis {
  std::vector<std::string> fields;  //!< dotted paths, one for an axis
  std::vector<std::vector<nlohmann::json>>
      values;              //!< values[k][f]: the k-th point's value of fields[f]
  bool lock_step = false;  //!< true for a group
  std::string origin;      //!< "axes[1]" or "groups[0]", for messages
};

//! The derived outputs a sweep may ask for (besides table.csv and summary.json, always written).
const std::vector<std::string>& known_sweep_outputs();

struct SweepSpec {
  std::string where;  //!< the file it came from, for messages
  std::string name;   //!< results go to <results>/<name>/
  std::string description;
  std::string kind = "monte_carlo";
  //! The base experiment, every field with the value given (or its default), samples and seed
  //! applied; not canonical: fields it leaves unused keep their values (experiment_held_json).
  nlohmann::json base;
  std::vector<SweepAxis> axes;  //!< axes first, then groups; the first varies slowest
  std::optional<std::vector<double>> D0_mps2;  //!< from an axis over D0, else the base's list
  std::vector<std::string> outputs;
  std::vector<FigureSpec> figures;  //!< the "figures" list (sweep/spec/figure_spec.h)
  nlohmann::json source;            //!< the file's JSON as written, echoed in summary.json
  //! The file's text (sweep_from_text), to point errors found later at their line; may be null.
  std::shared_ptr<const std::string> text;
  //! "contrasts": paired comparisons of two jobs each (contrast_spec.h), resolved against the
  //! plan by resolve_contrasts (contrast.h).
  std::vector<ContrastSpec> contrasts;
  //! "precision": sample each (job, D0) until a target half-width (precision_target.h); then
  //! the sweep's n is precision.max_samples, a cap.
  std::optional<PrecisionSpec> precision;
  //! "threshold": sample each (job, D0) until the sequence of P excludes p0 (threshold_target.h);
  //! the sweep's n is then threshold.max_samples, a cap. Not with "precision".
  std::optional<ThresholdSpec> threshold;
  //! "search": design searches (search_spec.h), one answer per combination of the axes and D0
  //! each (search_sweep.h); the jobs of the plan are then the combinations, not run themselves.
  std::vector<SearchSpec> searches;

  //! Whether an output was asked for.
  bool wants(const std::string& output) const;
  //! The fields that vary across jobs (axis and group fields, D0 excluded), in axis order.
  std::vector<std::string> varying_fields() const;
};

//! "monte_carlo" or "stability": the file's "kind" (checked), before anything else is read.
std::string sweep_kind(const nlohmann::json& j, const std::string& where);

//! Reads and checks a Monte Carlo sweep; throws ValidationError (FieldError) naming the field and
//! `where`.
SweepSpec sweep_from_json(const nlohmann::json& j, const std::string& where);

//! Whether a sweep or figure name can be a file name: 1-100 of [A-Za-z0-9_.-], not starting
//! with '.' or '-'.
bool valid_file_name(const std::string& s);

//! Reads a sweep file (malformed JSON with line and column; field errors with their line).
SweepSpec load_sweep_file(const std::filesystem::path& file);

//! How messages name a sweep read from standard input (`platoon sweep -`).
inline constexpr const char* kStandardInputName = "(standard input)";

//! The same from the file's text, read once by the caller (`where` names it in messages; the
//! warning about a name that differs from the file's is left out for standard input).
SweepSpec sweep_from_text(const std::string& text, const std::string& where);

}  // namespace platoon
