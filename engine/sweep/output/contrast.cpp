#include "sweep/output/contrast.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/exact_sum.h"
#include "io/atomic_file.h"
#include "io/json_text.h"
#include "io/p_value_cell.h"
#include "model/validate.h"
#include "stats/equivalence.h"
#include "stats/holm.h"
#include "stats/paired_mean.h"
#include "stats/paired_proportions.h"
#include "sweep/spec/json_path.h"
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

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const PValue kNoTest{kNaN, kNaN};

//! The p of a one-sided test from a double p in [0, 1] (the bisected Newcombe tests).
PValue p_value_of(double p) {
  return {p, std::log(p)};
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

//! The tests with a margin, from the two one-sided tests as functions of the bound:
//! p_above(x) tests H0: theta <= -x, p_below(x) tests H0: theta >= x.
template <class Above, class Below>
void margin_tests(PairedComparison& out, const Above& p_above, const Below& p_below,
                  std::optional<double> margin, const NonInferiority& ni,
                  std::optional<double> ni_margin) {
  out.margin = margin;
  out.p_tost_lo = out.p_tost_hi = kNaN;
  out.tost_p = kNoTest;
  if (margin) {
    out.p_tost_lo = p_above(*margin).value;
    out.p_tost_hi = p_below(*margin).value;
    out.tost_p = out.p_tost_lo >= out.p_tost_hi ? p_above(*margin) : p_below(*margin);
  }
  out.ni_margin = ni_margin;
  out.ni_p = kNoTest;
  // A harm (better = lower) is non-inferior when A - B < margin: reject H0: A - B >= margin.
  if (ni_margin) out.ni_p = ni.better == Better::lower ? p_below(*ni_margin) : p_above(*ni_margin);
}

PairedComparison proportion_comparison(std::int64_t n11, std::int64_t n10, std::int64_t n01,
                                       std::int64_t n00, const ContrastSpec& spec) {
  PairedComparison out;
  const double n = static_cast<double>(n11 + n10 + n01 + n00);
  out.a = static_cast<double>(n11 + n10) / n;
  out.b = static_cast<double>(n11 + n01) / n;
  out.diff = static_cast<double>(n10 - n01) / n;
  out.ci = newcombe_paired_difference(n11, n10, n01, n00, spec.confidence);
  out.diff_p = {mcnemar_exact_p(n10, n01), mcnemar_exact_log_p(n10, n01)};
  out.diff_test = "mcnemar_exact";
  // One-sided bounds at level 1 - a from Newcombe's two-sided interval at 1 - 2 a (a < 1/2) or,
  // past 1/2, its upper end at 2 a - 1: increasing in a through the estimate at a = 1/2.
  const auto lower = [&](double a) {
    if (a < 0.5) return newcombe_paired_difference(n11, n10, n01, n00, 1 - 2 * a).lo;
    if (a > 0.5) return newcombe_paired_difference(n11, n10, n01, n00, 2 * a - 1).hi;
    return out.diff;
  };
  // theta <= -x: lower bound above -x. theta >= x: by symmetry, the lower bound of B - A (the
  // counts n10, n01 swapped) above -x.
  const auto lower_swapped = [&](double a) {
    if (a < 0.5) return newcombe_paired_difference(n11, n01, n10, n00, 1 - 2 * a).lo;
    if (a > 0.5) return newcombe_paired_difference(n11, n01, n10, n00, 2 * a - 1).hi;
    return -out.diff;
  };
  margin_tests(
      out, [&](double x) { return p_value_of(one_sided_p(lower, -x)); },
      [&](double x) { return p_value_of(one_sided_p(lower_swapped, -x)); }, spec.margin.p_collision,
      spec.non_inferiority, spec.non_inferiority.margin.p_collision);
  return out;
}

PairedComparison mean_comparison(std::int64_t n, double mean_a, double mean_b, long double sum_d,
                                 long double sum_d_sq, std::optional<double> margin,
                                 std::optional<double> ni_margin, const ContrastSpec& spec) {
  PairedComparison out;
  out.a = mean_a;
  out.b = mean_b;
  const Estimate e = paired_mean_difference(n, sum_d, sum_d_sq, spec.confidence);
  out.diff = e.mean;
  out.ci = {e.lo, e.hi};
  out.diff_p = normal_two_sided_p(e.mean, e.se);
  out.diff_test = "paired_z";
  // The normal tests: p = P(Z > (theta_hat + x) / se) and P(Z > (x - theta_hat) / se).
  margin_tests(
      out, [&](double x) { return normal_one_sided_p(e.mean, e.se, -x); },
      [&](double x) { return normal_one_sided_p(-e.mean, e.se, -x); }, margin, spec.non_inferiority,
      ni_margin);
  return out;
}

//! The raw verdicts of a comparison, at the contrast's alpha.
void decide(PairedComparison& c, double alpha) {
  c.raw = comparison_verdict(c, c.diff_p, c.tost_p, c.ni_p, alpha);
  c.diff_p_holm = c.tost_p_holm = c.ni_p_holm = kNoTest;
}

}  // namespace

ComparisonVerdict comparison_verdict(const PairedComparison& c, const PValue& diff_p,
                                     const PValue& tost_p, const PValue& ni_p, double alpha) {
  ComparisonVerdict v;
  if (c.margin && tost_p.below(alpha)) {
    v.verdict = equivalence_name(Equivalence::equivalent);
    v.verdict_test = "tost";
  } else if (diff_p.below(alpha)) {
    v.verdict = equivalence_name(c.diff < 0 ? Equivalence::a_lower : Equivalence::a_higher);
    v.verdict_test = c.diff_test;
  } else {
    v.verdict = equivalence_name(Equivalence::inconclusive);
    v.verdict_test = c.margin ? "tost+" + c.diff_test : c.diff_test;
  }
  if (c.ni_margin) v.ni_verdict = ni_p.below(alpha) ? "non_inferior" : "not_shown";
  return v;
}

void adjust_holm(const std::vector<ContrastRow*>& family, const std::vector<double>& alpha) {
  if (alpha.size() != family.size()) throw std::invalid_argument("adjust_holm: one alpha per row");
  for (PairedComparison ContrastRow::*m : {&ContrastRow::p, &ContrastRow::N, &ContrastRow::S}) {
    for (PValue PairedComparison::*test :
         {&PairedComparison::diff_p, &PairedComparison::tost_p, &PairedComparison::ni_p}) {
      std::vector<double> logs;
      for (const ContrastRow* r : family) logs.push_back(((*r).*m.*test).log);
      const std::vector<double> adjusted = holm_adjusted_log_p(logs);
      PValue PairedComparison::*holm_test =
          test == &PairedComparison::diff_p   ? &PairedComparison::diff_p_holm
          : test == &PairedComparison::tost_p ? &PairedComparison::tost_p_holm
                                              : &PairedComparison::ni_p_holm;
      for (std::size_t k = 0; k < family.size(); ++k)
        (*family[k]).*m.*holm_test =
            std::isnan(adjusted[k]) ? kNoTest : p_value_from_log(adjusted[k]);
    }
    for (std::size_t k = 0; k < family.size(); ++k) {
      PairedComparison& c = (*family[k]).*m;
      c.holm = comparison_verdict(c, c.diff_p_holm, c.tost_p_holm, c.ni_p_holm, alpha[k]);
    }
  }
}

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
  row.p = proportion_comparison(row.n11, row.n10, row.n01, row.n00, spec);
  row.mcnemar = row.p.diff_p;
  row.mcnemar_p = row.mcnemar.value;
  row.N = mean_comparison(row.n, static_cast<double>(n_a) / n, static_cast<double>(n_b) / n,
                          static_cast<long double>(dn), static_cast<long double>(dn_sq),
                          spec.margin.expected_collisions,
                          spec.non_inferiority.margin.expected_collisions, spec);
  const auto mps = [](Int128 units) { return static_cast<long double>(units) * 0x1.0p-40L; };
  row.S = mean_comparison(row.n, static_cast<double>(mps(s_a) / n),
                          static_cast<double>(mps(s_b) / n), mps(ds), ds_sq, spec.margin.severity,
                          spec.non_inferiority.margin.severity, spec);
  for (PairedComparison* c : {&row.p, &row.N, &row.S}) decide(*c, 1 - spec.confidence);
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
  c.push_back("mcnemar_log10_p");
  for (const char* m : {"p", "N", "S"})
    for (const char* what : {"diff_p", "diff_test", "tost_p", "verdict_test", "ni_margin",
                             "ni_better", "ni_p", "ni_verdict", "diff_p_holm", "tost_p_holm",
                             "ni_p_holm", "verdict_holm", "verdict_test_holm", "ni_verdict_holm"})
      c.push_back(fmt::format("{}_{}", m, what));
  c.push_back("holm_family");
  c.push_back("holm_family_size");
  return c;
}

void add_contrast_rows(CsvTable& table, const SweepPlan& plan, const ResolvedContrast& c,
                       const std::vector<ContrastRow>& rows, std::size_t family_size) {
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
                                      p_value_cell(r.mcnemar)};
    for (const PairedComparison* m : {&r.p, &r.N, &r.S}) {
      for (const double x : {m->a, m->b, m->diff, m->ci.lo, m->ci.hi}) cells.push_back(num(x));
      cells.push_back(m->margin ? CsvTable::number(*m->margin) : "");
      cells.push_back(num(m->p_tost_lo));
      cells.push_back(num(m->p_tost_hi));
      cells.push_back(m->verdict());
    }
    cells.push_back(CsvTable::number(c.spec.confidence));
    cells.push_back(log10_p_cell(r.mcnemar));
    for (const PairedComparison* m : {&r.p, &r.N, &r.S}) {
      cells.push_back(p_value_cell(m->diff_p));
      cells.push_back(m->diff_test);
      cells.push_back(p_value_cell(m->tost_p));
      cells.push_back(m->raw.verdict_test);
      cells.push_back(m->ni_margin ? CsvTable::number(*m->ni_margin) : "");
      cells.push_back(m->ni_margin ? better_name(c.spec.non_inferiority.better) : "");
      cells.push_back(p_value_cell(m->ni_p));
      cells.push_back(m->raw.ni_verdict);
      cells.push_back(p_value_cell(m->diff_p_holm));
      cells.push_back(p_value_cell(m->tost_p_holm));
      cells.push_back(p_value_cell(m->ni_p_holm));
      cells.push_back(m->holm.verdict);
      cells.push_back(m->holm.verdict_test);
      cells.push_back(m->holm.ni_verdict);
    }
    cells.push_back(holm_family_name(c.spec.holm));
    cells.push_back(std::to_string(family_size));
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
  // Every contrast's rows first: a Holm family may span contrasts, so no row is final before all
  // are computed.
  std::vector<std::vector<ContrastRow>> rows(contrasts.size());
  std::vector<bool> done(contrasts.size(), false);
  for (std::size_t k = 0; k < contrasts.size(); ++k) {
    const ResolvedContrast& c = contrasts[k];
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
      for (std::size_t p = 0; p < a.experiment.D0_mps2.size(); ++p) {
        const std::int64_t n = std::min(ra->tallies.at(p).samples, rb->tallies.at(p).samples);
        const std::vector<SampleRecord> sa = load_sample_records(store, a, p, n);
        const std::vector<SampleRecord> sb = load_sample_records(store, b, p, n);
        rows[k].push_back(compare_samples(sa, sb, c.spec, a.experiment.D0_mps2[p]));
      }
      j["rows"] = rows[k].size();
      done[k] = true;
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
  // Holm families: each "d0" contrast alone, and every written "sweep" contrast together.
  const auto family_of = [&](const std::vector<std::size_t>& members) {
    std::vector<ContrastRow*> family;
    std::vector<double> alpha;
    for (const std::size_t k : members)
      for (ContrastRow& r : rows[k]) {
        family.push_back(&r);
        alpha.push_back(1 - contrasts[k].spec.confidence);
      }
    adjust_holm(family, alpha);
    return family.size();
  };
  std::vector<std::size_t> sweep_family;
  std::vector<std::size_t> family_size(contrasts.size(), 0);
  for (std::size_t k = 0; k < contrasts.size(); ++k) {
    if (!done[k]) continue;
    if (contrasts[k].spec.holm == HolmFamily::sweep)
      sweep_family.push_back(k);
    else
      family_size[k] = family_of({k});
  }
  const std::size_t sweep_size = sweep_family.empty() ? 0 : family_of(sweep_family);
  for (const std::size_t k : sweep_family) family_size[k] = sweep_size;
  for (std::size_t k = 0; k < contrasts.size(); ++k)
    if (done[k]) add_contrast_rows(table, plan, contrasts[k], rows[k], family_size[k]);
  if (written > 0) {
    out.csv = layout.sweep_dir() / "contrasts.csv";
    layout.write(*out.csv, table.to_string());
  }
  return out;
}

}  // namespace platoon
