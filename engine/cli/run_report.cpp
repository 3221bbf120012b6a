#include "cli/run_report.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/logging.h"
#include "stats/metrics.h"
#include "sweep/output/precision_table.h"
#include "sweep/output/threshold_table.h"
#include "sweep/run/precision_target.h"
#include "sweep/run/threshold_target.h"

namespace platoon::cli {

std::string probability_text(const Metrics& m, const Interval& interval) {
  const Estimate& p = m.p_collision;
  if (m.exact)
    return p.mean >= 1e-3 ? fmt::format("{:.6f} (exact)", p.mean)
                          : fmt::format("{:.6e} (exact)", p.mean);
  if (p.mean >= 1e-3)
    return fmt::format("{:.4f} [{:.4f}, {:.4f}]", p.mean, interval.lo, interval.hi);
  const std::string rel = p.mean > 0 ? fmt::format("{:.2g}%", 100 * p.se / p.mean) : "-";
  return fmt::format("{:.4e} [{:.3e}, {:.3e}] rel. se {}", p.mean, interval.lo, interval.hi, rel);
}

std::int64_t pilot_platoons(const std::vector<Tally>& tallies) {
  std::int64_t n = 0;
  for (const Tally& t : tallies) n += t.weighted.on ? t.weighted.pilot_samples : 0;
  return n;
}

std::string samples_in_all(std::int64_t samples, std::int64_t pilot) {
  if (pilot <= 0) return fmt::format("{} samples in all", samples);
  return fmt::format("{} samples + {} cross-entropy pilot platoons = {} platoons in all", samples,
                     pilot, samples + pilot);
}

//! The run's table as text. `target`: n was chosen per D0 (the header says so and the cap, rather
//! than e.samples, which is only the cap; the rows' n follows), and P's interval is its confidence
//! sequence (blocks[j]: the block sums of D0 j), the one valid at that n.
std::string table_text(const Experiment& e, const std::vector<Tally>& tallies,
                       const std::optional<PrecisionSpec>& target,
                       const std::vector<std::vector<BlockSums>>& blocks) {
  struct Row {
    std::string D0, p, n, s, sc;
  };
  std::vector<Row> rows = {{"D0",
                            target
                                ? fmt::format("P [{:g}% conf. sequence]", 100 * target->confidence)
                            : e.scenario.sampling.exact() ? std::string("P [exact enumeration]")
                                                          : std::string("P [95% interval]"),
                            "N +- se", "S +- se", "S|collision"}};
  for (std::size_t j = 0; j < tallies.size(); ++j) {
    const Metrics m = summarize(tallies[j]);
    const Interval p_interval =
        target ? metric_sequences(*target, e, e.D0_mps2[j], blocks.at(j)).p_collision
               : Interval{m.p_collision.lo, m.p_collision.hi};
    rows.push_back(
        {fmt::format("{:g}", e.D0_mps2[j]), probability_text(m, p_interval),
         fmt::format("{:.3f} +- {:.3f}", m.expected_collisions.mean, m.expected_collisions.se),
         fmt::format("{:.3f} +- {:.3f}", m.severity.mean, m.severity.se),
         m.colliding_samples > 0 ? fmt::format("{:.3f}", m.severity_given_collision.mean) : "-"});
  }
  std::size_t w[5] = {};
  for (const auto& r : rows) {
    w[0] = std::max(w[0], r.D0.size()), w[1] = std::max(w[1], r.p.size()),
    w[2] = std::max(w[2], r.n.size());
    w[3] = std::max(w[3], r.s.size()), w[4] = std::max(w[4], r.sc.size());
  }
  const Scenario& s = e.scenario;
  std::string out = fmt::format(
      "# coordination {}{}, followers {}, d = {} m, hw = {} s, v0 = {} m/s, n = {}, seed {}, "
      "semantics {}\n",
      coordination_name(s.coordination),
      s.coordination == Coordination::cacc ? fmt::format(" (r = {})", s.r) : "", s.followers, s.d_m,
      s.hw_s, s.v0_mps,
      target ? fmt::format("chosen per D0 (at most {}, see below)", target->max_samples)
             : std::to_string(e.samples),
      e.seed, semantics_name(s.options));
  for (const auto& r : rows)
    out += fmt::format("{:>{}}  {:<{}}  {:>{}}  {:>{}}  {:>{}}\n", r.D0, w[0], r.p, w[1], r.n, w[2],
                       r.s, w[3], r.sc, w[4]);
  std::int64_t samples = 0;
  for (const Tally& t : tallies) samples += t.samples;
  if (const std::int64_t pilot = pilot_platoons(tallies); pilot > 0)
    out += fmt::format("# cost: {} ({} D0 value(s))\n", samples_in_all(samples, pilot),
                       tallies.size());
  return out;
}

nlohmann::json report_precision(const Experiment& e, const PrecisionSpec& target,
                                const std::vector<std::vector<BlockSums>>& blocks,
                                std::int64_t pilot) {
  nlohmann::json precision = precision_to_json(target);
  precision["points"] = nlohmann::json::array();
  std::int64_t used = 0;
  for (std::size_t p = 0; p < blocks.size(); ++p) {
    const PrecisionPoint pp = precision_point(target, e, e.D0_mps2[p], blocks[p]);
    used += pp.samples;
    std::cout << fmt::format(
        "# D0 = {:g}: n = {} ({}), {} confidence sequence ({}) [{:.6g}, {:.6g}] (half-width "
        "{:.3g}), fixed-n interval [{:.6g}, {:.6g}]\n",
        e.D0_mps2[p], pp.samples, pp.stopped_by(), precision_metric_name(target.metric),
        p_sequence_name(pp.sequence), pp.cs.lo, pp.cs.hi, pp.cs.halfwidth(), pp.fixed.lo,
        pp.fixed.hi);
    precision["points"].push_back(precision_point_json(target, e, e.D0_mps2[p], blocks[p]));
  }
  precision["samples_used"] = used;
  precision["pilot_platoons"] = pilot;
  std::cout << std::flush;
  spdlog::get(kLoggerName)
      ->info("precision target: {} over {} D0 value(s)", samples_in_all(used, pilot),
             blocks.size());
  return precision;
}

nlohmann::json report_threshold(const Experiment& e, const ThresholdSpec& target,
                                const std::vector<std::vector<BlockSums>>& blocks,
                                std::int64_t pilot) {
  std::vector<ThresholdPoint> points;
  for (const std::vector<BlockSums>& b : blocks) points.push_back(threshold_point(target, b));
  nlohmann::json out = threshold_to_json(target);
  out["points"] = nlohmann::json::array();
  std::int64_t used = 0;
  const char* claim = target.side == ThresholdSide::at_most ? "<=" : ">=";
  for (std::size_t p = 0; p < points.size(); ++p) {
    const ThresholdPoint& tp = points[p];
    used += tp.samples;
    std::cout << fmt::format(
        "# D0 = {:g}: n = {} ({}), P confidence sequence ({}) [{:.6g}, {:.6g}]: {} {:g}, so P {} "
        "{:g} is {}\n",
        e.D0_mps2[p], tp.samples, tp.stopped_by(), p_sequence_name(tp.sequence), tp.cs.lo, tp.cs.hi,
        threshold_verdict_name(tp.verdict), target.p0, claim, target.p0,
        tp.met(target)                                ? "met"
        : tp.verdict == ThresholdVerdict::within_zone ? "within the zone"
        : tp.verdict == ThresholdVerdict::undecided   ? "undecided"
                                                      : "not met");
    out["points"].push_back({{"D0", e.D0_mps2[p]},
                             {"n", tp.samples},
                             {"collided", tp.collided},
                             {"cs", {tp.cs.lo, tp.cs.hi}},
                             {"sequence", p_sequence_name(tp.sequence)},
                             {"verdict", threshold_verdict_name(tp.verdict)},
                             {"met", tp.met(target)},
                             {"stopped_by", tp.stopped_by()}});
  }
  out["samples_used"] = used;
  out["pilot_platoons"] = pilot;
  std::cout << std::flush;
  spdlog::get(kLoggerName)
      ->info(
          "threshold target: {} over {} D0 value(s); each verdict is wrong with probability at "
          "most {:g}",
          samples_in_all(used, pilot), points.size(), 1 - target.confidence);
  return out;
}

}  // namespace platoon::cli
