#include "sweep/plan/sweep_plan.h"

#include <fmt/format.h>

#include <map>

#include "io/experiment_json.h"
#include "io/json_fields.h"
#include "io/json_text.h"
#include "kernel/simulate.h"
#include "model/burst_spelling.h"
#include "model/enumeration.h"
#include "model/validate.h"
#include "sweep/plan/job_id.h"
#include "sweep/spec/json_path.h"

namespace platoon {

namespace {

std::string value_text(const nlohmann::json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_float()) return fmt::format("{}", v.get<double>());
  return v.dump();
}

//! The axis or group (and point) that set a field, to re-point an error at the file's text.
std::string origin_of(const SweepSpec& spec, const std::vector<std::size_t>& point,
                      const std::string& field) {
  for (std::size_t a = 0; a < spec.axes.size(); ++a)
    for (std::size_t f = 0; f < spec.axes[a].fields.size(); ++f) {
      const std::string& p = spec.axes[a].fields[f];
      if (field == p || field.rfind(p + ".", 0) == 0 || field.rfind(p + "[", 0) == 0) {
        if (spec.axes[a].lock_step)
          return fmt::format("{}.values[{}][{}]", spec.axes[a].origin, point[a], f);
        return fmt::format("{}.values[{}]", spec.axes[a].origin, point[a]);
      }
    }
  return "";
}

//! A job's line in --dry-run: index, id and the varying fields.
std::string job_line(const SweepJob& j) {
  return fmt::format("{:4d}  {}  {}\n", j.index, j.id, j.label());
}

//! The steps of a dotted field path under `prefix` ("base" + "comms.loss" -> base, comms, loss).
std::vector<JsonPathStep> path_steps(std::vector<JsonPathStep> prefix, const std::string& field) {
  std::size_t start = 0;
  for (;;) {
    const std::size_t dot = field.find('.', start);
    std::string part =
        field.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    const std::size_t bracket = part.find('[');
    std::string index;
    if (bracket != std::string::npos) {
      index = part.substr(bracket + 1, part.find(']', bracket) - bracket - 1);
      part = part.substr(0, bracket);
    }
    prefix.push_back({part, 0, false});
    if (!index.empty() && index.find_first_not_of("0123456789") == std::string::npos)
      prefix.push_back({"", std::stoul(index), true});
    if (dot == std::string::npos) return prefix;
    start = dot + 1;
  }
}

//! "<file>:<line>" when the sweep's text has the value at `path`, else "<file>".
std::string where_at(const SweepSpec& spec, const std::vector<JsonPathStep>& path) {
  const int line = spec.text ? line_of_json_path(*spec.text, path) : 0;
  return line > 0 ? fmt::format("{}:{}", spec.where, line) : spec.where;
}

//! The path of axis a's value k in the file ("axes[1].values[k]" or "groups[0].values[k]").
std::vector<JsonPathStep> value_path(const SweepAxis& axis, std::size_t k) {
  const std::string group = axis.lock_step ? "groups" : "axes";
  const std::size_t open = axis.origin.find('['), close = axis.origin.find(']');
  const std::size_t index =
      open == std::string::npos ? 0 : std::stoul(axis.origin.substr(open + 1, close - open - 1));
  return {{group, 0, false}, {"", index, true}, {"values", 0, false}, {"", k, true}};
}

//! Whether the experiment `doc` breaks the same rule, on the same field, as `e`.
bool same_error(const nlohmann::json& doc, const SweepSpec& spec, const FieldError& e) {
  try {
    Experiment x = experiment_from_json(doc, spec.where);
    resolve_burst_spelling(x, spec.where);  // as plan_sweep does, with this job's beacon period
    resolve_enumeration(x);
    validate(x, spec.where);
  } catch (const FieldError& other) {
    return other.field() == e.field() && other.detail() == e.detail();
  } catch (const ValidationError&) {
  }
  return false;
}

//! An error found in one job, pointed at its source and line (issue 21): the axis or group value
//! that sets the field; else the axis values without which the error goes away (a rule that
//! relates a base field to an axis field: "base: e_bad ... and loss is bernoulli", where bernoulli
//! came from axes[0].values[0]); else the base.
FieldError attributed_error(const SweepSpec& spec, const nlohmann::json& base,
                            const std::vector<std::size_t>& point, const FieldError& e) {
  const std::string origin = origin_of(spec, point, e.field());
  for (std::size_t a = 0; a < spec.axes.size() && origin.empty(); ++a) {
    // The job without axis a's value (the base's own there): is the error still the same?
    nlohmann::json doc = base;
    for (std::size_t b = 0; b < spec.axes.size(); ++b)
      if (b != a)
        for (std::size_t f = 0; f < spec.axes[b].fields.size(); ++f)
          set_path(doc, spec.axes[b].fields[f], spec.axes[b].values[point[b]][f]);
    if (same_error(doc, spec, e)) continue;
    const SweepAxis& axis = spec.axes[a];
    const std::string source = fmt::format("{}.values[{}]", axis.origin, point[a]);
    std::string sets;
    for (std::size_t f = 0; f < axis.fields.size(); ++f)
      sets += fmt::format("{}{} = {}", f ? ", " : "", axis.fields[f],
                          json_excerpt(axis.values[point[a]][f]));
    return FieldError(source, where_at(spec, value_path(axis, point[a])),
                      fmt::format("{} sets {}, and with it: {}", source, sets, e.detail()));
  }
  if (origin.empty())
    return FieldError("base." + e.field(),
                      where_at(spec, path_steps({{"base", 0, false}}, e.field())),
                      "base: " + e.detail());
  std::size_t a = 0;
  while (origin.rfind(spec.axes[a].origin + ".", 0) != 0) ++a;
  return FieldError(origin, where_at(spec, value_path(spec.axes[a], point[a])),
                    fmt::format("{} sets {}: {}", origin, e.field(), e.detail()));
}

}  // namespace

std::string SweepJob::label() const {
  if (varying.empty()) return "base";
  std::string s;
  for (auto it = varying.begin(); it != varying.end(); ++it) {
    if (!s.empty()) s += ' ';
    s += it.key() + "=" + value_text(*it);
  }
  return s;
}

std::int64_t SweepPlan::total_samples() const {
  std::int64_t n = 0;
  for (const auto& j : jobs)
    n += j.experiment.samples * static_cast<std::int64_t>(j.experiment.D0_mps2.size());
  return n;
}

SweepPlan plan_sweep(const SweepSpec& spec, const std::atomic<bool>* cancel) {
  SweepPlan plan;
  plan.spec = spec;
  nlohmann::json base = spec.base;
  if (spec.D0_mps2) base["D0"] = *spec.D0_mps2;

  // The product is checked before expanding anything (and without overflow): see kMaxSweepJobs.
  std::size_t count = 1;
  for (const auto& a : spec.axes) {
    if (a.values.size() > kMaxSweepJobs / count) {
      std::string sizes;
      for (const auto& b : spec.axes)
        sizes +=
            fmt::format("{}{} ({} values)", sizes.empty() ? "" : " x ", b.origin, b.values.size());
      throw ValidationError(
          fmt::format("{}: the sweep expands into more than {} jobs: {}; split it into several "
                      "sweeps or use fewer values",
                      spec.where, kMaxSweepJobs, sizes));
    }
    count *= a.values.size();
  }
  std::vector<std::size_t> point(spec.axes.size(), 0);
  std::map<std::string, std::size_t> seen;
  for (std::size_t n = 0; n < count; ++n) {
    if (cancel && cancel->load(std::memory_order_relaxed)) throw Cancelled();
    // The n-th point of the product, the last axis varying fastest.
    std::size_t rest = n;
    for (std::size_t a = spec.axes.size(); a-- > 0;) {
      point[a] = rest % spec.axes[a].values.size();
      rest /= spec.axes[a].values.size();
    }
    nlohmann::json doc = base;
    for (std::size_t a = 0; a < spec.axes.size(); ++a)
      for (std::size_t f = 0; f < spec.axes[a].fields.size(); ++f)
        set_path(doc, spec.axes[a].fields[f], spec.axes[a].values[point[a]][f]);

    SweepJob job;
    job.index = n;
    try {
      job.experiment = experiment_from_json(doc, spec.where);
      resolve_burst_spelling(job.experiment, spec.where);  // with this job's beacon period
      resolve_enumeration(job.experiment);                 // n = the combinations under exact
      validate(job.experiment, spec.where);
    } catch (const FieldError& e) {
      throw attributed_error(spec, base, point, e);
    }
    if ((spec.precision || spec.threshold || !spec.searches.empty()) &&
        job.experiment.scenario.sampling.exact())
      throw ValidationError(fmt::format("{}: job {} (sampling.method exact): {}", spec.where, n,
                                        kExactTargetRefusal));
    if (spec.precision && job.experiment.scenario.sampling.draws_proposal())
      if (const std::string why = importance_precision_refusal(*spec.precision); !why.empty())
        throw ValidationError(
            fmt::format("{}: job {} (sampling.method importance): {}", spec.where, n, why));
    job.canonical = experiment_to_json(job.experiment);
    job.unit = without_negative_zeros(unit_identity_json(job.experiment));
    job.id = unit_id(job.experiment);
    job.varying = nlohmann::json::object();
    for (const auto& a : spec.axes)
      for (const auto& f : a.fields) {
        // A field the canonical form spells otherwise (comms.burst: p_bg) keeps its given value.
        const nlohmann::json* v = find_path(job.canonical, f);
        job.varying[f] = v ? *v : *find_path(doc, f);
      }
    if (const auto it = seen.find(job.id); it != seen.end())
      throw ValidationError(fmt::format(
          "{}: duplicate jobs: job {} ({}) and job {} ({}) are the same experiment (id {}); remove "
          "the repeated value from the axes or groups (0 and -0.0 are the same value)",
          spec.where, it->second, plan.jobs[it->second].label(), n, job.label(), job.id));
    seen.emplace(job.id, n);
    plan.jobs.push_back(std::move(job));
  }
  return plan;
}

std::vector<std::size_t> shard_jobs(const SweepPlan& plan, int shard_index, int shard_count) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < plan.jobs.size(); ++i)
    if (static_cast<int>(i % static_cast<std::size_t>(shard_count)) == shard_index)
      out.push_back(i);
  return out;
}

std::string describe_plan(const SweepPlan& plan) {
  std::string s =
      fmt::format("sweep {}: {} job(s), {} D0 value(s) each, {} samples in all\n", plan.spec.name,
                  plan.jobs.size(), plan.jobs.empty() ? 0 : plan.jobs[0].experiment.D0_mps2.size(),
                  plan.total_samples());
  for (const auto& j : plan.jobs) s += job_line(j);
  return s;
}

std::string describe_plan(const SweepPlan& plan, const std::vector<std::size_t>& only,
                          const std::string& part) {
  std::int64_t samples = 0;
  for (const std::size_t i : only) {
    const Experiment& e = plan.jobs.at(i).experiment;
    samples += e.samples * static_cast<std::int64_t>(e.D0_mps2.size());
  }
  std::string s = fmt::format("sweep {}, {}: {} of its {} job(s), {} samples in all\n",
                              plan.spec.name, part, only.size(), plan.jobs.size(), samples);
  for (const std::size_t i : only) {
    s += job_line(plan.jobs.at(i));
  }
  return s;
}

}  // namespace platoon
