#include "sweep/output/aggregator.h"

#include <fmt/format.h>

#include <algorithm>

#include "core/version.h"
#include "io/atomic_file.h"
#include "io/column_dictionary.h"
#include "io/field_registry.h"
#include "io/json_text.h"
#include "io/provenance.h"
#include "stats/metrics.h"
#include "sweep/cache/cache_layout.h"
#include "sweep/cache/regular_file.h"
#include "sweep/output/contrast.h"
#include "sweep/output/job_file.h"
#include "sweep/output/sweep_setup.h"
#include "sweep/output/threshold_table.h"
#include "sweep/run/precision_target.h"
#include "sweep/spec/json_path.h"
#include "sweep/sweep_log.h"

namespace platoon {

namespace fs = std::filesystem;

std::vector<std::string> sweep_table_columns(int links) {
  std::vector<std::string> c = {"job_id", "job_index"};
  for (auto& name : experiment_table_columns(links)) c.push_back(name);
  for (const char* name : {"gains_in_stability_region", "stability_lhs1", "stability_lhs2"})
    c.push_back(name);
  return c;
}

int sweep_link_columns(const SweepPlan& plan) {
  int links = 0;
  for (const auto& job : plan.jobs) links = std::max(links, job.experiment.scenario.followers);
  return links;
}

ColumnDoc sweep_column_doc(const std::string& column, bool precision_target) {
  if (std::optional<ColumnDoc> d = threshold_column_doc(column)) return *d;
  const auto doc = [&](std::string unit, std::string text) {
    return ColumnDoc{column, std::move(unit), std::move(text)};
  };
  if (column == "job_id")
    return doc("", "the job's id: the hash of its experiment without n and D0 (jobs/<id>.json)");
  if (column == "job_index") return doc("1", "the job's position in the sweep's plan, from 0");
  if (precision_target)
    if (std::optional<ColumnDoc> d = precision_column_doc(column)) return *d;
  if (column == "gains_in_stability_region")
    return doc("",
               "true when (ka, kv, kp) lie in the string-stability region for r (the paper's "
               "Fig. 4; a sufficient condition); empty without coordination");
  if (column == "stability_lhs1")
    return doc("1",
               "ktv / a1 + ktp / b1 of the region's first condition, <= 1 inside it; empty "
               "without coordination");
  if (column == "stability_lhs2")
    return doc("1",
               "ktv / a2 + ktp / b2 of the region's second condition, >= 1 inside it; empty "
               "without coordination");
  return experiment_column_doc(column);
}

CsvTable sweep_table(const SweepPlan& plan, const std::vector<JobRecord>& records) {
  const int links = sweep_link_columns(plan);
  std::vector<std::string> columns = sweep_table_columns(links);
  if (plan.spec.precision)
    for (auto& c : precision_table_columns()) columns.push_back(c);
  if (plan.spec.threshold)
    for (auto& c : threshold_table_columns()) columns.push_back(c);
  CsvTable table(columns);
  const std::size_t experiment_columns = experiment_table_columns(links).size();
  for (const auto& rec : records) {
    const SweepJob& job = plan.jobs.at(rec.index);
    const auto& target = plan.spec.precision;
    const auto& threshold = plan.spec.threshold;
    const CsvTable part = target ? precision_experiment_table(*target, job.experiment, rec.tallies,
                                                              rec.block_sums, links)
                          : threshold
                              ? threshold_experiment_table(*threshold, job.experiment, rec.tallies,
                                                           rec.block_sums, links)
                              : experiment_table(job.experiment, rec.tallies, links);
    const JobStability& st = rec.stability;
    for (const auto& cells : part.rows()) {
      // The experiment's columns, the stability columns, then a target's columns.
      std::vector<std::string> row = {job.id, std::to_string(job.index)};
      row.insert(row.end(), cells.begin(), cells.begin() + experiment_columns);
      row.push_back(st.applicable ? (st.inside ? "true" : "false") : "");
      row.push_back(st.applicable ? CsvTable::number(st.lhs1) : "");
      row.push_back(st.applicable ? CsvTable::number(st.lhs2) : "");
      row.insert(row.end(), cells.begin() + experiment_columns, cells.end());
      table.add_row(std::move(row));
    }
  }
  return table;
}

namespace {

//! A CSV cell back as JSON: numbers as numbers, true/false as booleans, "" and NA as null.
nlohmann::json cell_json(const std::string& cell) {
  if (cell.empty() || cell == "NA") return nullptr;
  if (cell == "true") return true;
  if (cell == "false") return false;
  char* end = nullptr;
  const double x = std::strtod(cell.c_str(), &end);
  if (end && *end == '\0' && end != cell.c_str()) {
    if (cell.find_first_of(".eE") == std::string::npos) {
      try {
        return std::stoll(cell);
      } catch (...) {
      }
    }
    return x;
  }
  return cell;
}

nlohmann::json table_json(const CsvTable& t, const std::string& file) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& r : t.rows()) {
    nlohmann::json row = nlohmann::json::array();
    for (const auto& c : r) row.push_back(cell_json(c));
    rows.push_back(std::move(row));
  }
  return {{"file", file}, {"columns", t.columns()}, {"rows", rows}};
}

//! What table.provenance.json holds: where the table came from (the build, the run, the sweep).
nlohmann::json table_provenance_json(const SweepPlan& plan, const AggregateOptions& options,
                                     const RunInfo& info, const std::vector<JobRecord>& records) {
  nlohmann::json p = provenance_to_json(info);
  p["table"] = "table.csv";
  p["dictionary"] = kTableDictionaryFile;
  p["summary"] = "summary.json";
  p["sweep"] = plan.spec.name;
  p["sweep_file"] = options.sweep_file.string();
  if (plan.spec.precision) {  // n is chosen per row (the table's samples); this is only the cap
    p["precision"] = precision_to_json(*plan.spec.precision);
  } else if (plan.spec.threshold) {  // likewise: the table's samples are the n each row used
    p["threshold"] = threshold_to_json(*plan.spec.threshold);
  } else {
    p["samples"] = plan.spec.base.value("samples", std::int64_t{0});
  }
  p["seed"] = plan.spec.base.value("seed", std::uint64_t{0});
  p["jobs"] = plan.jobs.size();
  p["jobs_done"] = records.size();
  p["complete"] = records.size() == plan.jobs.size();
  return p;
}

//! The fields a figure's footnote may name as fixed, with their columns: the base's keys as the
//! sweep file writes them (the rest are the documented defaults), then the varying ones.
nlohmann::json figure_fields(const SweepPlan& plan) {
  std::vector<std::string> fields;
  const auto add = [&](const std::string& f) {
    if (std::find(fields.begin(), fields.end(), f) == fields.end()) fields.push_back(f);
  };
  // (flattened into locals: a range over items() of a temporary would dangle)
  if (plan.spec.source.is_object() && plan.spec.source.contains("base") &&
      plan.spec.source.at("base").is_object()) {
    const nlohmann::json written = flatten_leaves(plan.spec.source.at("base"));
    for (const auto& [k, v] : written.items()) add(k);
  }
  for (const auto& f : plan.spec.varying_fields()) add(f);
  nlohmann::json out = nlohmann::json::array();
  for (const auto& f : fields) {
    const std::string column = figure_field_column(f);
    if (!column.empty() && column != "D0" && column != "samples" && column != "seed")
      out.push_back({{"field", f}, {"column", column}});
  }
  return out;
}

}  // namespace

namespace {

//! Stands for the jobs' array in the summary's tree until their text replaces it.
constexpr const char* kJobsPlaceholder = "\x01platoon-jobs\x01";

//! j.dump(1) as it reads nested `depth` levels deep in a dump(1) (JSON text has no raw newline
//! inside a string, so every line break is indentation).
std::string nested_dump(const nlohmann::json& j, int depth) {
  const std::string text = j.dump(1);
  const std::string pad(static_cast<std::size_t>(depth), ' ');
  std::string out;
  out.reserve(text.size() + text.size() / 8);
  for (char c : text) {
    out += c;
    if (c == '\n') out += pad;
  }
  return out;
}

//! " + N cross-entropy pilot platoons" beside a cost line's samples, or "" without a pilot.
std::string pilot_text(std::int64_t pilot) {
  return pilot > 0 ? fmt::format(" + {} cross-entropy pilot platoons", pilot) : std::string();
}

}  // namespace

nlohmann::json precision_summary(const SweepPlan& plan, const std::vector<JobRecord>& records) {
  const PrecisionSpec& target = *plan.spec.precision;
  nlohmann::json points = nlohmann::json::array();
  std::int64_t used = 0, reached = 0, count = 0, pilot = 0;
  for (const JobRecord& rec : records) {
    const SweepJob& job = plan.jobs.at(rec.index);
    std::string line;
    for (std::size_t p = 0; p < job.experiment.D0_mps2.size(); ++p) {
      const double D0 = job.experiment.D0_mps2[p];
      const PrecisionPoint pp = precision_point(target, job.experiment, D0, rec.block_sums.at(p));
      used += pp.samples;
      const Tally& t = rec.tallies.at(p);
      pilot += t.weighted.on ? t.weighted.pilot_samples : 0;
      reached += pp.reached ? 1 : 0;
      ++count;
      nlohmann::json point = precision_point_json(target, job.experiment, D0, rec.block_sums.at(p));
      point["job_id"] = job.id;
      point["label"] = job.label();
      points.push_back(std::move(point));
      line +=
          fmt::format("{}{:g}: {}{}", p ? ", " : "", D0, pp.samples, pp.reached ? "" : " (cap)");
    }
    sweep_log().info("precision {} {:g}: job {} ({}) took n = {}",
                     precision_metric_name(target.metric), target.halfwidth, job.label(), job.id,
                     line);
  }
  nlohmann::json out = precision_to_json(target);
  out["points"] = points;
  out["samples_used"] = used;
  out["pilot_platoons"] = pilot;
  out["points_reached"] = reached;
  out["points_total"] = count;
  if (target.metric == PrecisionMetric::p_collision && !target.relative) {
    const std::int64_t fixed = wilson_worst_case_n(target.halfwidth, target.confidence);
    out["wilson_worst_case_n"] = fixed;
    out["fixed_n_samples"] = fixed * count;
    sweep_log().info(
        "precision: {} of {} point(s) reached half-width {:g} with {} samples{} in all; a fixed n "
        "guaranteeing it everywhere (Wilson worst case z^2 / (4 h^2) = {}) would take {}",
        reached, count, target.halfwidth, used, pilot_text(pilot), fixed, fixed * count);
  } else {
    sweep_log().info(
        "precision: {} of {} point(s) reached {}half-width {:g} with {} samples{} in all", reached,
        count, target.relative ? "relative " : "", target.halfwidth, used, pilot_text(pilot));
  }
  return out;
}

Table1Reference load_table1_reference(const SweepPlan& plan, const AggregateOptions& options) {
  Table1Reference out;
  if (!plan.spec.wants("table1_comparison")) return out;
  std::optional<fs::path> ref = options.reference_file;
  if (!ref) ref = find_reference_file(options.sweep_file, "paper_table1.json");
  if (!ref) {
    sweep_log().warn(
        "table1_comparison: reference/paper_table1.json not found (set PLATOON_REFERENCE_DIR); "
        "the comparison with the paper is skipped");
    return out;
  }
  out.file = ref->string();
  std::string why;
  const auto text = read_regular_file(*ref, std::size_t{1} << 24, &why);
  if (!text) {
    sweep_log().warn("table1_comparison: {} {}; the comparison with the paper is skipped", out.file,
                     why);
    return out;
  }
  out.document = parse_json_text(*text, out.file);
  return out;
}

AggregateResult write_sweep_outputs(const SweepPlan& plan, const std::vector<JobRecord>& records,
                                    const ResultLayout& layout, const AggregateOptions& options) {
  AggregateResult out;
  const fs::path dir = layout.sweep_dir();
  RunInfo info;
  if (options.run) {
    info = *options.run;
  } else {
    info = start_run(plan.spec.base.value("seed", std::uint64_t{0}), 0);
    finish_run(info);
  }
  write_job_files(plan, records, layout, info, options.cancel);
  for (const auto& rec : records)  // importance sampling's diagnostics (one warning per kind)
    for (std::size_t p = 0; p < rec.tallies.size(); ++p)
      if (const std::string w = importance_warning(summarize(rec.tallies[p])); !w.empty())
        sweep_log().warn("job {} D0 = {:g}: {}", plan.jobs.at(rec.index).id,
                         plan.jobs.at(rec.index).experiment.D0_mps2.at(p), w);
  std::vector<std::string> dropped;
  const CsvTable table = sweep_table(plan, records).without_empty_columns(&dropped);
  // A column added later that no job's feature fills (io/csv_table.h, column_in_use) is left out
  // without a mention, so that the tables from before it keep their dictionary byte for byte.
  std::erase_if(dropped, [&](const std::string& column) {
    return std::none_of(plan.jobs.begin(), plan.jobs.end(),
                        [&](const SweepJob& j) { return column_in_use(column, j.experiment); });
  });
  out.table_csv = dir / "table.csv";
  out.table_dictionary = dir / kTableDictionaryFile;
  out.table_provenance = dir / kTableProvenanceFile;
  layout.write(out.table_csv, table.to_string());
  std::vector<ColumnDoc> docs;
  for (const auto& c : table.columns())
    docs.push_back(
        sweep_column_doc(c, plan.spec.precision.has_value() || plan.spec.threshold.has_value()));
  layout.write(
      out.table_dictionary,
      column_dictionary_json("table.csv", kTableProvenanceFile, docs, dropped).dump(1) + "\n");
  layout.write(out.table_provenance,
               table_provenance_json(plan, options, info, records).dump(1) + "\n");

  nlohmann::json table_entry = table_json(table, "table.csv");
  table_entry["dictionary"] = kTableDictionaryFile;
  table_entry["provenance"] = kTableProvenanceFile;
  table_entry["dropped_columns"] = dropped;
  nlohmann::json tables = {{"table", table_entry}};
  const Table1Reference reference =
      options.reference ? *options.reference : load_table1_reference(plan, options);
  if (reference.document) {
    std::string why;
    out.table1 = compare_table1(plan, records, *reference.document, reference.file, &why);
    if (!out.table1) {
      sweep_log().warn("table1_comparison skipped: {}", why);
    } else {
      const CsvTable ct = comparison_table(*out.table1);
      layout.write(dir / "comparison.csv", ct.to_string());
      layout.write(dir / "comparison.md", comparison_markdown(*out.table1));
      nlohmann::json cj = comparison_to_json(*out.table1);
      cj["file"] = "comparison.csv";
      tables["table1_comparison"] = cj;
      const auto& t1 = *out.table1;
      if (t1.all_pass())
        sweep_log().info("table1_comparison: all {} values within {} combined se of the paper's",
                         t1.entries.size(), kTable1Tolerance);
      else
        sweep_log().warn(
            "table1_comparison: {} of {} values within {} combined se of the paper's (see {})",
            t1.passed(), t1.entries.size(), kTable1Tolerance, (dir / "comparison.md").string());
    }
  }

  nlohmann::json contrasts = nullptr;
  if (!plan.spec.contrasts.empty()) {
    const ContrastOutput co = write_contrasts(plan, records, layout);
    contrasts = co.summary;
    if (co.csv) {
      tables["contrasts"] = {{"file", "contrasts.csv"}, {"complete", co.complete}};
      sweep_log().info("wrote {} ({} contrast(s))", co.csv->string(), plan.spec.contrasts.size());
    }
  }
  nlohmann::json precision = nullptr;
  if (plan.spec.precision) precision = precision_summary(plan, records);
  nlohmann::json threshold = nullptr;
  if (plan.spec.threshold) threshold = threshold_summary(plan, records);

  // The jobs' entries are written one at a time into the summary's text (the same text as a
  // dump of the whole tree): a tree of every job's experiment held at once was most of a large
  // sweep's memory at its end (faults/many_jobs_flat_memory).
  std::string jobs_text;
  for (const auto& rec : records) {
    const SweepJob& job = plan.jobs.at(rec.index);
    const nlohmann::json entry = {{"index", job.index},
                                  {"id", job.id},
                                  {"label", job.label()},
                                  {"varying", job.varying},
                                  {"file", fmt::format("jobs/{}.json", job.id)},
                                  {"reused", rec.reused},
                                  {"blocks",
                                   {{"reused", rec.blocks.reused},
                                    {"computed", rec.blocks.computed},
                                    {"extended", rec.blocks.extended}}},
                                  {"experiment", job.canonical},
                                  {"semantics", semantics_name(job.experiment.scenario.options)},
                                  {"stability", job_stability_to_json(rec.stability, job.experiment)},
                                  {"provenance", rec.provenance}};
    jobs_text += jobs_text.empty() ? "[\n  " : ",\n  ";
    jobs_text += nested_dump(entry, 2);
  }
  jobs_text += jobs_text.empty() ? "[]" : "\n ]";
  nlohmann::json failed = nlohmann::json::array();
  for (const JobFailure& f : options.failures) {
    const SweepJob& job = plan.jobs.at(f.index);
    failed.push_back({{"index", job.index},
                      {"id", job.id},
                      {"label", job.label()},
                      {"error", f.message},
                      {"experiment", job.canonical}});
  }
  nlohmann::json figures = nlohmann::json::array();
  for (const FigureSpec& f : plan.spec.figures) figures.push_back(figure_to_json(f));
  nlohmann::json summary = {{"schema_version", kSchemaVersion},
                            {"model_version", kModelVersion},
                            {"provenance", provenance_to_json(info)},
                            {"sweep_file", options.sweep_file.string()},
                            {"name", plan.spec.name},
                            {"description", plan.spec.description},
                            {"outputs", plan.spec.outputs},
                            {"varying_fields", plan.spec.varying_fields()},
                            {"sweep", plan.spec.source},
                            {"complete", records.size() == plan.jobs.size()},
                            {"block_samples", kBlockSamples},
                            {"jobs", kJobsPlaceholder},
                            {"failed", failed},
                            {"tables", tables},
                            {"figures", figures},
                            {"figure_fields", figure_fields(plan)},
                            {"contrasts", contrasts},
                            {"precision", precision},
                            {"setup", sweep_setup_json(plan)}};
  if (!options.overrides.empty()) summary["overrides"] = options.overrides;
  if (plan.spec.threshold)
    summary["threshold"] = threshold;  // absent otherwise: summaries unchanged
  out.summary_json = dir / "summary.json";
  std::string text = summary.dump(1);
  const std::string placeholder = nlohmann::json(kJobsPlaceholder).dump();
  text.replace(text.find(placeholder), placeholder.size(), jobs_text);
  layout.write(out.summary_json, text + "\n");
  return out;
}

}  // namespace platoon
