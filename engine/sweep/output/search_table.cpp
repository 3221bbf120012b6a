#include "sweep/output/search_table.h"

#include <fmt/format.h>

#include <stdexcept>

#include "core/version.h"
#include "io/atomic_file.h"
#include "io/column_dictionary.h"
#include "io/field_registry.h"
#include "sweep/cache/cache_layout.h"
#include "sweep/output/aggregator.h"
#include "sweep/output/sweep_setup.h"

namespace platoon {

namespace {

//! The text of "none in the grid": no grid value was shown to meet the target, and the grid's
//! favourable end was shown to fail it.
constexpr const char* kNone = "none in the grid";

//! The result column: answer, "within the zone" (the answer passed by a zone verdict), "none in
//! the grid", or "undecided" (no answer, and nothing shown to fail: the favourable end's probe
//! was capped or claimed nothing).
std::string result_text(const SearchResult& r) {
  if (r.answer) return r.answer_in_zone ? "within the zone" : "answer";
  return r.none_shown ? kNone : "undecided";
}

//! The estimate of P at a bracket end: the last probe at that grid value (its deciding one).
std::optional<double> bracket_p(const SearchResult& r, const std::optional<std::size_t>& i) {
  std::optional<double> out;
  if (i)
    for (const SearchProbe& p : r.probes)
      if (p.index == *i) out = p.point.estimate;
  return out;
}

std::string bracket_estimate(const SearchResult& r, const std::optional<std::size_t>& i) {
  const std::optional<double> p = bracket_p(r, i);
  return p ? CsvTable::number(*p) : "";
}

nlohmann::json bracket_json(const SearchResult& r, const std::optional<std::size_t>& i) {
  const std::optional<double> p = bracket_p(r, i);
  return p ? nlohmann::json(*p) : nlohmann::json(nullptr);
}

//! The CSV column of a varying field (the registry's, else the path with '.' as '_').
std::string field_column(const std::string& field) {
  const FieldSpec* f = find_field(field);
  if (f && !f->column.empty()) return f->column;
  std::string c = field;
  for (char& ch : c)
    if (ch == '.') ch = '_';
  return c;
}

std::string cell(const nlohmann::json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number()) return CsvTable::number(v.get<double>());
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  return v.dump();
}

std::string index_cell(const std::vector<double>& grid, const std::optional<std::size_t>& i) {
  return i ? CsvTable::number(grid[*i]) : "";
}

const char* claim_text(const ThresholdSpec& t) {
  return t.side == ThresholdSide::at_most ? "<=" : ">=";
}

//! The error control as one sentence (the same in the tables and search.json; no commas, so
//! that the CSV cell needs no quotes).
std::string error_control(const SearchSpec& s, const SearchResult& r) {
  return fmt::format(
      "alpha = {:g} split over at most K = {} probes (1 + ceil(log2 {})) each at confidence "
      "{:.6g}: by the union bound every probe of this row is right with probability at least {:g} "
      "(not adjusted across rows)",
      1 - s.threshold.confidence, r.max_probes, s.grid.size(), r.probe_confidence,
      s.threshold.confidence);
}

std::vector<std::string> combination_columns(const SweepPlan& plan) {
  std::vector<std::string> out;
  for (const std::string& f : plan.spec.varying_fields()) out.push_back(field_column(f));
  return out;
}

std::vector<std::string> combination_cells(const SweepPlan& plan, const SweepJob& combo) {
  std::vector<std::string> out;
  for (const std::string& f : plan.spec.varying_fields())
    out.push_back(combo.varying.contains(f) ? cell(combo.varying[f]) : "");
  return out;
}

std::vector<std::string> joined(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

//! "12:below@1500 7:undecided@20000 ...": every probe as value:verdict@n, in order.
std::string probe_path(const SearchResult& r) {
  std::string s;
  for (const SearchProbe& p : r.probes)
    s += fmt::format("{}{}:{}@{}", s.empty() ? "" : " ", CsvTable::number(p.value),
                     threshold_verdict_name(p.point.verdict), p.point.samples);
  return s;
}

std::string contradiction_text(const SearchResult& r) {
  std::string s;
  for (const auto& [i, j] : r.contradictions)
    s += fmt::format("{}{}<>{}", s.empty() ? "" : " ", CsvTable::number(r.probes[i].value),
                     CsvTable::number(r.probes[j].value));
  return s;
}

std::int64_t probe_samples(const SearchResult& r) {
  std::int64_t n = 0;
  for (const SearchProbe& p : r.probes) n += p.point.samples;
  return n;
}

//! Writes `table` (its empty columns left out) and its dictionary as <stem>.csv and
//! <stem>.columns.json.
void write_table(const ResultLayout& layout, const std::string& stem, const CsvTable& table) {
  const std::filesystem::path dir = layout.sweep_dir();
  std::vector<std::string> dropped;
  const CsvTable t = table.without_empty_columns(&dropped);
  std::vector<ColumnDoc> docs;
  for (const std::string& c : t.columns()) docs.push_back(search_column_doc(c));
  layout.write(dir / (stem + ".csv"), t.to_string());
  layout.write(
      dir / (stem + ".columns.json"),
      column_dictionary_json(stem + ".csv", kTableProvenanceFile, docs, dropped).dump(1) + "\n");
}

}  // namespace

CsvTable search_answer_table(const SweepPlan& plan, const SearchSweepRun& run) {
  CsvTable t(joined(
      joined({"search", "field", "want", "claim", "p0", "confidence"}, combination_columns(plan)),
      {"D0", "answer", "result", "last_failing", "first_passing", "grid_min", "grid_max", "probes",
       "probe_samples", "max_probes", "probe_confidence", "max_samples", "contradictions",
       "probe_path", "contradicting_probes", "combination_id", "error_control", "p_last_failing",
       "p_first_passing"}));
  for (const SearchCase& c : run.cases) {
    const SearchSpec& s = plan.spec.searches.at(c.search);
    const SearchResult& r = c.result;
    const SweepJob& combo = plan.jobs.at(c.job);
    t.add_row(
        joined(joined({s.name, s.field, search_want_name(s.want), claim_text(s.threshold),
                       CsvTable::number(s.threshold.p0), CsvTable::number(s.threshold.confidence)},
                      combination_cells(plan, combo)),
               {CsvTable::number(c.D0), index_cell(s.grid, r.answer), result_text(r),
                index_cell(s.grid, r.last_failing), index_cell(s.grid, r.first_passing),
                CsvTable::number(s.grid.front()), CsvTable::number(s.grid.back()),
                std::to_string(r.probes.size()), std::to_string(probe_samples(r)),
                std::to_string(r.max_probes), CsvTable::number(r.probe_confidence),
                std::to_string(s.threshold.max_samples), std::to_string(r.contradictions.size()),
                probe_path(r), contradiction_text(r), combo.id, error_control(s, r),
                bracket_estimate(r, r.last_failing), bracket_estimate(r, r.first_passing)}));
  }
  return t;
}

namespace {

//! Whether some probe was decided on importance-weighted samples: then the probe table and
//! search.json name each probe's sequence (a crude search's files keep their layout).
bool weighted_probes(const SearchSweepRun& run) {
  for (const SearchCase& c : run.cases)
    for (const SearchProbe& p : c.result.probes)
      if (p.point.sequence != PSequence::beta_binomial) return true;
  return false;
}

}  // namespace

CsvTable search_probe_table(const SweepPlan& plan, const SearchSweepRun& run) {
  const bool named = weighted_probes(run);
  std::vector<std::string> cols = {
      "D0",    "probe", "value",      "verdict",          "met",   "n", "collided",
      "cs_lo", "cs_hi", "stopped_by", "probe_confidence", "job_id"};
  if (named) cols.push_back("sequence");
  cols.push_back("estimate");
  CsvTable t(joined(joined({"search", "field"}, combination_columns(plan)), cols));
  for (const SearchCase& c : run.cases) {
    const SearchSpec& s = plan.spec.searches.at(c.search);
    for (std::size_t k = 0; k < c.result.probes.size(); ++k) {
      const SearchProbe& p = c.result.probes[k];
      std::vector<std::string> cells = {CsvTable::number(c.D0),
                                        std::to_string(k + 1),
                                        CsvTable::number(p.value),
                                        threshold_verdict_name(p.point.verdict),
                                        p.met ? "true" : "false",
                                        std::to_string(p.point.samples),
                                        std::to_string(p.point.collided),
                                        CsvTable::number(p.point.cs.lo),
                                        CsvTable::number(p.point.cs.hi),
                                        p.point.stopped_by(),
                                        CsvTable::number(c.result.probe_confidence),
                                        c.probe_ids.at(k)};
      if (named) cells.push_back(p_sequence_name(p.point.sequence));
      cells.push_back(CsvTable::number(p.point.estimate));
      t.add_row(
          joined(joined({s.name, s.field}, combination_cells(plan, plan.jobs.at(c.job))), cells));
    }
  }
  return t;
}

ColumnDoc search_column_doc(const std::string& column) {
  static const std::vector<ColumnDoc> docs = {
      {"search", "", "the search's name (the sweep's search[k].name)"},
      {"field", "", "the field searched (a dotted path into the experiment)"},
      {"want", "", "smallest or largest: which end of the grid the search wants"},
      {"claim", "", "<= (the claim P <= p0, threshold at_most) or >= (P >= p0, at_least)"},
      {"p0", "1", "the threshold of the collision probability P"},
      {"confidence", "1",
       "the search's confidence: with probability at least this no probe's verdict is wrong"},
      {"D0", "m/s^2", "the leader's deceleration"},
      {"answer", "",
       "the first grid value (from the unfavourable end) shown to meet the claim, or within the "
       "zone, in the field's unit; empty when no grid value was (result: none in the grid, or "
       "undecided)"},
      {"result", "",
       "answer; within the zone (the answer's probe ended inside [p0 - zone, p0 + zone]); none in "
       "the grid (the grid's favourable end was shown to fail the claim); undecided (no value "
       "shown to meet it and none shown to fail)"},
      {"p_last_failing", "1", "the estimate of P at the bracket's last failing value"},
      {"p_first_passing", "1", "the estimate of P at the bracket's first passing value"},
      {"estimate", "1",
       "P's estimate at the probe's n (the weighted mean under importance sampling)"},
      {"last_failing", "",
       "bracket: the grid value next to the answer that failed (undecided or the other side), in "
       "the field's unit; empty when the answer is the grid's first value"},
      {"first_passing", "", "bracket: the first grid value passing (= answer), field's unit"},
      {"grid_min", "", "the grid's smallest value, in the field's unit"},
      {"grid_max", "", "the grid's largest value, in the field's unit"},
      {"probes", "1", "threshold tests run by this bisection"},
      {"probe_samples", "1", "the n of its probes, summed"},
      {"max_probes", "1", "K = 1 + ceil(log2(grid size)): the most probes a bisection runs"},
      {"probe_confidence", "1",
       "each probe's confidence, 1 - (1 - confidence) / K (alpha split evenly over the probes)"},
      {"max_samples", "1", "cap on a probe's n"},
      {"contradictions", "1",
       "pairs of probes whose confidence sequences contradict the assumed monotone P (0: none)"},
      {"probe_path", "", "every probe in order, as value:verdict@n"},
      {"contradicting_probes", "", "the contradicting pairs, as value<>value"},
      {"combination_id", "",
       "the job id of the combination's experiment at the base's value of the field"},
      {"error_control", "", "how the error is controlled across the probes, in words"},
      {"probe", "1", "the probe's place in the bisection's order (1 = the grid's favourable end)"},
      {"value", "", "the grid value probed, in the field's unit"},
      {"verdict", "",
       "below, above, within_zone or undecided: where P lies against p0 at the probe's n"},
      {"met", "", "whether the probe met the claim (true/false)"},
      {"n", "1", "samples the probe's sequence has seen"},
      {"collided", "1", "samples with a collision among them"},
      {"cs_lo", "1", "lower end of the anytime-valid confidence sequence of P at n"},
      {"cs_hi", "1", "upper end of the anytime-valid confidence sequence of P at n"},
      {"stopped_by", "",
       "decided (the sequence excluded p0), zone (inside the indifference zone), no event (an "
       "importance probe that saw no event: the value is probed again by crude sampling) or "
       "max_samples (the cap came first)"},
      {"job_id", "", "the probe's job id (the block cache's unit: the experiment at this value)"},
      {"sequence", "",
       "which sequence decided the probe: beta-binomial (crude) or asymptotic-weighted "
       "(importance sampling; valid only as n grows); present when some probe is weighted"},
  };
  for (const ColumnDoc& d : docs)
    if (d.name == column) return d;
  for (const FieldSpec& f : experiment_fields())
    if (!f.key.empty() && field_column(f.key) == column) return {column, f.unit, f.help};
  throw std::invalid_argument("not a column of a search table: " + column);
}

nlohmann::json search_json(const SweepPlan& plan, const SearchSweepRun& run) {
  const bool weighted = weighted_probes(run);
  nlohmann::json searches = nlohmann::json::array();
  for (std::size_t k = 0; k < plan.spec.searches.size(); ++k) {
    const SearchSpec& s = plan.spec.searches[k];
    nlohmann::json j = search_to_json(s);
    j["max_probes"] = search_max_probes(s.grid.size());
    j["probe_confidence"] = probe_target(s.threshold, s.grid.size()).confidence;
    j["cases"] = nlohmann::json::array();
    std::size_t answered = 0, contradicted = 0, cases = 0, none = 0;
    for (const SearchCase& c : run.cases) {
      if (c.search != k) continue;
      const SearchResult& r = c.result;
      const auto value = [&](const std::optional<std::size_t>& i) {
        return i ? nlohmann::json(s.grid[*i]) : nlohmann::json(nullptr);
      };
      ++cases;
      answered += r.answer ? 1 : 0;
      none += !r.answer && r.none_shown ? 1 : 0;
      contradicted += r.contradictions.empty() ? 0 : 1;
      j["error_control"] = error_control(s, r);
      nlohmann::json probes = nlohmann::json::array();
      for (std::size_t p = 0; p < r.probes.size(); ++p) {
        const SearchProbe& pr = r.probes[p];
        probes.push_back({{"value", pr.value},
                          {"verdict", threshold_verdict_name(pr.point.verdict)},
                          {"met", pr.met},
                          {"n", pr.point.samples},
                          {"collided", pr.point.collided},
                          {"cs", {pr.point.cs.lo, pr.point.cs.hi}},
                          {"stopped_by", pr.point.stopped_by()},
                          {"estimate", pr.point.estimate},
                          {"crude_fallback", pr.crude},
                          {"job_id", c.probe_ids.at(p)}});
        if (weighted) probes.back()["sequence"] = p_sequence_name(pr.point.sequence);
      }
      nlohmann::json contradictions = nlohmann::json::array();
      for (const auto& [a, b] : r.contradictions)
        contradictions.push_back({r.probes[a].value, r.probes[b].value});
      const SweepJob& combo = plan.jobs.at(c.job);
      j["cases"].push_back({{"combination", combo.varying},
                            {"combination_id", combo.id},
                            {"D0", c.D0},
                            {"answer", value(r.answer)},
                            {"result", result_text(r)},
                            {"last_failing", value(r.last_failing)},
                            {"first_passing", value(r.first_passing)},
                            {"p_last_failing", bracket_json(r, r.last_failing)},
                            {"p_first_passing", bracket_json(r, r.first_passing)},
                            {"probes", probes},
                            {"contradictions", contradictions}});
    }
    j["counts"] = {{"cases", cases},
                   {"answered", answered},
                   {"none_in_the_grid", none},
                   {"undecided", cases - answered - none},
                   {"with_contradictions", contradicted}};
    searches.push_back(j);
  }
  return {{"searches", searches},
          {"varying_fields", plan.spec.varying_fields()},
          {"rounds", run.rounds},
          {"probe_jobs", run.probe_jobs},
          {"samples_used", run.samples_used},
          {"pilot_platoons", run.pilot_platoons},
          {"samples_computed", run.blocks.samples_computed},
          {"blocks",
           {{"reused", run.blocks.reused},
            {"computed", run.blocks.computed},
            {"extended", run.blocks.extended}}}};
}

void write_search_outputs(const SweepPlan& plan, const SearchSweepRun& run,
                          const ResultLayout& layout, const std::string& sweep_file,
                          const RunInfo& info, const std::vector<std::string>& overrides) {
  const std::filesystem::path dir = layout.sweep_dir();
  write_table(layout, "table", search_answer_table(plan, run));
  write_table(layout, "probes", search_probe_table(plan, run));
  nlohmann::json search = search_json(plan, run);
  nlohmann::json searches = nlohmann::json::array();
  std::int64_t cap = 0;
  for (const SearchSpec& s : plan.spec.searches) {
    searches.push_back(search_to_json(s));
    cap = std::max(cap, s.threshold.max_samples);
  }
  nlohmann::json p = provenance_to_json(info);
  p["table"] = "table.csv";
  p["dictionary"] = kTableDictionaryFile;
  p["probes"] = "probes.csv";
  p["summary"] = "summary.json";
  p["sweep"] = plan.spec.name;
  p["sweep_file"] = sweep_file;
  p["search"] = searches;
  p["samples"] = fmt::format("chosen per probe, at most {}", cap);
  p["seed"] = plan.spec.base.value("seed", std::uint64_t{0});
  p["jobs"] = plan.jobs.size();
  p["probe_jobs"] = run.probe_jobs;
  p["complete"] = true;
  layout.write(dir / kTableProvenanceFile, p.dump(1) + "\n");
  layout.write(dir / "search.json", search.dump(1) + "\n");
  nlohmann::json counts = nlohmann::json::array();
  for (const auto& s : search["searches"])
    counts.push_back({{"name", s["name"]}, {"counts", s["counts"]}});
  nlohmann::json summary = {
      {"schema_version", kSchemaVersion},
      {"model_version", kModelVersion},
      {"provenance", provenance_to_json(info)},
      {"sweep_file", sweep_file},
      {"name", plan.spec.name},
      {"description", plan.spec.description},
      {"varying_fields", plan.spec.varying_fields()},
      {"sweep", plan.spec.source},
      {"complete", true},
      {"block_samples", kBlockSamples},
      {"tables",
       {{"table", {{"file", "table.csv"}, {"dictionary", kTableDictionaryFile}}},
        {"probes", {{"file", "probes.csv"}, {"dictionary", "probes.columns.json"}}},
        {"search", {{"file", "search.json"}}}}},
      {"search",
       {{"searches", counts},
        {"rounds", run.rounds},
        {"probe_jobs", run.probe_jobs},
        {"samples_used", run.samples_used},
        {"pilot_platoons", run.pilot_platoons},
        {"samples_computed", run.blocks.samples_computed}}},
      {"setup", sweep_setup_json(plan)}};
  if (!overrides.empty()) summary["overrides"] = overrides;
  layout.write(dir / "summary.json", summary.dump(1) + "\n");
}

}  // namespace platoon
