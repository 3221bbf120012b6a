#include "sweep/output/precision_table.h"

#include <fmt/format.h>

#include <functional>
#include <stdexcept>

#include "stats/metrics.h"

namespace platoon {

namespace {

//! The metrics as the tables name them, with the fixed-n interval each has and where its
//! confidence sequence and fixed-n estimate are.
struct MetricColumns {
  const char* name;
  const char* fixed_kind;  //!< "wilson" or "normal"
  Interval MetricSequences::*sequence;
  Estimate Metrics::*estimate;
};

constexpr MetricColumns kMetrics[] = {
    {"p_collision", "wilson", &MetricSequences::p_collision, &Metrics::p_collision},
    {"expected_collisions", "normal", &MetricSequences::expected_collisions,
     &Metrics::expected_collisions},
    {"severity", "normal", &MetricSequences::severity, &Metrics::severity},
    {"severity_given_collision", "normal", &MetricSequences::severity_given_collision,
     &Metrics::severity_given_collision}};

std::string fixed_column(const MetricColumns& m, const char* end) {
  return fmt::format("{}_{}_{}", m.name, m.fixed_kind, end);
}

}  // namespace

std::vector<std::string> precision_table_columns() {
  std::vector<std::string> c = {"precision_metric",
                                "precision_halfwidth",
                                "precision_relative",
                                "precision_confidence",
                                "precision_max_samples",
                                "n_used",
                                "cs_lo",
                                "cs_hi",
                                "cs_halfwidth",
                                "cs_sequence",
                                "fixed_lo",
                                "fixed_hi",
                                "stopped_by"};
  for (const MetricColumns& m : kMetrics)
    for (const char* end : {"lo", "hi"}) c.push_back(fixed_column(m, end));
  return c;
}

std::vector<std::string> precision_table_cells(const PrecisionSpec& target,
                                               const PrecisionPoint& pp, const Metrics& fixed) {
  const auto num = CsvTable::number;
  std::vector<std::string> c = {precision_metric_name(target.metric),
                                num(target.halfwidth),
                                target.relative ? "true" : "false",
                                num(target.confidence),
                                std::to_string(target.max_samples),
                                std::to_string(pp.samples),
                                num(pp.cs.lo),
                                num(pp.cs.hi),
                                num(pp.cs.halfwidth()),
                                p_sequence_name(pp.sequence),
                                num(pp.fixed.lo),
                                num(pp.fixed.hi),
                                pp.stopped_by()};
  for (const MetricColumns& m : kMetrics) {
    const Estimate& est = fixed.*(m.estimate);
    c.push_back(num(est.lo));
    c.push_back(num(est.hi));
  }
  return c;
}

CsvTable sequence_table(const PrecisionSpec& view, const Experiment& e,
                        const std::vector<Tally>& tallies,
                        const std::vector<std::vector<BlockSums>>& blocks, int links,
                        const std::vector<std::string>& extra,
                        const std::function<std::vector<std::string>(std::size_t)>& cells,
                        const char* caller) {
  if (blocks.size() != tallies.size())
    throw std::invalid_argument(
        fmt::format("{}: {} block lists for {} tallies", caller, blocks.size(), tallies.size()));
  const CsvTable plain = experiment_table(e, tallies, links);
  std::vector<std::string> columns = plain.columns();
  const std::size_t samples_at = plain.column_index("samples");
  columns.insert(columns.end(), extra.begin(), extra.end());
  CsvTable out(columns);
  for (std::size_t j = 0; j < tallies.size(); ++j) {
    const double D0 = e.D0_mps2.at(j);
    std::vector<std::string> row = plain.rows().at(j);
    const std::int64_t in_blocks = sum_blocks(blocks[j]).samples;
    if (in_blocks != tallies[j].samples)
      throw std::logic_error(fmt::format("{}: blocks of {} samples for a tally of {} at D0 = {}",
                                         caller, in_blocks, tallies[j].samples, D0));
    if (samples_at < row.size()) row[samples_at] = std::to_string(tallies[j].samples);
    const MetricSequences seq = metric_sequences(view, e, D0, blocks[j]);
    for (const MetricColumns& m : kMetrics) {
      const Interval& cs = seq.*(m.sequence);
      row.at(plain.column_index(std::string(m.name) + "_lo")) = CsvTable::number(cs.lo);
      row.at(plain.column_index(std::string(m.name) + "_hi")) = CsvTable::number(cs.hi);
    }
    for (std::string& cell : cells(j)) row.push_back(std::move(cell));
    out.add_row(std::move(row));
  }
  return out;
}

CsvTable precision_experiment_table(const PrecisionSpec& target, const Experiment& e,
                                    const std::vector<Tally>& tallies,
                                    const std::vector<std::vector<BlockSums>>& blocks, int links) {
  return sequence_table(
      target, e, tallies, blocks, links, precision_table_columns(),
      [&](std::size_t j) {
        const PrecisionPoint pp = precision_point(target, e, e.D0_mps2.at(j), blocks[j]);
        return precision_table_cells(target, pp, summarize(tallies[j], target.confidence));
      },
      "precision_experiment_table");
}

nlohmann::json metric_sequences_json(const MetricSequences& seq) {
  nlohmann::json out = nlohmann::json::object();
  for (const MetricColumns& m : kMetrics) {
    const Interval& cs = seq.*(m.sequence);
    out[m.name] = {cs.lo, cs.hi};
  }
  return out;
}

nlohmann::json precision_point_json(const PrecisionSpec& target, const Experiment& e,
                                    double D0_mps2, const std::vector<BlockSums>& blocks) {
  const PrecisionPoint pp = precision_point(target, e, D0_mps2, blocks);
  return {{"D0", D0_mps2},
          {"n_used", pp.samples},
          {"cs", {pp.cs.lo, pp.cs.hi}},
          {"cs_halfwidth", pp.cs.halfwidth()},
          {"sequence", p_sequence_name(pp.sequence)},
          {"fixed", {pp.fixed.lo, pp.fixed.hi}},
          {"stopped_by", pp.stopped_by()},
          {"sequences", metric_sequences_json(metric_sequences(target, e, D0_mps2, blocks))}};
}

std::optional<ColumnDoc> precision_column_doc(const std::string& column) {
  const auto doc = [&](std::string unit, std::string text) {
    return ColumnDoc{column, std::move(unit), std::move(text)};
  };
  if (column == "samples")
    return doc("1",
               "n: the samples this row used, chosen by the precision target (at most "
               "precision_max_samples)");
  if (column == "precision_metric") return doc("", "the metric of the precision target");
  if (column == "precision_halfwidth")
    return doc("metric's unit",
               "the half-width the precision target asked for (a fraction of the estimate when "
               "precision_relative is true)");
  if (column == "precision_relative")
    return doc("",
               "true when precision_halfwidth is relative: a fraction of the metric's estimate");
  if (column == "cs_sequence")
    return doc("",
               "which sequence P's is: beta-binomial (crude sampling, valid at every n) or "
               "asymptotic-weighted (importance sampling; valid only as n grows, [0, 1] until "
               "the event's effective sample size reaches 30)");
  if (column == "precision_confidence")
    return doc("1", "the confidence of the target's intervals (every _lo/_hi of this table)");
  if (column == "precision_max_samples")
    return doc("1", "the precision target's cap on n per (job, D0)");
  if (column == "n_used") return doc("1", "samples this (job, D0) took (the same as samples)");
  if (column == "cs_lo" || column == "cs_hi")
    return doc("metric's unit",
               "the target metric's anytime-valid confidence sequence at n (valid although n was "
               "chosen on the data; the same as that metric's _lo/_hi)");
  if (column == "cs_halfwidth") return doc("metric's unit", "(cs_hi - cs_lo) / 2");
  if (column == "fixed_lo" || column == "fixed_hi")
    return doc("metric's unit",
               "the target metric's fixed-n interval at n (Wilson for P, normal for N and S): for "
               "comparison only, it does not account for stopping on the data");
  if (column == "stopped_by")
    return doc("", "what ended the sampling: halfwidth (target reached) or max_samples (the cap)");
  if (column == "hoeffding_epsilon")
    return doc("1",
               "epsilon of Hoeffding's bound for P at this n and 95%, a fixed-n bound: not valid "
               "at an n the precision target chose on the data");
  static const char* kSequences[] = {
      "anytime-valid confidence sequence of P (Robbins' beta-binomial mixture, tuned as the "
      "target's when P is its metric, else Jeffreys; under importance sampling the "
      "asymptotic-weighted sequence, cs_sequence), valid at the n the target chose",
      "anytime-valid confidence sequence of N (empirical Bernstein over [0, followers]), valid at "
      "the n the target chose",
      "anytime-valid confidence sequence of S (empirical Bernstein over [-2 vb, 2 vb], vb = v0 + "
      "Dmax T), valid at the n the target chose",
      "anytime-valid confidence sequence of S given a collision (empirical Bernstein over the "
      "colliding samples, in [-2 vb, 2 vb]; the whole range with fewer than 2 of them)"};
  for (std::size_t k = 0; k < std::size(kMetrics); ++k) {
    const MetricColumns& m = kMetrics[k];
    const std::string name = m.name;
    const char* unit = k == 0 || k == 1 ? "1" : "m/s";
    for (const char* end : {"lo", "hi"}) {
      const char* which = end[0] == 'l' ? "lower" : "upper";
      if (column == name + "_" + end)
        return doc(unit, fmt::format("{} end of the {}", which, kSequences[k]));
      if (column == fixed_column(m, end))
        return doc(unit, fmt::format("{} end of the fixed-n {} interval of {} at n: for "
                                     "comparison only, not valid after the target's "
                                     "data-dependent stop",
                                     which, k == 0 ? "Wilson score" : "normal", name));
    }
  }
  return std::nullopt;
}

}  // namespace platoon
