// Paired contrasts: joint counts from the cached per-sample records equal those counted sample by
// sample through the scalar reference, the edges P = 0 and 1 stay sensible, and contrasts that do
// not select exactly one job each (or pair jobs that do not share samples) are refused.

#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>

#include "core/pmf.h"
#include "kernel/reference.h"
#include "model/validate.h"
#include "stats/paired_proportions.h"
#include "stats/seeded_uniform.h"
#include "sweep/cache/block_store.h"
#include "sweep/cache/job_assembly.h"
#include "sweep/output/contrast.h"
#include "sweep/plan/sweep_plan.h"
#include "sweep/run/sweep_runner.h"
#include "sweep/spec/sweep_spec.h"
#include "sweep/sweep_test_util.h"

using namespace platoon;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

json two_jobs(std::int64_t samples) {
  json j = json::parse(R"({"name": "pairs",
    "base": {"coordination": "cacc", "followers": 4, "T": 6, "h": 0.02, "d": 2},
    "axes": [{"field": "r", "values": [1, 2]}, {"field": "D0", "values": [6.25, 9.25]}],
    "contrasts": [{"name": "r2_vs_r1", "a": {"r": 2}, "b": {"r": 1},
                   "margin": {"p_collision": 0.1, "expected_collisions": 0.5}}],
    "seed": 3})");
  j["samples"] = samples;
  return j;
}

SampleRecord record(int collisions, double severity_mps) {
  return {collisions, static_cast<std::int64_t>(ExactSum::fixed(severity_mps))};
}

}  // namespace

TEST_CASE("contrast joint counts equal the scalar reference's, sample by sample",
          "[sweep][contrast]") {
  sweep_test::TempDir dir("contrast-ref");
  const std::int64_t n = 700;  // two blocks, the second partial
  const SweepPlan plan = plan_sweep(sweep_from_json(two_jobs(n), "pairs.json"));
  SweepRunOptions o;
  o.results_dir = dir.path();
  o.threads = 2;
  const SweepRunSummary run = run_sweep(plan, o);
  REQUIRE(run.records.size() == 2);
  const std::vector<ResolvedContrast> cs = resolve_contrasts(plan);
  REQUIRE(cs.size() == 1);
  const SweepJob& a = plan.jobs[cs[0].a];
  const SweepJob& b = plan.jobs[cs[0].b];
  CHECK(a.experiment.scenario.r == 2);
  CHECK(b.experiment.scenario.r == 1);
  const BlockStore store = BlockStore::of_results(dir.path());
  std::int64_t discordant = 0;
  for (std::size_t p = 0; p < a.experiment.D0_mps2.size(); ++p) {
    const double D0 = a.experiment.D0_mps2[p];
    const ContrastRow row = compare_samples(load_sample_records(store, a, p, n),
                                            load_sample_records(store, b, p, n), cs[0].spec, D0);
    std::int64_t n11 = 0, n10 = 0, n01 = 0, n00 = 0, na = 0, nb = 0;
    const Pmf pa(a.experiment.scenario.decel), pb(b.experiment.scenario.decel);
    for (std::int64_t i = 0; i < n; ++i) {
      const SampleOutcome ra = reference_sample(a.experiment.scenario, pa, D0, a.experiment.seed,
                                                static_cast<std::uint64_t>(i));
      const SampleOutcome rb = reference_sample(b.experiment.scenario, pb, D0, b.experiment.seed,
                                                static_cast<std::uint64_t>(i));
      const bool ca = ra.collisions() > 0, cb = rb.collisions() > 0;
      (ca ? (cb ? n11 : n10) : (cb ? n01 : n00)) += 1;
      na += ra.collisions();
      nb += rb.collisions();
    }
    CHECK(row.n == n);
    CHECK(row.n11 == n11);
    CHECK(row.n10 == n10);
    CHECK(row.n01 == n01);
    CHECK(row.n00 == n00);
    CHECK(row.N.a == Approx(static_cast<double>(na) / n).epsilon(1e-15));
    CHECK(row.N.b == Approx(static_cast<double>(nb) / n).epsilon(1e-15));
    CHECK(row.p.diff == Approx(static_cast<double>(n10 - n01) / n).margin(1e-15));
    CHECK(row.p.ci.contains(row.p.diff));
    discordant += n10 + n01;
  }
  CHECK(discordant > 0);  // the two jobs differ somewhere, so the counts were put to the test

  // The same through the sweep's outputs: contrasts.csv and summary's echo.
  fs::create_directories(dir.path() / "pairs");
  const ContrastOutput written =
      write_contrasts(plan, run.records, ResultLayout{dir.path(), "pairs"});
  REQUIRE(written.csv);
  CHECK(written.complete);
  const std::string csv = sweep_test::read_file(*written.csv);
  CHECK(csv.rfind("contrast,a_label,b_label,a_job_id,b_job_id,D0,n,n11,n10,n01,n00", 0) == 0);
  CHECK(written.summary.at(0).at("a_job").at("id") == a.id);
}

TEST_CASE("a contrast at P = 0 or 1 on both sides stays sensible", "[sweep][contrast]") {
  ContrastSpec spec;
  spec.name = "edge";
  spec.margin.p_collision = 0.05;
  spec.margin.expected_collisions = 0.25;
  spec.margin.severity = 0.5;
  for (const bool all : {false, true}) {
    const std::vector<SampleRecord> recs(2000, all ? record(2, 3.5) : record(0, 0.0));
    const ContrastRow row = compare_samples(recs, recs, spec, 7.25);
    CHECK(row.n11 == (all ? 2000 : 0));
    CHECK(row.n00 == (all ? 0 : 2000));
    CHECK(row.mcnemar_p == 1.0);
    for (const PairedComparison* m : {&row.p, &row.N, &row.S}) {
      CHECK(std::isfinite(m->ci.lo));
      CHECK(std::isfinite(m->ci.hi));
      CHECK(m->ci.contains(0.0));
      CHECK(m->diff == 0.0);
      CHECK(m->verdict() == "equivalent");  // identical outcomes, n = 2000: inside any margin
      CHECK(m->p_tost_lo < 0.05);
      CHECK(m->p_tost_hi < 0.05);
    }
    CHECK(row.p.ci.hi < 0.01);  // Newcombe's interval stays narrow around 0, unlike no interval
  }
  // Without margins the verdict can only say whether a difference is shown.
  ContrastSpec bare;
  bare.name = "bare";
  const std::vector<SampleRecord> none(500, record(0, 0.0)), all(500, record(1, 2.0));
  const ContrastRow same = compare_samples(none, none, bare, 5);
  CHECK(same.p.verdict() == "inconclusive");
  CHECK(std::isnan(same.p.p_tost_lo));
  const ContrastRow apart = compare_samples(none, all, bare, 5);
  CHECK(apart.p.verdict() == "a_lower");
  CHECK(apart.p.diff == -1.0);
  CHECK(apart.p.ci.lo >= -1.0);
  CHECK(apart.mcnemar_p < 1e-100);
  CHECK(apart.S.diff == Approx(-2.0));
}

TEST_CASE("TOST p-values agree with the verdict", "[sweep][contrast]") {
  ContrastSpec spec;
  spec.name = "tost";
  spec.margin.p_collision = 0.05;
  // 1000 samples, A collides in 30 more than B: p_diff = 0.03, near the margin.
  std::vector<SampleRecord> a(1000, record(0, 0)), b(1000, record(0, 0));
  for (int i = 0; i < 200; ++i) a[i] = b[i] = record(1, 1.0);
  for (int i = 200; i < 240; ++i) a[i] = record(1, 1.0);
  for (int i = 240; i < 250; ++i) b[i] = record(1, 1.0);
  const ContrastRow row = compare_samples(a, b, spec, 6);
  CHECK(row.p.diff == Approx(0.03));
  const bool tost_rejects = std::max(row.p.p_tost_lo, row.p.p_tost_hi) < 0.05;
  CHECK(tost_rejects == (row.p.verdict() == "equivalent"));
  CHECK(row.p.p_tost_lo < row.p.p_tost_hi);  // the difference is positive: the upper test is hard
}

TEST_CASE("contrasts that do not select one job each, or jobs without shared samples, are refused",
          "[sweep][contrast]") {
  const auto refused = [](json j, const std::string& field, const std::string& words) {
    const SweepPlan plan = plan_sweep(sweep_from_json(j, "bad.json"));
    try {
      resolve_contrasts(plan);
      FAIL("accepted");
    } catch (const FieldError& e) {
      CHECK(e.field() == field);
      CHECK_THAT(e.what(), Catch::Contains(words));
      CHECK_THAT(e.what(), Catch::Contains("bad.json"));
    }
  };
  json none = two_jobs(100);
  none["contrasts"][0]["a"] = {{"r", 3}};
  refused(none, "contrasts[0].a", "matches none");
  json several = two_jobs(100);
  several["contrasts"][0]["b"] = {{"d", 2}};
  refused(several, "contrasts[0].b", "matches 2 jobs");
  json same = two_jobs(100);
  same["contrasts"][0]["b"] = {{"r", 2}};
  refused(same, "contrasts[0].b", "the same job");
  json seeds = two_jobs(100);
  seeds["groups"] = json::parse(R"([{"fields": ["seed", "d"], "values": [[3, 2], [4, 3]]}])");
  seeds["contrasts"][0]["a"] = {{"r", 2}, {"seed", 3}};
  seeds["contrasts"][0]["b"] = {{"r", 1}, {"seed", 4}};
  refused(seeds, "contrasts[0].b", "differ in seed");

  // Malformed contrasts fail when the file is read.
  const auto bad_file = [](json j, const std::string& field) {
    try {
      sweep_from_json(j, "bad.json");
      FAIL("accepted");
    } catch (const FieldError& e) {
      CHECK(e.field() == field);
    }
  };
  json unknown = two_jobs(100);
  unknown["contrasts"][0]["a"] = {{"rr", 2}};
  bad_file(unknown, "contrasts[0].a.rr");
  json margin = two_jobs(100);
  margin["contrasts"][0]["margin"]["p_collision"] = -0.1;
  bad_file(margin, "contrasts[0].margin.p_collision");
  json dup = two_jobs(100);
  dup["contrasts"].push_back(dup["contrasts"][0]);
  bad_file(dup, "contrasts[1].name");
  json extra = two_jobs(100);
  extra["contrasts"][0]["colour"] = "red";
  bad_file(extra, "contrasts[0].colour");
}

namespace {

//! Records for a paired table: n11 both collide, n10 A only, n01 B only, n00 neither; the
//! severities differ a little between the sides so that S has a spread.
std::pair<std::vector<SampleRecord>, std::vector<SampleRecord>> table(int n11, int n10, int n01,
                                                                      int n00) {
  std::vector<SampleRecord> a, b;
  const auto add = [&](int count, bool ca, bool cb) {
    for (int i = 0; i < count; ++i) {
      a.push_back(ca ? record(1 + i % 2, 1.0 + 0.25 * (i % 3)) : record(0, 0.0));
      b.push_back(cb ? record(1, 1.0 + 0.5 * (i % 2)) : record(0, 0.0));
    }
  };
  add(n11, true, true);
  add(n10, true, false);
  add(n01, false, true);
  add(n00, false, false);
  return {a, b};
}

//! The verdict rule, restated from the p-values a row shows.
void check_verdict_follows_p(const PairedComparison& m, const ComparisonVerdict& v,
                             const PValue& diff_p, const PValue& tost_p, const PValue& ni_p,
                             double alpha) {
  const bool equivalent = m.margin && tost_p.value < alpha;
  const bool differ = diff_p.value < alpha;
  if (equivalent) {
    REQUIRE(v.verdict == "equivalent");
    REQUIRE(v.verdict_test == "tost");
  } else if (differ) {
    REQUIRE(v.verdict == (m.diff < 0 ? "a_lower" : "a_higher"));
    REQUIRE(v.verdict_test == m.diff_test);
  } else {
    REQUIRE(v.verdict == "inconclusive");
    REQUIRE(v.verdict_test == (m.margin ? "tost+" : "") + m.diff_test);
  }
  if (m.ni_margin)
    REQUIRE(v.ni_verdict == (ni_p.value < alpha ? "non_inferior" : "not_shown"));
  else
    REQUIRE(v.ni_verdict.empty());
}

}  // namespace

TEST_CASE("a P verdict comes from McNemar's exact test, the p shown beside it",
          "[sweep][contrast]") {
  // The reported case: Newcombe's 95% interval excludes 0 while McNemar's exact p is above 0.05
  // (the exact test is the more conservative at few discordant pairs). The verdict used to read
  // the interval (a_lower) beside p = 0.05..; it now names the test and follows its p.
  ContrastSpec bare;
  bare.name = "bare";
  int found = 0;
  for (int n10 = 0; n10 <= 12; ++n10)
    for (int n01 = n10 + 1; n01 <= 30; ++n01) {
      const auto [a, b] = table(20, n10, n01, 1000);
      const ContrastRow row = compare_samples(a, b, bare, 6);
      REQUIRE(row.p.diff_test == "mcnemar_exact");
      REQUIRE(row.p.diff_p.value == row.mcnemar_p);
      REQUIRE(row.mcnemar_p == mcnemar_exact_p(n10, n01));
      const bool interval_excludes_0 = row.p.ci.hi < 0;
      if (interval_excludes_0 && row.mcnemar_p >= 0.05) {
        ++found;
        CHECK(row.p.verdict() == "inconclusive");
        CHECK(row.p.raw.verdict_test == "mcnemar_exact");
      }
      REQUIRE(row.p.verdict() == (row.mcnemar_p < 0.05 ? "a_lower" : "inconclusive"));
    }
  CHECK(found > 0);  // the class of tables the report hit exists in this range
}

TEST_CASE("every verdict agrees with the p-values shown, over many random tables",
          "[sweep][contrast]") {
  test::SeededUniform u(20);
  int seen_equivalent = 0, seen_differ = 0, seen_ni = 0, seen_holm_change = 0;
  for (int t = 0; t < 300; ++t) {
    ContrastSpec spec;
    spec.name = "random";
    spec.confidence = u() < 0.5 ? 0.95 : 0.9;
    if (u() < 0.7) spec.margin.p_collision = 0.005 + 0.1 * u();
    if (u() < 0.5) spec.margin.expected_collisions = 0.01 + 0.3 * u();
    if (u() < 0.5) spec.margin.severity = 0.01 + 0.5 * u();
    if (u() < 0.6) {
      spec.non_inferiority.margin.p_collision = 0.002 + 0.05 * u();
      spec.non_inferiority.margin.severity = 0.01 + 0.3 * u();
      spec.non_inferiority.better = u() < 0.5 ? Better::lower : Better::higher;
    }
    const double alpha = 1 - spec.confidence;
    // A family of a few D0 per contrast, each a random table of 50..3000 samples.
    std::vector<ContrastRow> rows;
    const int d0s = 1 + static_cast<int>(4 * u());
    for (int k = 0; k < d0s; ++k) {
      const int n = 50 + static_cast<int>(3000 * u());
      const double p11 = 0.3 * u() * u(), p10 = 0.05 * u(), p01 = 0.05 * u();
      int n11 = 0, n10 = 0, n01 = 0;
      for (int i = 0; i < n; ++i) {
        const double x = u();
        if (x < p11)
          ++n11;
        else if (x < p11 + p10)
          ++n10;
        else if (x < p11 + p10 + p01)
          ++n01;
      }
      const auto [a, b] = table(n11, n10, n01, n - n11 - n10 - n01);
      rows.push_back(compare_samples(a, b, spec, 5 + k));
    }
    std::vector<ContrastRow*> family;
    for (ContrastRow& r : rows) family.push_back(&r);
    adjust_holm(family, std::vector<double>(rows.size(), alpha));
    for (const ContrastRow& r : rows)
      for (const PairedComparison* m : {&r.p, &r.N, &r.S}) {
        check_verdict_follows_p(*m, m->raw, m->diff_p, m->tost_p, m->ni_p, alpha);
        check_verdict_follows_p(*m, m->holm, m->diff_p_holm, m->tost_p_holm, m->ni_p_holm, alpha);
        if (m->margin) REQUIRE(m->tost_p.value == std::max(m->p_tost_lo, m->p_tost_hi));
        // An adjusted p is never below the raw one, and a family of one leaves it alone.
        REQUIRE(!(m->diff_p_holm.value < m->diff_p.value * (1 - 1e-12)));
        if (rows.size() == 1)
          REQUIRE(m->diff_p_holm.value == Approx(m->diff_p.value).epsilon(1e-12));
        seen_equivalent += m->raw.verdict == "equivalent";
        seen_differ += m->raw.verdict == "a_lower" || m->raw.verdict == "a_higher";
        seen_ni += m->raw.ni_verdict == "non_inferior";
        seen_holm_change += m->raw.verdict != m->holm.verdict;
      }
  }
  // The random tables reach every kind of verdict, so the checks above were all exercised.
  CHECK(seen_equivalent > 20);
  CHECK(seen_differ > 20);
  CHECK(seen_ni > 20);
  CHECK(seen_holm_change > 0);
}

TEST_CASE("non-inferiority tests the side the spec names", "[sweep][contrast]") {
  // A collides in 10 more of 2000 samples than B: P_A - P_B = +0.005.
  const auto [a, b] = table(40, 14, 4, 1942);
  ContrastSpec spec;
  spec.name = "ni";
  spec.non_inferiority.margin.p_collision = 0.02;
  const ContrastRow lower = compare_samples(a, b, spec, 6);
  // Lower is better: A is worse by 0.005 only, well inside 0.02: non-inferior.
  CHECK(lower.p.raw.ni_verdict == "non_inferior");
  CHECK(std::isnan(lower.p.p_tost_hi));
  spec.margin.p_collision = 0.02;
  const ContrastRow both = compare_samples(a, b, spec, 6);
  CHECK(both.p.ni_p.value == both.p.p_tost_hi);  // the same one-sided test at the same margin
  // Higher is better: A is then the better one, so "not worse by 0.02" holds even more easily.
  spec.non_inferiority.better = Better::higher;
  const ContrastRow higher = compare_samples(a, b, spec, 6);
  CHECK(higher.p.ni_p.value == higher.p.p_tost_lo);
  CHECK(higher.p.ni_p.value < lower.p.ni_p.value);
  // A margin too small for 2000 samples: not shown, whichever way.
  spec.non_inferiority.margin.p_collision = 0.001;
  spec.non_inferiority.better = Better::lower;
  CHECK(compare_samples(a, b, spec, 6).p.raw.ni_verdict == "not_shown");
}

TEST_CASE("a contrast's non-inferiority and Holm keys are read and checked", "[sweep][contrast]") {
  const std::vector<std::string> known = {"r", "d"};
  const json ok = json::parse(R"([{"name": "c", "a": {"r": 2}, "b": {"r": 1},
      "non_inferiority": {"margin": {"p_collision": 0.01, "severity": 0.2}, "better": "higher"},
      "holm": "sweep"}])");
  const std::vector<ContrastSpec> c = contrasts_from_json(ok, "f.json", known);
  REQUIRE(c.size() == 1);
  CHECK(c[0].non_inferiority.margin.p_collision == 0.01);
  CHECK(c[0].non_inferiority.margin.severity == 0.2);
  CHECK(!c[0].non_inferiority.margin.expected_collisions);
  CHECK(c[0].non_inferiority.better == Better::higher);
  CHECK(c[0].holm == HolmFamily::sweep);
  CHECK(contrast_to_json(c[0]).at("non_inferiority").at("better") == "higher");
  // Defaults: lower is better, Holm over the contrast's D0.
  const json plain = json::parse(R"([{"name": "c", "a": {"r": 2}, "b": {"r": 1},
      "non_inferiority": {"margin": {"expected_collisions": 0.1}}}])");
  const ContrastSpec d = contrasts_from_json(plain, "f.json", known).at(0);
  CHECK(d.non_inferiority.better == Better::lower);
  CHECK(d.holm == HolmFamily::d0);
  const auto refused = [&](const char* text, const char* field) {
    const json j = json::parse(text);
    try {
      contrasts_from_json(j, "f.json", known);
      FAIL("accepted " << text);
    } catch (const FieldError& e) {
      CHECK(e.field() == field);
    }
  };
  refused(R"([{"name": "c", "a": {"r": 2}, "b": {"r": 1}, "holm": "all"}])", "contrasts[0].holm");
  refused(R"([{"name": "c", "a": {"r": 2}, "b": {"r": 1},
              "non_inferiority": {"margin": {"p_collision": 0.01}, "better": "up"}}])",
          "contrasts[0].non_inferiority.better");
  refused(
      R"([{"name": "c", "a": {"r": 2}, "b": {"r": 1}, "non_inferiority": {"better": "lower"}}])",
      "contrasts[0].non_inferiority.margin");
  refused(R"([{"name": "c", "a": {"r": 2}, "b": {"r": 1},
              "non_inferiority": {"margin": {"p_collision": -1}}}])",
          "contrasts[0].non_inferiority.margin.p_collision");
}
