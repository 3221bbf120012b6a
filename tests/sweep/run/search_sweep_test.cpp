// A sweep's design searches: every answer and bracket agrees with a threshold test run
// independently at every grid value (an ordinary threshold sweep with the field as an axis);
// probes are those sweep's jobs (the same ids), so after it the search computes nothing; two
// targets on one field share blocks, yet each gets the answer it gets alone; the tables are the
// same on 1 and 2 threads and on a rerun, which computes nothing; "none in the grid" is said.

#include "sweep/run/search_sweep.h"

#include <catch2/catch.hpp>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "model/validate.h"
#include "sweep/output/search_table.h"
#include "sweep/plan/sweep_plan.h"
#include "sweep/run/sweep_runner.h"
#include "sweep/spec/sweep_spec.h"
#include "sweep/run/threshold_target.h"
#include "sweep/sweep_run_util.h"
#include "sweep/sweep_test_util.h"

using namespace platoon;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

const std::vector<double> kGrid = {0.5, 1, 2, 3, 4, 6, 8, 12};  // K = 1 + 3 = 4

//! A small platoon (4 followers, 6 s) where P falls with d: at D0 = 4.75 it meets P <= 0.05 at
//! a small d, at 5.75 near the grid's top, at 7.75 nowhere on it.
json search_sweep(const json& searches) {
  json j = json::parse(R"({"name": "find",
    "base": {"coordination": "cacc", "followers": 4, "T": 6, "h": 0.02},
    "axes": [{"field": "r", "values": [1, 2]},
             {"field": "D0", "values": [4.75, 5.75, 7.75]}],
    "seed": 5})");
  j["search"] = searches;
  return j;
}

json one_search(double p0) {
  json s = {{"field", "d"}, {"values", kGrid}, {"threshold", {{"at_most", p0}}}};
  s["threshold"]["max_samples"] = 4000;
  return s;
}

SearchSweepRun run_search(const SweepPlan& plan, const fs::path& results, int threads) {
  SweepRunOptions o;
  o.results_dir = results;
  o.threads = threads;
  return run_search_sweep(plan, plan_search_cases(plan), o);
}

}  // namespace

TEST_CASE("a search sweep's answers are those of a threshold test at every grid value",
          "[sweep][search]") {
  sweep_test::TempDir dir("search-grid");
  const SweepPlan plan =
      plan_sweep(sweep_from_json(search_sweep(json::array({one_search(0.05)})), "find.json"));
  REQUIRE(plan.jobs.size() == 2u);  // the combinations r = 1, 2
  // Independently: an ordinary threshold sweep at the probes' confidence, d an axis.
  const ThresholdSpec probe = probe_target(plan.spec.searches[0].threshold, kGrid.size());
  REQUIRE(probe.confidence == Approx(1 - 0.05 / 4));
  json full = search_sweep(nullptr);
  full.erase("search");
  full["axes"].push_back({{"field", "d"}, {"values", kGrid}});
  full["threshold"] = {{"at_most", 0.05}, {"confidence", probe.confidence}, {"max_samples", 4000}};
  const SweepPlan fplan = plan_sweep(sweep_from_json(full, "full.json"));
  const SweepRunSummary fs_ = sweep_test::run_on_threads(fplan, dir.path(), 2);
  REQUIRE(fs_.records.size() == fplan.jobs.size());
  // met[(r, D0)][grid index], and the job ids of each (r, d).
  std::map<std::pair<int, double>, std::vector<bool>> met;
  std::set<std::string> full_ids;
  for (const JobRecord& rec : fs_.records) {
    const SweepJob& job = fplan.jobs[rec.index];
    full_ids.insert(job.id);
    const int r = job.varying["r"].get<int>();
    const double d = job.varying["d"].get<double>();
    const std::size_t i = std::find(kGrid.begin(), kGrid.end(), d) - kGrid.begin();
    for (std::size_t p = 0; p < job.experiment.D0_mps2.size(); ++p) {
      auto& m = met[{r, job.experiment.D0_mps2[p]}];
      m.resize(kGrid.size());
      m[i] = threshold_point(probe, rec.block_sums[p]).met(probe);
    }
  }
  const SearchSweepRun run = run_search(plan, dir.path(), 1);
  CHECK(run.blocks.samples_computed == 0);  // every probe is a job of the full grid, cached
  REQUIRE(run.cases.size() == 6u);
  std::size_t answered = 0, none = 0;
  for (const SearchCase& c : run.cases) {
    const int r = plan.jobs[c.job].varying["r"].get<int>();
    const std::vector<bool>& m = met.at({r, c.D0});
    std::size_t first = kGrid.size();
    for (std::size_t i = kGrid.size(); i-- > 0 && m[i];) first = i;  // the passing run at the top
    for (std::size_t i = 0; i < first; ++i) CHECK(!m[i]);  // monotone here: the grid agrees
    INFO("r = " << r << ", D0 = " << c.D0);
    CHECK(c.result.probes.size() <= 4u);
    for (const std::string& id : c.probe_ids) CHECK(full_ids.count(id) == 1);
    if (first == kGrid.size()) {
      ++none;
      CHECK(!c.result.answer);
      CHECK(c.result.probes.size() == 1u);
      CHECK(c.result.last_failing == std::optional<std::size_t>(kGrid.size() - 1));
    } else {
      ++answered;
      REQUIRE(c.result.answer);
      CHECK(*c.result.answer == first);
      CHECK(c.result.first_passing == c.result.answer);
      if (first > 0) CHECK(c.result.last_failing == std::optional<std::size_t>(first - 1));
      if (first == 0) CHECK(!c.result.last_failing);
    }
    for (const SearchProbe& p : c.result.probes) CHECK(p.met == m[p.index]);
  }
  CHECK(answered >= 2);  // the case covers both outcomes
  CHECK(none >= 1);
  // The table says "none in the grid" where the favourable end's probe showed P above p0, and
  // "undecided" where it did not (issue 36: never "none" without a failing probe), and leaves
  // the answer empty there.
  const CsvTable t = search_answer_table(plan, run);
  const std::size_t a = t.column_index("answer"), res = t.column_index("result");
  REQUIRE(a < t.columns().size());
  for (std::size_t k = 0; k < t.rows().size(); ++k) {
    const SearchResult& r = run.cases[k].result;
    if (!r.answer)
      CHECK(r.none_shown == (r.probes.front().point.verdict == ThresholdVerdict::above));
    const std::string want = r.answer ? "answer" : r.none_shown ? "none in the grid" : "undecided";
    CHECK(t.rows()[k][res] == want);
    CHECK(t.rows()[k][a].empty() == !r.answer);
  }
}

TEST_CASE(
    "search sweeps: the same on 1 and 2 threads, a rerun computes nothing, and two "
    "targets sharing blocks each get their own answer",
    "[sweep][search]") {
  const json both = json::array({one_search(0.05), one_search(0.2)});
  const SweepPlan plan = plan_sweep(sweep_from_json(search_sweep(both), "find.json"));
  sweep_test::TempDir one("search-1"), two("search-2");
  const SearchSweepRun r1 = run_search(plan, one.path(), 1);
  const SearchSweepRun r2 = run_search(plan, two.path(), 2);
  CHECK(r1.blocks.samples_computed > 0);
  CHECK(search_answer_table(plan, r1).to_string() == search_answer_table(plan, r2).to_string());
  CHECK(search_probe_table(plan, r1).to_string() == search_probe_table(plan, r2).to_string());
  CHECK(search_json(plan, r1)["searches"] == search_json(plan, r2)["searches"]);
  const SearchSweepRun again = run_search(plan, one.path(), 2);
  CHECK(again.blocks.samples_computed == 0);
  CHECK(again.blocks.computed == 0);
  CHECK(search_probe_table(plan, again).to_string() == search_probe_table(plan, r1).to_string());
  // Each target alone, in a fresh folder: the same probes, verdicts and n.
  for (std::size_t s = 0; s < 2; ++s) {
    sweep_test::TempDir alone("search-alone");
    const SweepPlan p = plan_sweep(sweep_from_json(search_sweep(json::array({both[s]})), "a.json"));
    const SearchSweepRun r = run_search(p, alone.path(), 2);
    std::size_t k = 0;
    for (const SearchCase& c : r1.cases) {
      if (c.search != s) continue;
      const SearchCase& d = r.cases.at(k++);
      REQUIRE(c.result.probes.size() == d.result.probes.size());
      CHECK(c.result.answer == d.result.answer);
      CHECK(c.result.last_failing == d.result.last_failing);
      for (std::size_t i = 0; i < c.result.probes.size(); ++i) {
        CHECK(c.result.probes[i].value == d.result.probes[i].value);
        CHECK(c.result.probes[i].point.samples == d.result.probes[i].point.samples);
        CHECK(c.result.probes[i].point.collided == d.result.probes[i].point.collided);
      }
    }
    CHECK(k == r.cases.size());
  }
}

TEST_CASE("a probe is the combination's experiment with the field set", "[sweep][search]") {
  const SweepPlan plan =
      plan_sweep(sweep_from_json(search_sweep(json::array({one_search(0.05)})), "find.json"));
  const SweepJob job =
      search_probe_job(plan.spec, plan.spec.searches[0], plan.jobs[1], 3.0, {5.75}, 4000);
  CHECK(job.experiment.scenario.d_m == 3.0);
  CHECK(job.experiment.scenario.r == plan.jobs[1].experiment.scenario.r);
  CHECK(job.experiment.D0_mps2 == std::vector<double>{5.75});
  CHECK(job.varying["d"] == 3.0);
  CHECK(job.varying["r"] == plan.jobs[1].varying["r"]);
  // Its id is the id the same experiment has as a job of an ordinary sweep.
  json fixed = search_sweep(nullptr);
  fixed.erase("search");
  fixed["base"]["d"] = 3;
  fixed["base"]["r"] = plan.jobs[1].varying["r"];
  fixed["axes"] = json::array({json{{"field", "D0"}, {"values", {5.75}}}});
  CHECK(plan_sweep(sweep_from_json(fixed, "f.json")).jobs.at(0).id == job.id);
}

namespace {

//! The rows of a CSV file (no quoted cells: the search tables write none) as column -> text.
std::vector<std::map<std::string, std::string>> read_rows(const std::string& text) {
  std::vector<std::vector<std::string>> lines;
  std::string cell;
  lines.emplace_back();
  for (const char c : text) {
    if (c == ',' || c == '\n') {
      lines.back().push_back(cell);
      cell.clear();
      if (c == '\n') lines.emplace_back();
    } else {
      cell += c;
    }
  }
  std::vector<std::map<std::string, std::string>> rows;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    if (lines[i].empty()) continue;
    REQUIRE(lines[i].size() == lines[0].size());
    std::map<std::string, std::string> row;
    for (std::size_t k = 0; k < lines[0].size(); ++k) row[lines[0][k]] = lines[i][k];
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

TEST_CASE("the published design_spacing answers are reproduced (one combination, one D0)",
          "[sweep][search][published]") {
  const std::string source = PLATOON_SOURCE_DIR;
  SweepPlan plan = plan_sweep(load_sweep_file(source + "/sweeps/design_spacing.json"));
  // The combination and D0 re-run: r = 1 on the paper's setup at D0 = 8.75, whose probes decide
  // in few blocks (about 42,000 samples in all); its d searches find none in the grid, its hw
  // searches an answer. Every column of its four published rows is compared as text.
  constexpr double kD0 = 8.75;
  std::size_t k = 0;
  while (!(plan.jobs.at(k).varying["r"] == 1 && plan.jobs.at(k).varying["comms.beacon"] == 0)) ++k;
  SweepJob combo = plan.jobs[k];
  combo.index = 0;
  combo.experiment.D0_mps2 = {kD0};
  plan.jobs = {combo};
  sweep_test::TempDir dir("search-published");
  const SearchSweepRun run = run_search(plan, dir.path(), 2);
  const auto mine = read_rows(search_answer_table(plan, run).to_string());
  const auto published =
      read_rows(sweep_test::read_file(source + "/results/published/design_spacing/table.csv"));
  REQUIRE(mine.size() == plan.spec.searches.size());
  for (const auto& row : mine) {
    std::size_t matched = 0;
    for (const auto& p : published) {
      if (p.at("search") != row.at("search") || p.at("D0") != row.at("D0") ||
          p.at("combination_id") != row.at("combination_id"))
        continue;
      ++matched;
      for (const auto& [column, text] : p) {
        INFO(row.at("search") << ": " << column);
        CHECK(row.at(column) == text);
      }
    }
    CHECK(matched == 1);
  }
}

TEST_CASE("a search over a field the experiment does not use is refused before any work",
          "[sweep][search]") {
  const auto error_of = [](const json& j) {
    try {
      plan_search_cases(plan_sweep(sweep_from_json(j, "find.json")));
    } catch (const FieldError& e) {
      CHECK(e.field() == "search[0].values");
      return e.detail();
    }
    return std::string();
  };
  // Every follower connected: validation refuses a penetration, naming the value searched.
  json j = search_sweep(json::array({one_search(0.05)}));
  j["search"][0]["field"] = "vehicles.penetration";
  j["search"][0]["values"] = {0.5, 0.8, 1};
  CHECK_THAT(error_of(j), Catch::Contains("vehicles.penetration = 0.5") &&
                              Catch::Contains("vehicles.connected"));
  // Without coordination the gains are unused and written as one value: every grid value is the
  // same experiment, and the search would have nothing to find.
  json none = j;
  none["base"]["coordination"] = "none";
  none["axes"] = json::array({json{{"field", "D0"}, {"values", {5.75}}}});
  none["search"][0]["field"] = "ka";
  none["search"][0]["values"] = {0.1, 0.2, 0.4};
  CHECK_THAT(error_of(none), Catch::Contains("same experiment"));
  // With penetration in use, the cases are planned: 2 combinations x 3 D0.
  j["base"]["vehicles"] = {{"connected", "penetration"}, {"penetration", 0.8}};
  CHECK(plan_search_cases(plan_sweep(sweep_from_json(j, "find.json"))).size() == 6u);
}
