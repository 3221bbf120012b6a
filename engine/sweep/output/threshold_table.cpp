#include "sweep/output/threshold_table.h"

#include <fmt/format.h>

#include <stdexcept>

#include "sweep/output/precision_table.h"
#include "sweep/sweep_log.h"

namespace platoon {

std::vector<std::string> threshold_table_columns() {
  return {"threshold_side",    "threshold_p0",    "threshold_confidence", "threshold_max_samples",
          "threshold_n",       "threshold_cs_lo", "threshold_cs_hi",      "threshold_sequence",
          "threshold_verdict", "threshold_met",   "threshold_stopped_by"};
}

std::vector<std::string> threshold_table_cells(const ThresholdSpec& target,
                                               const ThresholdPoint& point) {
  return {threshold_side_name(target.side),
          CsvTable::number(target.p0),
          CsvTable::number(target.confidence),
          std::to_string(target.max_samples),
          std::to_string(point.samples),
          CsvTable::number(point.cs.lo),
          CsvTable::number(point.cs.hi),
          p_sequence_name(point.sequence),
          threshold_verdict_name(point.verdict),
          point.met(target) ? "true" : "false",
          point.stopped_by()};
}

PrecisionSpec threshold_sequence_view(const ThresholdSpec& target) {
  PrecisionSpec v;
  v.metric = PrecisionMetric::expected_collisions;  // not P: P's sequence stays untuned
  v.confidence = target.confidence;
  v.max_samples = target.max_samples;
  return v;
}

CsvTable threshold_experiment_table(const ThresholdSpec& target, const Experiment& e,
                                    const std::vector<Tally>& tallies,
                                    const std::vector<std::vector<BlockSums>>& blocks, int links) {
  return sequence_table(
      threshold_sequence_view(target), e, tallies, blocks, links, threshold_table_columns(),
      [&](std::size_t j) {
        return threshold_table_cells(target, threshold_point(target, blocks[j]));
      },
      "threshold_experiment_table");
}

std::optional<ColumnDoc> threshold_column_doc(const std::string& column) {
  const auto doc = [&](std::string unit, std::string text) {
    return ColumnDoc{column, std::move(unit), std::move(text)};
  };
  if (column == "threshold_side")
    return doc("", "the claim tested: at_most (P <= p0) or at_least (P >= p0)");
  if (column == "threshold_p0") return doc("1", "the threshold p0 of P");
  if (column == "threshold_confidence")
    return doc("1",
               "the sequence's confidence: a verdict is wrong with probability at most 1 - it");
  if (column == "threshold_max_samples") return doc("1", "the cap on n per (job, D0)");
  if (column == "threshold_n") return doc("1", "samples this (job, D0) took to decide, or the cap");
  if (column == "threshold_cs_lo" || column == "threshold_cs_hi")
    return doc("1",
               "the anytime-valid confidence sequence of P at threshold_n, the one "
               "threshold_sequence names: valid although n was chosen on the data");
  if (column == "threshold_sequence")
    return doc("",
               "which sequence gave the verdict: beta-binomial (crude sampling; Robbins' mixture, "
               "Jeffreys prior, valid at every n) or asymptotic-weighted (importance sampling; "
               "Waudby-Smith et al.'s Gaussian-mixture asymptotic sequence, valid only as n "
               "grows, [0, 1] until the event's effective sample size reaches 30)");
  if (column == "threshold_verdict")
    return doc("", "below (threshold_cs_hi < p0), above (threshold_cs_lo > p0) or undecided");
  if (column == "threshold_met")
    return doc("", "true when the verdict is the claim's: below for at_most, above for at_least");
  if (column == "threshold_stopped_by")
    return doc("", "what ended the sampling: decided (p0 excluded) or max_samples (the cap)");
  return std::nullopt;
}

nlohmann::json threshold_summary(const SweepPlan& plan, const std::vector<JobRecord>& records) {
  const ThresholdSpec& target = *plan.spec.threshold;
  nlohmann::json points = nlohmann::json::array();
  std::int64_t used = 0, below = 0, above = 0, undecided = 0, zone = 0, pilot = 0;
  for (const JobRecord& rec : records) {
    const SweepJob& job = plan.jobs.at(rec.index);
    std::string line;
    for (std::size_t p = 0; p < job.experiment.D0_mps2.size(); ++p) {
      const double D0 = job.experiment.D0_mps2[p];
      const ThresholdPoint tp = threshold_point(target, rec.block_sums.at(p));
      used += tp.samples;
      below += tp.verdict == ThresholdVerdict::below;
      above += tp.verdict == ThresholdVerdict::above;
      undecided += tp.verdict == ThresholdVerdict::undecided;
      zone += tp.verdict == ThresholdVerdict::within_zone;
      const Tally& t = rec.tallies.at(p);
      pilot += t.weighted.on ? t.weighted.pilot_samples : 0;
      points.push_back({{"job_id", job.id},
                        {"label", job.label()},
                        {"D0", D0},
                        {"n", tp.samples},
                        {"collided", tp.collided},
                        {"cs", {tp.cs.lo, tp.cs.hi}},
                        {"sequence", p_sequence_name(tp.sequence)},
                        {"verdict", threshold_verdict_name(tp.verdict)},
                        {"met", tp.met(target)}});
      line += fmt::format("{}{:g}: {} at n = {}", p ? ", " : "", D0,
                          threshold_verdict_name(tp.verdict), tp.samples);
    }
    sweep_log().info("threshold P {} {:g}: job {} ({}): {}",
                     target.side == ThresholdSide::at_most ? "<=" : ">=", target.p0, job.label(),
                     job.id, line);
  }
  sweep_log().info(
      "threshold: {} below, {} above, {}{} undecided (at the cap {}) with {} samples{} in all; "
      "each verdict is wrong with probability at most {:g}",
      below, above, target.zone > 0 ? fmt::format("{} within the zone, ", zone) : std::string(),
      undecided, target.max_samples, used,
      pilot > 0 ? fmt::format(" + {} cross-entropy pilot platoons", pilot) : std::string(),
      1 - target.confidence);
  nlohmann::json out = threshold_to_json(target);
  out["points"] = points;
  out["samples_used"] = used;
  out["below"] = below;
  out["above"] = above;
  out["undecided"] = undecided;
  if (target.zone > 0) out["within_zone"] = zone;
  out["pilot_platoons"] = pilot;
  return out;
}

}  // namespace platoon
