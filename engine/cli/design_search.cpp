#include "cli/design_search.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "cli/flag_parse.h"
#include "cli/logging.h"
#include "cli/run_report.h"
#include "io/experiment_json.h"
#include "model/burst_spelling.h"
#include "model/validate.h"
#include "sweep/output/threshold_table.h"
#include "sweep/plan/job_id.h"
#include "sweep/run/policy_run.h"
#include "sweep/run/threshold_target.h"
#include "sweep/spec/json_path.h"
#include "sweep/spec/search_spec.h"

namespace platoon::cli {

std::optional<SearchFlags> search_flags(const RunFlags& f, bool have_threshold) {
  const std::string* name = f.value("search");
  if (!name) {
    for (const char* k : {"search-values", "search-want"})
      if (const std::string* v = f.value(k))
        flag_error(k, *v, "it goes with --search FIELD (a design search); give --search");
    return std::nullopt;
  }
  SearchFlags s;
  s.field = find_field(*name);
  if (!s.field || !s.field->is_input())
    flag_error("search", *name,
               "a field of the experiment, by its JSON key (e.g. d, hw, ka, comms.beacon)");
  if (!have_threshold)
    flag_error("search", *name, "a search needs a threshold target: give --at-most or --at-least");
  const std::string* values = f.value("search-values");
  if (!values) flag_error("search", *name, "a search needs its grid: give --search-values");
  std::string item;
  for (std::size_t i = 0; i <= values->size(); ++i) {
    if (i == values->size() || (*values)[i] == ',') {
      s.grid.push_back(parse_number_flag("search-values", item));
      item.clear();
    } else {
      item += (*values)[i];
    }
  }
  for (std::size_t i = 1; i < s.grid.size(); ++i)
    if (!(s.grid[i - 1] < s.grid[i]))
      flag_error("search-values", *values, "strictly increasing values");
  if (const std::string* w = f.value("search-want"))
    s.want = static_cast<SearchWant>(parse_choice_flag("search-want", *w, {"smallest", "largest"}));
  return s;
}

void check_search(const Experiment& e, SearchFlags& s) {
  const std::string& key = s.field->key;
  const nlohmann::json base = experiment_to_json(e);
  check_search_field(key, base, kCommandLine, "--search");
  std::map<std::string, double> seen;  // unit id -> grid value
  s.probes.clear();
  for (const double v : s.grid) {
    nlohmann::json doc = base;
    set_path(doc, key, v);
    Experiment one;
    try {
      one = experiment_from_json(doc, kCommandLine);
      resolve_burst_spelling(one, kCommandLine);
      validate(one, kCommandLine);
    } catch (const FieldError& err) {
      throw FieldError("search-values", kCommandLine,
                       fmt::format("--search-values: {} = {:g}: {}", key, v, err.detail()));
    }
    const auto [it, fresh] = seen.emplace(unit_id(one), v);
    if (!fresh)
      throw FieldError("search-values", kCommandLine,
                       fmt::format("--search-values: {} = {:g} and {:g} are the same experiment: "
                                   "the field is not used by it (vehicles.penetration, say, "
                                   "needs vehicles.connected = penetration), so the search has "
                                   "nothing to find",
                                   key, it->second, v));
    s.probes.push_back(std::move(one));
  }
}

nlohmann::json run_search(const Experiment& e, const SearchFlags& s, const ThresholdSpec& target,
                          const RunControl& control, CsvTable& probes_csv) {
  nlohmann::json out = {{"field", s.field->key},
                        {"grid", s.grid},
                        {"want", search_want_name(s.want)},
                        {"threshold", threshold_to_json(target)},
                        {"max_probes", search_max_probes(s.grid.size())},
                        {"probe_confidence", probe_target(target, s.grid.size()).confidence},
                        {"points", nlohmann::json::array()}};
  const char* claim = target.side == ThresholdSide::at_most ? "<=" : ">=";
  std::cout << fmt::format(
      "# search: the {} {} on [{}] with P {} {:g} at {:g}{}; at most {} probes per D0, each at "
      "confidence {:.6g} (alpha split evenly), on the same samples (seed {})\n",
      search_want_name(s.want), s.field->key, fmt::join(s.grid, ", "), claim, target.p0,
      target.confidence,
      target.zone > 0 ? fmt::format(", indifferent within [{:g}, {:g}]", target.p0 - target.zone,
                                    target.p0 + target.zone)
                      : std::string(),
      search_max_probes(s.grid.size()), probe_target(target, s.grid.size()).confidence, e.seed);
  std::int64_t used = 0, pilot = 0;
  for (const double D0 : e.D0_mps2) {
    GridBisection bisection(s.grid, s.want, target);
    while (!bisection.done()) {
      const std::size_t i = bisection.next();
      Experiment one = s.probes.at(i);  // checked before any work (check_search)
      one.D0_mps2 = {D0};
      // The fall-back of an importance probe that saw no event: the same value, crude.
      if (bisection.next_crude()) {
        one.scenario.sampling = SamplingSpec{};
        validate(one, fmt::format("--search {} = {:g}", s.field->key, s.grid[i]));
      }
      const PolicyRun run = run_under_policy(one, ThresholdTarget(bisection.probe()), control);
      pilot += pilot_platoons(run.tallies);
      bisection.record(threshold_point(bisection.probe(), run.blocks.at(0)));
    }
    const SearchResult r = bisection.result();
    const auto value = [&](const std::optional<std::size_t>& i) {
      return i ? nlohmann::json(s.grid[*i]) : nlohmann::json(nullptr);
    };
    const auto text = [&](const std::optional<std::size_t>& i) {
      return i ? fmt::format("{:g}", s.grid[*i]) : std::string("none");
    };
    // P at a bracket end: the estimate of the last probe at that value (its deciding one).
    const auto p_at = [&](const std::optional<std::size_t>& i) -> std::optional<double> {
      std::optional<double> p;
      if (i)
        for (const SearchProbe& q : r.probes)
          if (q.index == *i) p = q.point.estimate;
      return p;
    };
    const auto p_text = [&](const std::optional<std::size_t>& i) {
      const std::optional<double> p = p_at(i);
      return p ? fmt::format(" (P = {:.4g})", *p) : std::string();
    };
    const std::string answer =
        r.answer       ? (r.answer_in_zone ? fmt::format("{} (within the zone at {} = {})",
                                                         text(r.answer), s.field->key, text(r.answer))
                                           : text(r.answer))
        : r.none_shown ? std::string("none in the grid")
                       : std::string(
                             "undecided (no value shown to meet the target, none shown "
                             "to fail it)");
    std::cout << fmt::format(
        "# D0 = {:g}: {} = {} (bracket: last failing {}{}, first passing {}{})\n", D0, s.field->key,
        answer, text(r.last_failing), p_text(r.last_failing), text(r.first_passing),
        p_text(r.first_passing));
    nlohmann::json probes = nlohmann::json::array();
    for (std::size_t k = 0; k < r.probes.size(); ++k) {
      const SearchProbe& p = r.probes[k];
      used += p.point.samples;
      std::cout << fmt::format(
          "#   probe {}: {} = {:g}{}: {} at n = {} ({}), P = {:.4g}, sequence ({}) [{:.6g}, "
          "{:.6g}]\n",
          k + 1, s.field->key, p.value, p.crude ? " (crude fall-back)" : "",
          threshold_verdict_name(p.point.verdict), p.point.samples,
          p.point.stopped_by().empty() ? "-" : p.point.stopped_by(), p.point.estimate,
          p_sequence_name(p.point.sequence), p.point.cs.lo, p.point.cs.hi);
      probes.push_back({{"value", p.value},
                        {"verdict", threshold_verdict_name(p.point.verdict)},
                        {"met", p.met},
                        {"n", p.point.samples},
                        {"estimate", p.point.estimate},
                        {"cs", {p.point.cs.lo, p.point.cs.hi}},
                        {"stopped_by", p.point.stopped_by()},
                        {"crude_fallback", p.crude},
                        {"sequence", p_sequence_name(p.point.sequence)}});
      probes_csv.add_row({CsvTable::number(D0), std::to_string(k + 1), CsvTable::number(p.value),
                          threshold_verdict_name(p.point.verdict), p.met ? "true" : "false",
                          std::to_string(p.point.samples), CsvTable::number(p.point.cs.lo),
                          CsvTable::number(p.point.cs.hi),
                          r.answer ? CsvTable::number(s.grid[*r.answer]) : "",
                          p_sequence_name(p.point.sequence), CsvTable::number(p.point.estimate),
                          p.point.stopped_by(), p.crude ? "true" : "false"});
    }
    nlohmann::json contradictions = nlohmann::json::array();
    for (const auto& [i, j] : r.contradictions) {
      contradictions.push_back({r.probes[i].value, r.probes[j].value});
      spdlog::get(kLoggerName)
          ->warn(
              "search at D0 = {:g}: probes at {} = {:g} and {:g} contradict the monotone claim "
              "(sequences [{:.6g}, {:.6g}] and [{:.6g}, {:.6g}]): the answer assumes it",
              D0, s.field->key, r.probes[i].value, r.probes[j].value, r.probes[i].point.cs.lo,
              r.probes[i].point.cs.hi, r.probes[j].point.cs.lo, r.probes[j].point.cs.hi);
    }
    const auto p_json = [&](const std::optional<std::size_t>& i) {
      const std::optional<double> p = p_at(i);
      return p ? nlohmann::json(*p) : nlohmann::json(nullptr);
    };
    out["points"].push_back({{"D0", D0},
                             {"answer", value(r.answer)},
                             {"result", r.answer ? (r.answer_in_zone ? "within the zone" : "answer")
                                        : r.none_shown ? "none in the grid"
                                                       : "undecided"},
                             {"last_failing", value(r.last_failing)},
                             {"first_passing", value(r.first_passing)},
                             {"p_last_failing", p_json(r.last_failing)},
                             {"p_first_passing", p_json(r.first_passing)},
                             {"probes", probes},
                             {"contradictions", contradictions}});
  }
  out["samples_used"] = used;
  out["pilot_platoons"] = pilot;
  spdlog::get(kLoggerName)
      ->info(
          "search: {} over {} D0 value(s); with probability at least {:g} no probe's verdict "
          "is wrong",
          samples_in_all(used, pilot), e.D0_mps2.size(), target.confidence);
  return out;
}

}  // namespace platoon::cli
