#include "sweep/sweep_plan.h"

#include <fmt/format.h>

#include <map>

#include "io/experiment_json.h"
#include "io/json_fields.h"
#include "model/burst_spelling.h"
#include "model/validate.h"
#include "sweep/job_id.h"
#include "sweep/json_path.h"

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

SweepPlan plan_sweep(const SweepSpec& spec) {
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
      validate(job.experiment, spec.where);
    } catch (const FieldError& e) {
      const std::string origin = origin_of(spec, point, e.field());
      if (origin.empty()) throw FieldError("base." + e.field(), spec.where, "base: " + e.detail());
      throw FieldError(origin, spec.where,
                       fmt::format("{} sets {}: {}", origin, e.field(), e.detail()));
    }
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
  for (const auto& j : plan.jobs) s += fmt::format("{:4d}  {}  {}\n", j.index, j.id, j.label());
  return s;
}

}  // namespace platoon
