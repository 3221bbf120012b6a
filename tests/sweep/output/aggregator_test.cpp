// The aggregator's table and the Table I comparison against hand-computed values.

#include "sweep/output/aggregator.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "io/field_registry.h"
#include "studies/table1_comparison.h"
#include "sweep/plan/job_stability.h"
#include "sweep/plan/sweep_plan.h"
#include "sweep/spec/sweep_spec.h"
#include "sweep/sweep_test_util.h"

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
  CHECK(t.columns() == sweep_table_columns(2));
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
  // A job file of ours for a job the plan no longer has (its id in its name and its content),
  // and one named like a job file whose content is not one (issue 36: deleted by name alone).
  std::string stale = sweep_test::read_file(layout.job_file(plan.jobs[0].id));
  const std::string own_id = "\"job_id\": \"" + plan.jobs[0].id + "\"";
  stale.replace(stale.find(own_id), own_id.size(), "\"job_id\": \"00000000deadbeef\"");
  sweep_test::write_file(layout.job_file("00000000deadbeef"), stale);
  sweep_test::write_file(layout.job_file("00000000feedface"), "{}");
  sweep_test::write_file(layout.jobs_dir() / "notes.txt", "mine");

  // Without a reference the comparison is skipped, the rest still written.
  opt.reference_file = dir.path() / "missing.json";
  opt.failures = {{0, "injected"}};
  const AggregateResult skipped = write_sweep_outputs(plan, {}, layout, opt);
  CHECK_FALSE(skipped.table1);
  CHECK_FALSE(fs::exists(layout.job_file("00000000deadbeef")));
  CHECK_FALSE(fs::exists(layout.job_file(plan.jobs[0].id)));  // the job failed this time
  CHECK(fs::exists(layout.jobs_dir() / "notes.txt"));         // not ours: left alone
  CHECK(fs::exists(layout.job_file("00000000feedface")));     // named as ours, but not ours
  const json again = json::parse(sweep_test::read_file(skipped.summary_json));
  CHECK(again.at("complete") == false);
  REQUIRE(again.at("failed").size() == 1);
  CHECK(again.at("failed")[0].at("error") == "injected");
}

TEST_CASE("table.csv has no always-empty column, a dictionary and provenance beside it",
          "[sweep][aggregator]") {
  sweep_test::TempDir dir("dict");
  // Two platoons of 2 and 3 followers, no coordination: no stability columns, 3 link columns.
  const json j = json::parse(R"({
    "name": "dict", "base": {"followers": 2, "T": 10, "coordination": "none"},
    "axes": [{"field": "followers", "values": [2, 3]}, {"field": "D0", "values": [5.25]}],
    "samples": 4, "seed": 7})");
  const SweepPlan plan = plan_sweep(sweep_from_json(j, "dict.json"));
  REQUIRE(plan.jobs.size() == 2);
  CHECK(sweep_link_columns(plan) == 3);
  std::vector<JobRecord> records(2);
  for (std::size_t k = 0; k < 2; ++k) {
    records[k].index = k;
    records[k].stability = job_stability(plan.jobs[k].experiment);
  }
  records[0].tallies = {hand_tally()};
  Tally three(3);
  three.add_sample(1, 2.0);
  three.add_collision(3, 4.05, 2.0);
  records[1].tallies = {three};
  // The full table has the stability columns, empty in every row.
  const CsvTable full = sweep_table(plan, records);
  CHECK(full.columns() == sweep_table_columns(3));
  REQUIRE(full.column_index("stability_lhs1") < full.columns().size());

  const ResultLayout layout{dir.path(), "dict"};
  layout.prepare(true, "dict.json");
  AggregateOptions opt;
  opt.sweep_file = "dict.json";
  const AggregateResult out = write_sweep_outputs(plan, records, layout, opt);
  const std::string csv = sweep_test::read_file(out.table_csv);
  const std::string header = csv.substr(0, csv.find('\n'));
  CHECK_THAT(header, !Catch::Contains("stability_lhs1") &&
                         !Catch::Contains("gains_in_stability_region") &&
                         !Catch::Contains("pmf_values") && Catch::Contains("link_collisions_3") &&
                         Catch::Contains("collision_time_q50"));
  // Rows: every kept column has a value in some row; the 2-follower job leaves link 3 empty.
  std::vector<std::string> cols, row0, row1;
  {
    std::stringstream ss(csv);
    std::string line;
    const auto split = [](const std::string& l) {
      std::vector<std::string> c;
      std::string cell;
      std::stringstream s(l);
      while (std::getline(s, cell, ',')) c.push_back(cell);
      if (!l.empty() && l.back() == ',') c.push_back("");
      return c;
    };
    std::getline(ss, line);
    cols = split(line);
    std::getline(ss, line);
    row0 = split(line);
    std::getline(ss, line);
    row1 = split(line);
  }
  REQUIRE(row0.size() == cols.size());
  REQUIRE(row1.size() == cols.size());
  for (std::size_t c = 0; c < cols.size(); ++c) {
    INFO(cols[c]);
    CHECK(!(row0[c].empty() && row1[c].empty()));
  }
  const auto at = [&](const std::vector<std::string>& row, const char* name) {
    return row[static_cast<std::size_t>(std::find(cols.begin(), cols.end(), name) - cols.begin())];
  };
  CHECK(at(row0, "link_collisions_1") == "2");
  CHECK(at(row0, "link_collisions_3").empty());
  CHECK(at(row1, "link_collisions_3") == "1");
  CHECK(at(row0, "collision_time_q50").empty());  // hand_tally has counts but no events
  CHECK(num(at(row1, "collision_time_max")) == 4.05);

  // The dictionary: every column of the CSV, in order, with unit and description.
  const json dict = json::parse(sweep_test::read_file(out.table_dictionary));
  CHECK(out.table_dictionary.filename() == "table.columns.json");
  CHECK(dict.at("table") == "table.csv");
  CHECK(dict.at("provenance") == "table.provenance.json");
  REQUIRE(dict.at("columns").size() == cols.size());
  for (std::size_t c = 0; c < cols.size(); ++c) {
    CHECK(dict.at("columns")[c].at("name") == cols[c]);
    CHECK(dict.at("columns")[c].contains("unit"));
    CHECK_FALSE(dict.at("columns")[c].at("description").get<std::string>().empty());
  }
  const auto dropped = dict.at("dropped_columns").get<std::vector<std::string>>();
  for (const char* c : {"gains_in_stability_region", "stability_lhs1", "stability_lhs2"})
    CHECK(std::find(dropped.begin(), dropped.end(), c) != dropped.end());
  // A column added after the published tables whose feature no job uses (a blank_at_default
  // field such as sensors.period at its default; the rare-event columns of a crude sweep of any
  // collision: io/csv_table.h, column_in_use) is listed neither as kept nor as dropped, so that
  // the old tables keep their dictionary byte for byte.
  const Experiment crude;
  std::size_t unlisted = 0, blank_fields = 0, rare = 0;
  for (const FieldSpec& f : experiment_fields())
    if (f.blank_at_default && !f.column.empty()) ++blank_fields;
  for (const auto& c : sweep_table_columns(3)) {
    if (column_in_use(c, crude)) continue;
    CHECK(std::find(dropped.begin(), dropped.end(), c) == dropped.end());
    CHECK(std::find(cols.begin(), cols.end(), c) == cols.end());
    ++unlisted;
    rare += c.rfind("is_", 0) == 0 || c.rfind("link_p_", 0) == 0 ? 1 : 0;
  }
  CHECK(blank_fields >= 3);  // sensors_period, sampling_method, event_at_or_behind
  CHECK(rare > 0);
  CHECK(unlisted > blank_fields + rare);
  CHECK(dropped.size() + cols.size() + unlisted == sweep_table_columns(3).size());

  // The provenance: the build, the run and the sweep.
  const json prov = json::parse(sweep_test::read_file(out.table_provenance));
  for (const char* key : {"tool_version", "git_commit", "model_version", "schema_version", "date",
                          "host", "kernel_isa"})
    CHECK(prov.contains(key));
  CHECK(prov.at("sweep") == "dict");
  CHECK(prov.at("sweep_file") == "dict.json");
  CHECK(prov.at("seed") == 7);
  CHECK(prov.at("samples") == 4);
  CHECK(prov.at("table") == "table.csv");
  CHECK(prov.at("complete") == true);
  // summary.json names both, and its table is the CSV's.
  const json summary = json::parse(sweep_test::read_file(out.summary_json));
  CHECK(summary.at("tables").at("table").at("dictionary") == "table.columns.json");
  CHECK(summary.at("tables").at("table").at("provenance") == "table.provenance.json");
  CHECK(summary.at("tables").at("table").at("columns").get<std::vector<std::string>>() == cols);
  CHECK(summary.at("figures").empty());

  // With coordination the stability columns have values and stay.
  json k = j;
  k["base"]["coordination"] = "cacc";
  const SweepPlan cacc = plan_sweep(sweep_from_json(k, "dict.json"));
  for (std::size_t i = 0; i < 2; ++i) records[i].stability = job_stability(cacc.jobs[i].experiment);
  const AggregateResult again = write_sweep_outputs(cacc, records, layout, opt);
  const std::string csv2 = sweep_test::read_file(again.table_csv);
  CHECK_THAT(csv2.substr(0, csv2.find('\n')), Catch::Contains("stability_lhs1"));
}

TEST_CASE("summary.json hands the figures and the fields they may name to the plot script",
          "[sweep][aggregator]") {
  sweep_test::TempDir dir("sumfig");
  const json j = json::parse(R"({
    "name": "sumfig", "base": {"followers": 2, "T": 10, "kv": 0.9, "options": {"integrator": "exact"}},
    "axes": [{"field": "d", "values": [2, 4]}, {"field": "D0", "values": [5.25, 6.25]}],
    "figures": [{"name": "P_d", "x": "D0", "y": ["p_collision"], "color": "d"}],
    "samples": 4})");
  const SweepPlan plan = plan_sweep(sweep_from_json(j, "sumfig.json"));
  std::vector<JobRecord> records(2);
  for (std::size_t k = 0; k < 2; ++k) {
    records[k].index = k;
    records[k].tallies = {hand_tally(), hand_tally()};
    records[k].stability = job_stability(plan.jobs[k].experiment);
  }
  const ResultLayout layout{dir.path(), "sumfig"};
  layout.prepare(true, "sumfig.json");
  AggregateOptions opt;
  opt.sweep_file = "sumfig.json";
  const AggregateResult out = write_sweep_outputs(plan, records, layout, opt);
  const json summary = json::parse(sweep_test::read_file(out.summary_json));
  REQUIRE(summary.at("figures").size() == 1);
  CHECK(summary.at("figures")[0].at("color").at("column") == "d");
  const json fields = summary.at("figure_fields");
  const auto has = [&](const char* field, const char* column) {
    return std::any_of(fields.begin(), fields.end(), [&](const json& f) {
      return f.at("field") == field && f.at("column") == column;
    });
  };
  CHECK(has("followers", "followers"));            // written in the base
  CHECK(has("options.integrator", "integrator"));  // a nested base key
  CHECK(has("kv", "kv"));
  CHECK(has("d", "d"));                    // varying
  CHECK_FALSE(has("samples", "samples"));  // n and the seed are said apart
}
