#include "sweep/spec/sweep_spec.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "io/experiment_json.h"
#include "io/field_registry.h"
#include "io/json_fields.h"
#include "io/json_text.h"
#include "model/validate.h"
#include "sweep/spec/json_path.h"
#include "sweep/sweep_log.h"

namespace platoon {

namespace {

const std::vector<std::string> kSweepKeys = {
    "name",    "description", "kind",    "base",      "axes",      "groups",    "outputs",
    "samples", "seed",        "figures", "contrasts", "precision", "threshold", "search"};

//! Checks a field path against the experiment's paths, suggesting the nearest one.
void check_field(const std::string& path, const std::vector<std::string>& known,
                 const std::string& where, const std::string& origin, const Experiment& base) {
  if (path == "samples")
    throw FieldError(
        origin, where,
        fmt::format("{} = \"samples\": n cannot vary within a sweep (jobs that differ only in n "
                    "are one cache unit); set the sweep's \"samples\" and run it again with "
                    "another n: only the new samples are computed",
                    origin));
  if (std::find(known.begin(), known.end(), path) != known.end()) return;
  // A field the base leaves out by its mode (pmf.sigma under a table pmf, the trucks' lag without
  // trucks): refused once the values are read (refuse_unused_axes), as a config refuses it.
  if (const FieldSpec* f = find_field(path);
      f && f->is_input() && !f->present_mode.empty() && !f->is_present(base))
    return;
  throw FieldError(
      origin, where,
      fmt::format("{} = \"{}\" is not a field of the experiment (did you mean \"{}\"?); fields "
                  "are dotted paths such as d, r, kv, pmf.sigma, options.integrator",
                  origin, text_excerpt(path), nearest_key(path, known)));
}

//! An axis or group over a field the base leaves out by its mode: each value checked as the field
//! (its range first, as a config checks it), then the field refused as a config refuses it.
void refuse_unused_axes(const std::vector<SweepAxis>& axes, const Experiment& base,
                        const std::string& where) {
  for (const SweepAxis& axis : axes)
    for (std::size_t k = 0; k < axis.fields.size(); ++k) {
      const FieldSpec* f = find_field(axis.fields[k]);
      if (!f || !f->is_input() || f->present_mode.empty() || f->is_present(base)) continue;
      for (const auto& values : axis.values) check_field_value(*f, values.at(k), where, f->key);
      throw FieldError(axis.origin, where,
                       fmt::format("{} varies \"{}\": {}", axis.origin, f->key,
                                   unused_field_detail(*f, base)));
    }
}

const nlohmann::json& require_array(const JsonObjectReader& in, const std::string& key,
                                    bool nonempty) {
  const auto& v = in.at(key);
  if (!v.is_array()) in.type_error(key, v, "a list [...]");
  if (nonempty && v.empty())
    throw FieldError(in.field(key), in.where(),
                     fmt::format("{} is empty: expected at least one value", in.field(key)));
  return v;
}

//! The sweep's n: a whole number in 1..2^40 (validate.h's kMaxSamples).
//! The sweep's own "samples" or "seed" (they override the base's) into `e`, checked by the
//! registry as the field is in every other spelling (issue 36: one check per field).
void read_sweep_field(const JsonObjectReader& in, const std::string& key, Experiment& e) {
  const FieldSpec* f = find_field(key);
  f->set(e, check_field_value(*f, in.at(key), in.where(), key));
}

std::string read_field_name(const JsonObjectReader& in, const std::string& key) {
  const auto& v = in.at(key);
  if (!v.is_string())
    in.type_error(key, v, "a field name (a string such as \"d\" or \"pmf.sigma\")");
  return v.get<std::string>();
}

//! The sweep's "search" (search_spec.h): each field a number of the base that no axis or group
//! varies (`used`: (field, origin) of the axes and groups); what a search sweep cannot also do
//! (a precision target, contrasts, derived outputs, figures of table.csv) is refused.
void read_searches(const JsonObjectReader& in, SweepSpec& spec,
                   const std::vector<std::pair<std::string, std::string>>& used) {
  const std::string& where = spec.where;
  for (const char* key : {"precision", "contrasts", "outputs", "figures"})
    if (in.has(key))
      throw FieldError(key, where,
                       fmt::format("search and {} are both given: a search sweep writes its "
                                   "answers (table.csv), its probes and its own figure; run {} "
                                   "in a sweep of its own",
                                   key, key));
  spec.searches = searches_from_json(in.at("search"), where, spec.threshold);
  for (const SearchSpec& s : spec.searches) {
    check_search_field(s, spec.base, where);
    for (const auto& [f, o] : used)
      if (paths_overlap(f, s.field))
        throw FieldError(s.origin + ".field", where,
                         fmt::format("{}.field = \"{}\" is also varied by {} (\"{}\"): a search "
                                     "chooses its field's value itself; drop it from the axes",
                                     s.origin, text_excerpt(s.field), o, text_excerpt(f)));
  }
}

}  // namespace

bool valid_file_name(const std::string& s) {
  if (s.empty() || s.size() > 100 || s[0] == '.' || s[0] == '-') return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-' || c == '.';
  });
}


const std::vector<std::string>& known_sweep_outputs() {
  static const std::vector<std::string> names = {"paper_figs_5_13", "benefit_14_15",
                                                 "table1_comparison", "metrics_vs_D0"};
  return names;
}

bool SweepSpec::wants(const std::string& output) const {
  return std::find(outputs.begin(), outputs.end(), output) != outputs.end();
}

std::vector<std::string> SweepSpec::varying_fields() const {
  std::vector<std::string> out;
  for (const auto& a : axes) out.insert(out.end(), a.fields.begin(), a.fields.end());
  return out;
}

std::string sweep_kind(const nlohmann::json& j, const std::string& where) {
  JsonObjectReader in(j, where, "");
  const int k = in.read_choice("kind", {"monte_carlo", "stability"});
  return k == 1 ? "stability" : "monte_carlo";
}

SweepSpec sweep_from_json(const nlohmann::json& j, const std::string& where) {
  JsonObjectReader in(j, where, "");
  in.reject_unknown(kSweepKeys);
  SweepSpec spec;
  spec.where = where;
  spec.source = j;
  spec.kind = sweep_kind(j, where);
  if (spec.kind != "monte_carlo")
    throw FieldError(
        "kind", where,
        fmt::format("kind = \"{}\": not a Monte Carlo sweep", text_excerpt(spec.kind)));

  if (!in.has("name"))
    throw FieldError("name", where, "name is missing: expected the sweep's name (a string)");
  in.read("name", spec.name);
  if (!valid_file_name(spec.name))
    throw FieldError(
        "name", where,
        fmt::format("name = \"{}\" is not allowed: expected letters, digits, '_', '-' and '.' "
                    "(it names the results folder)",
                    text_excerpt(spec.name)));
  in.read("description", spec.description);

  if (!in.has("base"))
    throw FieldError("base", where, "base is missing: expected the base experiment {...}");
  Experiment base;
  try {
    base = experiment_from_json(in.at("base"), where);
  } catch (const FieldError& e) {
    throw FieldError("base." + e.field(), where, "base." + e.detail());
  }
  if (in.has("precision")) {
    spec.precision = precision_from_json(in.at("precision"), where);
    if (in.has("samples"))
      throw FieldError("samples", where,
                       "samples and precision are both given: with a precision target n is chosen "
                       "per (job, D0); cap it with precision.max_samples");
    // One rule for n beside a precision target, wherever it is written (issue 21): the base's
    // samples was silently replaced by max_samples while the sweep's was refused.
    if (in.at("base").is_object() && in.at("base").contains("samples"))
      throw FieldError("base.samples", where,
                       "base.samples and precision are both given: with a precision target n is "
                       "chosen per (job, D0); cap it with precision.max_samples");
    base.samples = spec.precision->max_samples;
  }
  if (in.has("threshold")) {
    if (spec.precision)
      throw FieldError("threshold", where,
                       "threshold and precision are both given: a point stops either when its "
                       "interval is narrow enough or when it excludes p0; choose one");
    spec.threshold = threshold_from_json(in.at("threshold"), where);
    if (in.has("samples"))
      throw FieldError("samples", where,
                       "samples and threshold are both given: with a threshold target n is chosen "
                       "per (job, D0); cap it with threshold.max_samples");
    base.samples = spec.threshold->max_samples;
  }
  for (const char* key : {"samples", "seed"})
    if (in.has(key)) read_sweep_field(in, key, base);
  // As held, not canonical: a value the base leaves unused reaches the jobs that use it, and is
  // checked there (experiment_held_json).
  spec.base = experiment_held_json(base);
  std::vector<std::string> known = all_paths(spec.base);
  for (const FieldSpec& f : experiment_fields())  // written only when given (comms.burst)
    if (f.is_input() && f.present && f.present_mode.empty() &&
        std::find(known.begin(), known.end(), f.key) == known.end())
      known.push_back(f.key);
  for (const FieldSpelling& sp : field_spellings()) known.push_back(sp.key);  // read, not written

  std::vector<std::pair<std::string, std::string>> used;  // (field, origin)
  const auto claim = [&](const std::string& field, const std::string& origin) {
    for (const auto& [f, o] : used)
      if (paths_overlap(f, field))
        throw FieldError(
            origin, where,
            fmt::format("{} varies \"{}\", which {} already varies (\"{}\"): a field may be set by "
                        "one axis or group only",
                        origin, text_excerpt(field), o, text_excerpt(f)));
    used.emplace_back(field, origin);
  };

  if (in.has("axes")) {
    const auto& axes = require_array(in, "axes", false);
    for (std::size_t k = 0; k < axes.size(); ++k) {
      const std::string origin = fmt::format("axes[{}]", k);
      JsonObjectReader ax(axes[k], where, origin);
      ax.reject_unknown({"field", "values"});
      if (!ax.has("field"))
        throw FieldError(ax.field("field"), where, fmt::format("{}.field is missing", origin));
      if (!ax.has("values"))
        throw FieldError(ax.field("values"), where, fmt::format("{}.values is missing", origin));
      const std::string given = read_field_name(ax, "field");
      check_field(given, known, where, ax.field("field"), base);
      const std::string field = written_key(given);  // "arithmetic" varies "precision"
      claim(field, origin);
      const auto& values = require_array(ax, "values", true);
      if (field == "D0") {
        std::vector<double> D0;
        for (std::size_t i = 0; i < values.size(); ++i)
          D0.push_back(json_number(values[i], where, fmt::format("{}.values[{}]", origin, i)));
        spec.D0_mps2 = D0;
        continue;
      }
      SweepAxis axis;
      axis.fields = {field};
      axis.origin = origin;
      for (const auto& v : values) axis.values.push_back({v});
      spec.axes.push_back(std::move(axis));
    }
  }

  if (in.has("groups")) {
    const auto& groups = require_array(in, "groups", false);
    for (std::size_t k = 0; k < groups.size(); ++k) {
      const std::string origin = fmt::format("groups[{}]", k);
      JsonObjectReader gr(groups[k], where, origin);
      gr.reject_unknown({"fields", "values"});
      if (!gr.has("fields"))
        throw FieldError(gr.field("fields"), where, fmt::format("{}.fields is missing", origin));
      if (!gr.has("values"))
        throw FieldError(gr.field("values"), where, fmt::format("{}.values is missing", origin));
      const auto& fields = require_array(gr, "fields", true);
      SweepAxis axis;
      axis.lock_step = true;
      axis.origin = origin;
      for (std::size_t f = 0; f < fields.size(); ++f) {
        const std::string fo = fmt::format("{}.fields[{}]", origin, f);
        if (!fields[f].is_string())
          throw FieldError(fo, where,
                           fmt::format("{} = {} has the wrong type ({}): expected a field name", fo,
                                       json_excerpt(fields[f]), json_type_phrase(fields[f])));
        const std::string given = fields[f].get<std::string>();
        check_field(given, known, where, fo, base);
        const std::string field = written_key(given);
        if (field == "D0")
          throw FieldError(
              fo, where,
              fmt::format("{} = \"D0\": D0 cannot vary in lock-step (each job runs a list of D0 "
                          "values); use an axis {{\"field\": \"D0\", \"values\": [...]}}",
                          fo));
        claim(field, origin);
        axis.fields.push_back(field);
      }
      const auto& values = require_array(gr, "values", true);
      for (std::size_t i = 0; i < values.size(); ++i) {
        const std::string vo = fmt::format("{}.values[{}]", origin, i);
        if (!values[i].is_array() || values[i].size() != axis.fields.size())
          throw FieldError(
              vo, where,
              fmt::format("{} = {}: expected a list of {} values, one per field of {}.fields", vo,
                          json_excerpt(values[i]), axis.fields.size(), origin));
        axis.values.push_back(std::vector<nlohmann::json>(values[i].begin(), values[i].end()));
      }
      spec.axes.push_back(std::move(axis));
    }
  }

  refuse_unused_axes(spec.axes, base, where);

  if (in.has("contrasts")) spec.contrasts = contrasts_from_json(in.at("contrasts"), where, known);

  if (in.has("outputs")) {
    const auto& outputs = require_array(in, "outputs", false);
    const auto& names = known_sweep_outputs();
    for (std::size_t k = 0; k < outputs.size(); ++k) {
      const std::string fo = fmt::format("outputs[{}]", k);
      if (!outputs[k].is_string())
        throw FieldError(fo, where,
                         fmt::format("{} = {} has the wrong type ({}): expected an output name", fo,
                                     json_excerpt(outputs[k]), json_type_phrase(outputs[k])));
      const std::string o = outputs[k].get<std::string>();
      if (std::find(names.begin(), names.end(), o) == names.end())
        throw FieldError(
            fo, where,
            fmt::format(
                "{} = \"{}\" is not a known output (did you mean \"{}\"?): expected one of {}", fo,
                text_excerpt(o), nearest_key(o, names), fmt::join(names, ", ")));
      if (spec.wants(o))
        throw FieldError(fo, where,
                         fmt::format("{} = \"{}\" is listed twice", fo, text_excerpt(o)));
      spec.outputs.push_back(o);
    }
  }
  if (in.has("figures")) spec.figures = figures_from_json(in.at("figures"), spec);
  if (in.has("search")) read_searches(in, spec, used);
  return spec;
}

SweepSpec load_sweep_file(const std::filesystem::path& file) {
  const std::string where = file.string();
  const std::string text = read_text_file(where);
  return sweep_from_text(text, where);
}

SweepSpec sweep_from_text(const std::string& text, const std::string& where) {
  const nlohmann::json j = parse_json_text(text, where);
  SweepSpec spec;
  try {
    spec = sweep_from_json(j, where);
  } catch (const FieldError& e) {
    throw with_line(e, text);
  }
  spec.text = std::make_shared<const std::string>(text);
  const std::filesystem::path file(where);
  if (where != "-" && where != kStandardInputName && file.stem().string() != spec.name)
    sweep_log().warn("{}: name = \"{}\" differs from the file's name: results go to <results>/{}/",
                     where, spec.name, spec.name);
  return spec;
}

}  // namespace platoon
