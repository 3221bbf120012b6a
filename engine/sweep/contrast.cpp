#include "sweep/contrast.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/exact_sum.h"
#include "io/atomic_file.h"
#include "io/json_text.h"
#include "model/validate.h"
#include "stats/equivalence.h"
#include "stats/paired_mean.h"
#include "stats/paired_proportions.h"
#include "sweep/json_path.h"
#include "sweep/sweep_log.h"

namespace platoon {

namespace {

bool same_value(const nlohmann::json& x, const nlohmann::json& y) {
  if (x.is_number() && y.is_number()) return x.get<double>() == y.get<double>();
  return x == y;
}

bool matches(const SweepJob& job, const nlohmann::json& selector) {
  for (auto it = selector.begin(); it != selector.end(); ++it) {
    const nlohmann::json* v = find_path(job.canonical, it.key());
    if (!v || !same_value(*v, *it)) return false;
  }
  return true;
}

//! The first jobs' labels, for messages.
std::string describe_jobs_short(const SweepPlan& plan) {
  std::string out;
  for (std::size_t k = 0; k < plan.jobs.size() && k < 6; ++k)
    out += (k ? ", " : "") + plan.jobs[k].label();
  if (plan.jobs.size() > 6) out += ", ...";
  return out;
}

std::size_t find_side(const SweepPlan& plan, const ContrastSpec& c, const char* side) {
  const nlohmann::json& sel = side[0] == 'a' ? c.a : c.b;
  std::vector<std::size_t> found;
  for (const SweepJob& job : plan.jobs)
    if (matches(job, sel)) found.push_back(job.index);
  const std::string field = c.origin + "." + side;
  if (found.empty())
    throw FieldError(field, plan.spec.where,
                     fmt::format("{} = {} (contrast \"{}\") matches none of the sweep's {} job(s); "
                                 "their varying fields: {}",
                                 field, sel.dump(), c.name, plan.jobs.size(),
                                 plan.jobs.empty() ? "" : describe_jobs_short(plan)));
  if (found.size() > 1) {
    std::string labels;
    for (std::size_t k = 0; k < found.size() && k < 6; ++k)
      labels += (k ? ", " : "") + plan.jobs[found[k]].label();
    throw FieldError(field, plan.spec.where,
                     fmt::format("{} = {} (contrast \"{}\") matches {} jobs ({}{}): add fields so "
                                 "that it selects exactly one",
                                 field, sel.dump(), c.name, found.size(), labels,
                                 found.size() > 6 ? ", ..." : ""));
  }
  return found[0];
}

}  // namespace

std::vector<ResolvedContrast> resolve_contrasts(const SweepPlan& plan) {
  std::vector<ResolvedContrast> out;
  for (const ContrastSpec& c : plan.spec.contrasts) {
    ResolvedContrast r{c, find_side(plan, c, "a"), find_side(plan, c, "b")};
    const SweepJob& a = plan.jobs[r.a];
    const SweepJob& b = plan.jobs[r.b];
    const std::string field = c.origin + ".b";
    if (r.a == r.b)
      throw FieldError(field, plan.spec.where,
                       fmt::format("{}: a and b (contrast \"{}\") select the same job ({}): a "
                                   "contrast compares two different jobs",
                                   c.origin, c.name, a.label()));
    const auto differ = [&](const char* what) {
      throw FieldError(field, plan.spec.where,
                       fmt::format("{}: the jobs a ({}) and b ({}) of contrast \"{}\" differ in "
                                   "{}, so they do not see the same samples: a contrast pairs "
                                   "jobs with the same seed, n and D0 list",
                                   c.origin, a.label(), b.label(), c.name, what));
    };
    if (a.experiment.seed != b.experiment.seed) differ("seed");
    if (a.experiment.samples != b.experiment.samples) differ("samples");
    if (a.experiment.D0_mps2 != b.experiment.D0_mps2) differ("the D0 list");
    out.push_back(std::move(r));
  }
  return out;
}

namespace {

//! Verdict from the two-sided interval alone (no margin): a difference shown, or nothing.
std::string difference_verdict(const Interval& ci) {
  if (ci.hi < 0) return equivalence_name(Equivalence::a_lower);
  if (ci.lo > 0) return equivalence_name(Equivalence::a_higher);
  return equivalence_name(Equivalence::inconclusive);
}

//! The p-value of the one-sided test H0: theta <= bound against theta > bound, given the lower
//! confidence bound lower(a) of theta at one-sided level 1 - a (increasing in a): the smallest a
//! at which the bound exceeds `bound`, found by bisection to 1e-12.
template <class Lower>
double one_sided_p(const Lower& lower, double bound) {
  double lo = 1e-15, hi = 1 - 1e-15;
  if (lower(lo) > bound) return 0;
  if (!(lower(hi) > bound)) return 1;
  for (int it = 0; it < 200 && hi - lo > 1e-12; ++it) {
    const double mid = 0.5 * (lo + hi);
    (lower(mid) > bound ? hi : lo) = mid;
  }
  return hi;
}

PairedComparison proportion_comparison(std::int64_t n11, std::int64_t n10, std::int64_t n01,
                                       std::int64_t n00, std::optional<double> margin,
                                       double confidence) {
  PairedComparison out;
  const double n = static_cast<double>(n11 + n10 + n01 + n00);
  out.a = static_cast<double>(n11 + n10) / n;
  out.b = static_cast<double>(n11 + n01) / n;
  out.diff = static_cast<double>(n10 - n01) / n;
  out.ci = newcombe_paired_difference(n11, n10, n01, n00, confidence);
  out.margin = margin;
  out.p_tost_lo = out.p_tost_hi = std::numeric_limits<double>::quiet_NaN();
  if (!margin) {
    out.verdict = difference_verdict(out.ci);
    return out;
  }
  const double alpha = 1 - confidence;
  out.verdict =
      equivalence_name(paired_proportions_equivalence(n11, n10, n01, n00, *margin, alpha).verdict);
  // One-sided bounds at level 1 - a from Newcombe's two-sided interval at 1 - 2 a (a < 1/2) or,
  // past 1/2, its upper end at 2 a - 1: increasing in a through the estimate at a = 1/2.
  const auto lower = [&](double a) {
    if (a < 0.5) return newcombe_paired_difference(n11, n10, n01, n00, 1 - 2 * a).lo;
    if (a > 0.5) return newcombe_paired_difference(n11, n10, n01, n00, 2 * a - 1).hi;
    return out.diff;
  };
  // theta <= -margin: lower bound above -margin. theta >= margin: by symmetry, the lower bound
  // of B - A (the counts n10, n01 swapped) above -margin.
  const auto lower_swapped = [&](double a) {
    if (a < 0.5) return newcombe_paired_difference(n11, n01, n10, n00, 1 - 2 * a).lo;
    if (a > 0.5) return newcombe_paired_difference(n11, n01, n10, n00, 2 * a - 1).hi;
    return -out.diff;
  };
  out.p_tost_lo = one_sided_p(lower, -*margin);
  out.p_tost_hi = one_sided_p(lower_swapped, -*margin);
  return out;
}

PairedComparison mean_comparison(std::int64_t n, double mean_a, double mean_b, long double sum_d,
                                 long double sum_d_sq, std::optional<double> margin,
                                 double confidence) {
  PairedComparison out;
  out.a = mean_a;
  out.b = mean_b;
  const Estimate e = paired_mean_difference(n, sum_d, sum_d_sq, confidence);
  out.diff = e.mean;
  out.ci = {e.lo, e.hi};
  out.margin = margin;
  out.p_tost_lo = out.p_tost_hi = std::numeric_limits<double>::quiet_NaN();
  if (!margin) {
    out.verdict = difference_verdict(out.ci);
    return out;
  }
  out.verdict = equivalence_name(
      paired_means_equivalence(n, sum_d, sum_d_sq, *margin, 1 - confidence).verdict);
  // The normal tests: p = P(Z > (theta_hat + margin) / se) and P(Z > (margin - theta_hat) / se).
  const auto upper_tail = [&](double excess) {
    if (e.se == 0 || !std::isfinite(e.se)) {
      if (!std::isfinite(e.se)) return 0.5;
      return excess > 0 ? 0.0 : 1.0;
    }
    return 0.5 * std::erfc(excess / (e.se * std::sqrt(2.0)));
  };
  out.p_tost_lo = upper_tail(e.mean + *margin);
  out.p_tost_hi = upper_tail(*margin - e.mean);
  return out;
}

}  // namespace

ContrastRow compare_samples(const std::vector<SampleRecord>& a, const std::vector<SampleRecord>& b,
                            const ContrastSpec& spec, double D0_mps2) {
  if (a.size() != b.size() || a.empty())
    throw std::invalid_argument(
        fmt::format("contrast \"{}\": {} and {} samples: a contrast needs the same samples, at "
                    "least one, on both sides",
                    spec.name, a.size(), b.size()));
  ContrastRow row;
  row.D0_mps2 = D0_mps2;
  row.n = static_cast<std::int64_t>(a.size());
  std::int64_t n_a = 0, n_b = 0, dn = 0, dn_sq = 0;
  Int128 s_a = 0, s_b = 0, ds = 0;
  long double ds_sq = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const bool ca = a[i].collided(), cb = b[i].collided();
    (ca ? (cb ? row.n11 : row.n10) : (cb ? row.n01 : row.n00)) += 1;
    n_a += a[i].collisions;
    n_b += b[i].collisions;
    const std::int64_t d = a[i].collisions - b[i].collisions;
    dn += d;
    dn_sq += d * d;
    s_a += a[i].severity_units;
    s_b += b[i].severity_units;
    const Int128 u = static_cast<Int128>(a[i].severity_units) - b[i].severity_units;
    ds += u;
    const long double du = static_cast<long double>(u) * 0x1.0p-40L;
    ds_sq += du * du;
  }
  const double n = static_cast<double>(row.n);
  row.mcnemar_p = mcnemar_exact_p(row.n10, row.n01);
  row.p = proportion_comparison(row.n11, row.n10, row.n01, row.n00, spec.margin.p_collision,
                                spec.confidence);
  row.N = mean_comparison(row.n, static_cast<double>(n_a) / n, static_cast<double>(n_b) / n,
                          static_cast<long double>(dn), static_cast<long double>(dn_sq),
                          spec.margin.expected_collisions, spec.confidence);
  const auto mps = [](Int128 units) { return static_cast<long double>(units) * 0x1.0p-40L; };
  row.S =
      mean_comparison(row.n, static_cast<double>(mps(s_a) / n), static_cast<double>(mps(s_b) / n),
                      mps(ds), ds_sq, spec.margin.severity, spec.confidence);
  return row;
}

std::vector<std::string> contrast_table_columns() {
  std::vector<std::string> c = {"contrast", "a_label", "b_label", "a_job_id", "b_job_id", "D0", "n",
                                "n11",      "n10",     "n01",     "n00",      "mcnemar_p"};
  for (const char* m : {"p", "N", "S"})
    for (const char* what :
         {"a", "b", "diff", "diff_lo", "diff_hi", "margin", "tost_lo", "tost_hi", "verdict"})
      c.push_back(fmt::format("{}_{}", m, what));
  c.push_back("confidence");
  return c;
}

void add_contrast_rows(CsvTable& table, const SweepPlan& plan, const ResolvedContrast& c,
                       const std::vector<ContrastRow>& rows) {
  const SweepJob& a = plan.jobs.at(c.a);
  const SweepJob& b = plan.jobs.at(c.b);
  const auto num = [](double x) { return std::isnan(x) ? std::string() : CsvTable::number(x); };
  for (const ContrastRow& r : rows) {
    std::vector<std::string> cells = {c.spec.name,
                                      a.label(),
                                      b.label(),
                                      a.id,
                                      b.id,
                                      CsvTable::number(r.D0_mps2),
                                      std::to_string(r.n),
                                      std::to_string(r.n11),
                                      std::to_string(r.n10),
                                      std::to_string(r.n01),
                                      std::to_string(r.n00),
                                      num(r.mcnemar_p)};
    for (const PairedComparison* m : {&r.p, &r.N, &r.S}) {
      for (const double x : {m->a, m->b, m->diff, m->ci.lo, m->ci.hi}) cells.push_back(num(x));
      cells.push_back(m->margin ? CsvTable::number(*m->margin) : "");
      cells.push_back(num(m->p_tost_lo));
      cells.push_back(num(m->p_tost_hi));
      cells.push_back(m->verdict);
    }
    cells.push_back(CsvTable::number(c.spec.confidence));
    table.add_row(std::move(cells));
  }
}

ContrastOutput write_contrasts(const SweepPlan& plan, const std::vector<JobRecord>& records,
                               const ResultLayout& layout) {
  ContrastOutput out;
  if (plan.spec.contrasts.empty()) return out;
  const std::vector<ResolvedContrast> contrasts = resolve_contrasts(plan);
  const BlockStore store = BlockStore::of_results(layout.results_dir);
  CsvTable table(contrast_table_columns());
  const auto record_of = [&](std::size_t index) -> const JobRecord* {
    for (const JobRecord& r : records)
      if (r.index == index) return &r;
    return nullptr;
  };
  std::size_t written = 0;
  for (const ResolvedContrast& c : contrasts) {
    const SweepJob& a = plan.jobs[c.a];
    const SweepJob& b = plan.jobs[c.b];
    nlohmann::json j = contrast_to_json(c.spec);
    j["a_job"] = {{"id", a.id}, {"label", a.label()}, {"index", a.index}};
    j["b_job"] = {{"id", b.id}, {"label", b.label()}, {"index", b.index}};
    const JobRecord* ra = record_of(c.a);
    const JobRecord* rb = record_of(c.b);
    try {
      if (!ra || !rb)
        throw std::runtime_error(fmt::format("job {} ({}) is not done (it failed or did not run)",
                                             ra ? b.label() : a.label(), ra ? b.id : a.id));
      std::vector<ContrastRow> rows;
      for (std::size_t p = 0; p < a.experiment.D0_mps2.size(); ++p) {
        const std::int64_t n = std::min(ra->tallies.at(p).samples, rb->tallies.at(p).samples);
        const std::vector<SampleRecord> sa = load_sample_records(store, a, p, n);
        const std::vector<SampleRecord> sb = load_sample_records(store, b, p, n);
        rows.push_back(compare_samples(sa, sb, c.spec, a.experiment.D0_mps2[p]));
      }
      add_contrast_rows(table, plan, c, rows);
      j["rows"] = rows.size();
      ++written;
    } catch (const std::runtime_error& e) {
      out.complete = false;
      j["error"] = e.what();
      sweep_log().error(
          "contrast \"{}\" ({} vs {}) not written: the per-sample records it needs are missing: "
          "{}; run the sweep again to compute them",
          c.spec.name, a.label(), b.label(), e.what());
    }
    j["file"] = "contrasts.csv";
    out.summary.push_back(std::move(j));
  }
  if (written > 0) {
    out.csv = layout.sweep_dir() / "contrasts.csv";
    write_file_atomically(out.csv->string(), table.to_string());
  }
  return out;
}

}  // namespace platoon
