// A table under a precision target (sweep tables and `platoon run --out`): `samples` is the n each
// row used (the cap has its own column), every metric's _lo/_hi is its anytime-valid confidence
// sequence, the fixed-n intervals sit beside them under names that say what they are, and the data
// dictionary says which is which. Without a target the table has none of these columns.

#include "sweep/output/precision_table.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "stats/confidence_sequence.h"
#include "stats/metrics.h"
#include "sweep/output/aggregator.h"
#include "sweep/plan/sweep_plan.h"
#include "sweep/run/sweep_runner.h"
#include "sweep/spec/sweep_spec.h"
#include "sweep/sweep_test_util.h"

using namespace platoon;
using nlohmann::json;

namespace {

json target_sweep(const std::string& metric, double halfwidth) {
  json j = json::parse(R"({"name": "precise",
    "base": {"coordination": "cacc", "followers": 4, "T": 6, "h": 0.02, "d": 2},
    "axes": [{"field": "r", "values": [1, 2]}, {"field": "D0", "values": [5.75, 7.75, 9.75]}],
    "precision": {"max_samples": 20000}, "seed": 5})");
  j["precision"]["metric"] = metric;
  j["precision"]["halfwidth"] = halfwidth;
  return j;
}

double cell(const CsvTable& t, const std::vector<std::string>& row, const std::string& column) {
  const std::size_t c = t.column_index(column);
  REQUIRE(c < t.columns().size());
  return std::stod(row.at(c));
}

//! The table of a precision sweep, checked row by row against the records it came from.
void check_target_table(const std::string& metric, double halfwidth) {
  sweep_test::TempDir dir("precision-table");
  const SweepPlan plan = plan_sweep(sweep_from_json(target_sweep(metric, halfwidth), "p.json"));
  SweepRunOptions o;
  o.results_dir = dir.path();
  o.threads = 2;
  const SweepRunSummary run = run_sweep(plan, o);
  const PrecisionSpec& target = *plan.spec.precision;
  const CsvTable table = sweep_table(plan, run.records);
  REQUIRE(table.rows().size() == 6);
  std::size_t row_index = 0;
  bool some_n_differs_from_cap = false;
  for (const JobRecord& rec : run.records) {
    const SweepJob& job = plan.jobs[rec.index];
    for (std::size_t p = 0; p < rec.tallies.size(); ++p) {
      const auto& row = table.rows().at(row_index++);
      const Tally& t = rec.tallies[p];
      const double D0 = job.experiment.D0_mps2[p];
      // samples is the n this row used, the cap is a column of its own, n_used agrees.
      CHECK(cell(table, row, "samples") == static_cast<double>(t.samples));
      CHECK(cell(table, row, "n_used") == static_cast<double>(t.samples));
      CHECK(cell(table, row, "precision_max_samples") == 20000.0);
      some_n_differs_from_cap |= t.samples != 20000;
      // So link_collisions_l / samples is the pair's probability.
      for (int l = 1; l <= 4; ++l) {
        const double k = cell(table, row, "link_collisions_" + std::to_string(l));
        CHECK(k == static_cast<double>(t.link_collisions.at(static_cast<std::size_t>(l - 1))));
        CHECK(k / cell(table, row, "samples") <= 1.0);
      }
      // Every metric's main interval is its confidence sequence, and contains its estimate.
      const MetricSequences seq = metric_sequences(target, job.experiment, D0, rec.block_sums[p]);
      const Metrics fixed = summarize(t, target.confidence);
      const struct {
        const char* name;
        Interval cs;
        Estimate est;
        const char* fixed_column;
      } metrics[] = {{"p_collision", seq.p_collision, fixed.p_collision, "p_collision_wilson"},
                     {"expected_collisions", seq.expected_collisions, fixed.expected_collisions,
                      "expected_collisions_normal"},
                     {"severity", seq.severity, fixed.severity, "severity_normal"},
                     {"severity_given_collision", seq.severity_given_collision,
                      fixed.severity_given_collision, "severity_given_collision_normal"}};
      for (const auto& m : metrics) {
        const std::string name = m.name;
        CHECK(cell(table, row, name + "_lo") == m.cs.lo);
        CHECK(cell(table, row, name + "_hi") == m.cs.hi);
        if (name != "severity_given_collision" || t.collided > 0) {
          CHECK(m.cs.lo <= cell(table, row, name));
          CHECK(cell(table, row, name) <= m.cs.hi);
        }
        // The fixed-n interval stays, named for what it is, and is narrower than the sequence.
        CHECK(cell(table, row, std::string(m.fixed_column) + "_lo") == m.est.lo);
        CHECK(cell(table, row, std::string(m.fixed_column) + "_hi") == m.est.hi);
        CHECK(m.est.hi - m.est.lo <= m.cs.hi - m.cs.lo);
      }
      // The target metric's cs_lo/cs_hi are its main interval; the sequence reached the target.
      const std::string tm = precision_metric_name(target.metric);
      CHECK(cell(table, row, "cs_lo") == cell(table, row, tm + "_lo"));
      CHECK(cell(table, row, "cs_hi") == cell(table, row, tm + "_hi"));
      if (row.at(table.column_index("stopped_by")) == "halfwidth")
        CHECK((cell(table, row, "cs_hi") - cell(table, row, "cs_lo")) / 2 <= halfwidth);
    }
  }
  CHECK(some_n_differs_from_cap);
}

}  // namespace

TEST_CASE("under a P target the table's samples is the n used and every _lo/_hi a sequence",
          "[sweep][precision]") {
  check_target_table("p_collision", 0.04);
}

TEST_CASE("under an N target the table's samples is the n used and every _lo/_hi a sequence",
          "[sweep][precision]") {
  check_target_table("expected_collisions", 0.15);
}

TEST_CASE("without a target the table has no precision columns and samples is the sweep's n",
          "[sweep][precision]") {
  sweep_test::TempDir dir("precision-table-none");
  json j = target_sweep("p_collision", 0.04);
  j.erase("precision");
  j["samples"] = 700;
  const SweepPlan plan = plan_sweep(sweep_from_json(j, "p.json"));
  SweepRunOptions o;
  o.results_dir = dir.path();
  const SweepRunSummary run = run_sweep(plan, o);
  const CsvTable table = sweep_table(plan, run.records);
  CHECK(table.columns() == sweep_table_columns(sweep_link_columns(plan)));
  for (const auto& row : table.rows()) {
    CHECK(row.at(table.column_index("samples")) == "700");
    // The main interval of P is Wilson's at 95%.
    const Estimate w = wilson(std::llround(cell(table, row, "p_collision") * 700), 700);
    CHECK(cell(table, row, "p_collision_lo") == Approx(w.lo).epsilon(1e-12));
  }
}

TEST_CASE("the dictionary says which interval each column holds under a target",
          "[sweep][precision]") {
  for (const char* m :
       {"p_collision", "expected_collisions", "severity", "severity_given_collision"}) {
    for (const char* end : {"_lo", "_hi"}) {
      const std::string main = std::string(m) + end;
      CHECK_THAT(sweep_column_doc(main, true).description,
                 Catch::Contains("anytime-valid confidence sequence"));
      CHECK_THAT(sweep_column_doc(main, false).description, !Catch::Contains("sequence"));
    }
  }
  CHECK_THAT(sweep_column_doc("p_collision_lo", false).description, Catch::Contains("Wilson"));
  CHECK_THAT(sweep_column_doc("p_collision_wilson_lo", true).description,
             Catch::Contains("not valid after"));
  CHECK_THAT(sweep_column_doc("severity_normal_hi", true).description, Catch::Contains("normal"));
  CHECK_THAT(sweep_column_doc("samples", true).description, Catch::Contains("used"));
  CHECK_THAT(sweep_column_doc("precision_max_samples", true).description, Catch::Contains("cap"));
  // Every column a target adds has a dictionary entry with a unit (the dictionary never throws).
  for (const std::string& c : precision_table_columns()) CHECK_NOTHROW(sweep_column_doc(c, true));
  CHECK_THROWS(sweep_column_doc("p_collision_wilson_lo", false));
}

TEST_CASE("the sequence of S given a collision is over the colliding samples only",
          "[sweep][precision]") {
  Experiment e;
  e.scenario.followers = 4;
  PrecisionSpec t;
  t.metric = PrecisionMetric::expected_collisions;
  t.halfwidth = 0.1;
  const Interval range = metric_value_range(PrecisionMetric::severity, e, 6);
  // No collision: the whole range (nothing is known of the conditional mean).
  BlockSums none;
  none.samples = 500;
  MetricSequences seq = metric_sequences(t, e, 6, {none, none});
  CHECK(seq.severity_given_collision.lo == range.lo);
  CHECK(seq.severity_given_collision.hi == range.hi);
  CHECK(seq.p_collision.lo == 0.0);
  // Blocks where 100 of 500 samples collide at 4 m/s each: the conditional mean is 4 m/s, and its
  // sequence (on 100 values a block) is the one of those values alone, not diluted by the zeros.
  BlockSums some;
  some.samples = 500;
  some.collided = 100;
  some.collisions = 100;
  some.collisions_sq = 100;
  some.severity.add(400.0);
  some.severity_sq.add(1600.0);
  const std::vector<BlockSums> blocks(6, some);
  seq = metric_sequences(t, e, 6, blocks);
  BoundedMeanCs alone(range.lo, range.hi);
  for (int k = 0; k < 6; ++k) alone.add_block(100, 400.0, 1600.0);
  CHECK(seq.severity_given_collision.lo == alone.interval(t.confidence).lo);
  CHECK(seq.severity_given_collision.hi == alone.interval(t.confidence).hi);
  CHECK(seq.severity_given_collision.contains(4.0));
  CHECK(seq.severity.contains(0.8));  // S = 4 m/s x 1/5 of the samples
  // P not the target metric: the Jeffreys mixture (tuned_n = 0); as the target, the target's
  // tuning.
  const auto same = [](const Interval& a, const Interval& b) {
    return a.lo == b.lo && a.hi == b.hi;
  };
  CHECK(same(seq.p_collision, bernoulli_cs(600, 3000, t.confidence, 0.0)));
  t.metric = PrecisionMetric::p_collision;
  t.halfwidth = 0.02;
  const Interval tuned = bernoulli_cs(600, 3000, t.confidence, precision_tuned_n(t));
  CHECK(same(metric_sequences(t, e, 6, blocks).p_collision, tuned));
  CHECK(same(precision_point(t, e, 6, blocks).cs, tuned));
  CHECK(!same(tuned, seq.p_collision));
}
