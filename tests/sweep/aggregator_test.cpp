// The aggregator's table and the Table I comparison against hand-computed values.

#include "sweep/aggregator.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

#include "sweep/job_stability.h"
#include "sweep/sweep_plan.h"
#include "sweep/sweep_spec.h"
#include "sweep/table1_comparison.h"
#include "sweep_test_util.h"

using namespace platoon;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

SweepPlan two_job_plan() {
  return plan_sweep(sweep_from_json(json::parse(R"({
    "name": "agg", "base": {"followers": 2, "T": 10},
    "axes": [{"field": "coordination", "values": ["none", "cacc"]}, {"field": "D0", "values": [5.25, 8.25]}],
    "samples": 4, "seed": 1})"),
                                    "agg.json"));
}

//! 4 samples: collisions 0, 1, 2, 0 with severities 0, 3, 2.5, 0.
Tally hand_tally() {
  Tally t(2);
  t.add_sample(0, 0.0);
  t.add_sample(1, 3.0);
  t.add_sample(2, 2.5);
  t.add_sample(0, 0.0);
  t.link_collisions = {2, 1};
  return t;
}

std::map<std::string, std::string> row_map(const CsvTable& t, std::size_t r) {
  std::map<std::string, std::string> m;
  for (std::size_t c = 0; c < t.columns().size(); ++c) m[t.columns()[c]] = t.rows().at(r).at(c);
  return m;
}

double num(const std::string& s) {
  return std::stod(s);
}

}  // namespace

TEST_CASE("the sweep table has one row per job and D0 with hand-computed metrics",
          "[sweep][aggregator]") {
  const SweepPlan plan = two_job_plan();
  REQUIRE(plan.jobs.size() == 2);
  std::vector<JobRecord> records(2);
  for (std::size_t k = 0; k < 2; ++k) {
    records[k].index = k;
    records[k].tallies = {hand_tally(), Tally(2)};
    records[k].stability = job_stability(plan.jobs[k].experiment);
    records[k].tallies[1].add_sample(1, 4.0);
  }
  const CsvTable t = sweep_table(plan, records);
  REQUIRE(t.rows().size() == 4);
  CHECK(t.columns() == sweep_table_columns());
  const auto r0 = row_map(t, 0);
  CHECK(r0.at("job_id") == plan.jobs[0].id);
  CHECK(r0.at("job_index") == "0");
  CHECK(r0.at("coordination") == "none");
  CHECK(num(r0.at("D0")) == 5.25);
  CHECK(num(r0.at("p_collision")) == Approx(0.5));
  CHECK(num(r0.at("p_collision_se")) == Approx(0.25));  // sqrt(0.5 * 0.5 / 4)
  CHECK(num(r0.at("expected_collisions")) == Approx(0.75));
  // sample variance (5 - 9/4) / 3, se = sqrt(var / 4)
  CHECK(num(r0.at("expected_collisions_se")) == Approx(std::sqrt((5.0 - 9.0 / 4) / 3 / 4)));
  CHECK(num(r0.at("expected_collisions_lo")) ==
        Approx(0.75 - 1.959964 * std::sqrt((5.0 - 9.0 / 4) / 3 / 4)).epsilon(1e-6));
  CHECK(num(r0.at("severity")) == Approx(1.375));
  CHECK(num(r0.at("severity_se")) == Approx(std::sqrt((15.25 - 5.5 * 5.5 / 4) / 3 / 4)));
  CHECK(num(r0.at("severity_given_collision")) == Approx(2.75));
  CHECK(r0.at("colliding_samples") == "2");
  CHECK(r0.at("samples") == "4");
  CHECK(r0.at("gains_in_stability_region").empty());  // no controller, no region
  const auto r1 = row_map(t, 1);
  CHECK(num(r1.at("D0")) == 8.25);
  CHECK(num(r1.at("p_collision")) == 1.0);
  CHECK(num(r1.at("severity")) == 4.0);
  const auto r2 = row_map(t, 2);
  CHECK(r2.at("coordination") == "cacc");
  CHECK(r2.at("job_id") == plan.jobs[1].id);
  CHECK(r2.at("gains_in_stability_region") ==
        "true");  // r = 1 with the paper's gains: inside, barely
  CHECK(num(r2.at("stability_lhs1")) == Approx(0.985).epsilon(1e-3));
  CHECK(num(r2.at("stability_lhs2")) == Approx(1.003).epsilon(1e-3));
}

TEST_CASE("the paper's CACC+ gains lie outside the region for r = 2 and 3", "[sweep][aggregator]") {
  Experiment e;
  e.scenario.r = 2;
  CHECK_FALSE(job_stability(e).inside);
  e.scenario.r = 3;
  CHECK_FALSE(job_stability(e).inside);
  e.scenario.coordination = Coordination::none;
  CHECK_FALSE(job_stability(e).applicable);
}

TEST_CASE("the Table I comparison uses combined standard errors", "[sweep][aggregator]") {
  const SweepPlan plan = two_job_plan();
  std::vector<JobRecord> records(1);
  records[0].index = 0;
  records[0].tallies = {hand_tally(), hand_tally()};
  json ref = {{"d", 6.0},
              {"D0", {5.25, 8.25}},
              {"P", {0.5, 0.9}},
              {"N", {0.75 + 0.5, 0.75}},
              {"S", {1.375, 5.0}}};
  std::string why;
  // The plan's job has d = 6 (the default): it matches.
  const auto c = compare_table1(plan, records, ref, "ref.json", &why);
  REQUIRE(c);
  REQUIRE(c->entries.size() == 6);
  const auto& n0 = c->entries[1];
  CHECK(n0.metric == "N");
  const double se = std::sqrt((5.0 - 9.0 / 4) / 3 / 4);
  const double paper_se = se * std::sqrt(4.0) / std::sqrt(2000.0);
  CHECK(n0.ours_se == Approx(se));
  CHECK(n0.paper_se == Approx(paper_se));
  CHECK(n0.combined_se == Approx(std::sqrt(se * se + paper_se * paper_se)));
  CHECK(n0.z == Approx(-0.5 / n0.combined_se));
  CHECK(n0.pass);  // |z| ~ 1.04
  const auto& p1 = c->entries[3];
  CHECK(p1.metric == "P");
  CHECK(p1.z == Approx(-0.4 / std::sqrt(0.0625 + 0.0625 * 4 / 2000)));
  const auto& s1 = c->entries[5];
  CHECK(s1.z == Approx((1.375 - 5.0) / s1.combined_se));
  CHECK_FALSE(s1.pass);  // -3.625 / 0.80 ~ -4.5 combined se
  CHECK(c->passed() == 5);
  const std::string md = comparison_markdown(*c);
  CHECK_THAT(md, Catch::Contains("5 of 6 values pass"));
  CHECK(comparison_table(*c).rows().size() == 6);

  json far = ref;
  far["d"] = 2.0;
  CHECK_FALSE(compare_table1(plan, records, far, "ref.json", &why));
  CHECK_THAT(why, Catch::Contains("d = 2"));
}

TEST_CASE("write_sweep_outputs writes the table, the summary and the comparison",
          "[sweep][aggregator]") {
  sweep_test::TempDir dir("agg");
  json j = json::parse(R"({
    "name": "agg", "base": {"followers": 2, "T": 10, "coordination": "none"},
    "axes": [{"field": "D0", "values": [4.75, 5.25]}], "outputs": ["table1_comparison"], "samples": 4})");
  const SweepPlan plan = plan_sweep(sweep_from_json(j, "agg.json"));
  std::vector<JobRecord> records(1);
  records[0].index = 0;
  records[0].tallies = {hand_tally(), hand_tally()};
  const auto ref = dir.path() / "ref.json";
  sweep_test::write_file(
      ref,
      R"({"d": 6, "D0": [4.75, 5.25], "P": [0.5, 0.5], "N": [0.75, 0.75], "S": [1.375, 1.375]})");
  const ResultLayout layout{dir.path(), "agg"};
  layout.prepare(true, "agg.json");
  AggregateOptions opt;
  opt.sweep_file = "agg.json";
  opt.reference_file = ref;
  const AggregateResult out = write_sweep_outputs(plan, records, layout, opt);
  REQUIRE(out.table1);
  CHECK(out.table1->all_pass());
  CHECK(fs::exists(dir.path() / "agg" / "comparison.md"));
  CHECK(fs::exists(dir.path() / "agg" / "comparison.csv"));
  const std::string csv = sweep_test::read_file(out.table_csv);
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 3);
  const json summary = json::parse(sweep_test::read_file(out.summary_json));
  CHECK(summary.at("name") == "agg");
  CHECK(summary.at("sweep") == j);
  CHECK(summary.at("outputs") == json::array({"table1_comparison"}));
  CHECK(summary.at("jobs").size() == 1);
  CHECK(summary.at("jobs")[0].at("id") == plan.jobs[0].id);
  CHECK(summary.at("provenance").contains("git_commit"));
  CHECK(summary.at("tables").at("table").at("rows").size() == 2);
  CHECK(summary.at("tables").at("table1_comparison").at("all_pass") == true);
  CHECK(summary.at("failed").empty());
  // jobs/ holds exactly the jobs done: a stale file of an earlier version of the sweep goes.
  CHECK(fs::exists(layout.job_file(plan.jobs[0].id)));
  const json job = json::parse(sweep_test::read_file(layout.job_file(plan.jobs[0].id)));
  CHECK(job.at("job_id") == plan.jobs[0].id);
  CHECK(job.at("results").size() == 2);
  CHECK(job.at("blocks").at("block_samples") == 500);
  sweep_test::write_file(layout.job_file("00000000deadbeef"), "{}");
  sweep_test::write_file(layout.jobs_dir() / "notes.txt", "mine");

  // Without a reference the comparison is skipped, the rest still written.
  opt.reference_file = dir.path() / "missing.json";
  opt.failures = {{0, "injected"}};
  const AggregateResult skipped = write_sweep_outputs(plan, {}, layout, opt);
  CHECK_FALSE(skipped.table1);
  CHECK_FALSE(fs::exists(layout.job_file("00000000deadbeef")));
  CHECK_FALSE(fs::exists(layout.job_file(plan.jobs[0].id)));  // the job failed this time
  CHECK(fs::exists(layout.jobs_dir() / "notes.txt"));         // not ours: left alone
  const json again = json::parse(sweep_test::read_file(skipped.summary_json));
  CHECK(again.at("complete") == false);
  REQUIRE(again.at("failed").size() == 1);
  CHECK(again.at("failed")[0].at("error") == "injected");
}
