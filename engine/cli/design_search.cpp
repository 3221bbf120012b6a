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
      "# search: the {} {} on [{}] with P {} {:g} at {:g}; at most {} probes per D0, each at "
      "confidence {:.6g} (alpha split evenly), on the same samples (seed {})\n",
      search_want_name(s.want), s.field->key, fmt::join(s.grid, ", "), claim, target.p0,
      target.confidence, search_max_probes(s.grid.size()),
      probe_target(target, s.grid.size()).confidence, e.seed);
  std::int64_t used = 0;
  for (const double D0 : e.D0_mps2) {
    const auto probe = [&](std::size_t i, const ThresholdSpec& t) {
      Experiment one = s.probes.at(i);  // checked before any work (check_search)
      one.D0_mps2 = {D0};
      return threshold_point(t, run_under_policy(one, ThresholdTarget(t), control).blocks.at(0));
    };
    const SearchResult r = bisect_grid(s.grid, s.want, target, probe);
    const auto value = [&](const std::optional<std::size_t>& i) {
      return i ? nlohmann::json(s.grid[*i]) : nlohmann::json(nullptr);
    };
    const auto text = [&](const std::optional<std::size_t>& i) {
      return i ? fmt::format("{:g}", s.grid[*i]) : std::string("none");
    };
    std::cout << fmt::format("# D0 = {:g}: {} = {} (bracket: last failing {}, first passing {})\n",
                             D0, s.field->key, r.answer ? text(r.answer) : "none in the grid",
                             text(r.last_failing), text(r.first_passing));
    nlohmann::json probes = nlohmann::json::array();
    for (std::size_t k = 0; k < r.probes.size(); ++k) {
      const SearchProbe& p = r.probes[k];
      used += p.point.samples;
      std::cout << fmt::format(
          "#   probe {}: {} = {:g}: {} at n = {}, sequence ({}) [{:.6g}, {:.6g}]\n", k + 1,
          s.field->key, p.value, threshold_verdict_name(p.point.verdict), p.point.samples,
          p_sequence_name(p.point.sequence), p.point.cs.lo, p.point.cs.hi);
      probes.push_back({{"value", p.value},
                        {"verdict", threshold_verdict_name(p.point.verdict)},
                        {"met", p.met},
                        {"n", p.point.samples},
                        {"cs", {p.point.cs.lo, p.point.cs.hi}},
                        {"sequence", p_sequence_name(p.point.sequence)}});
      probes_csv.add_row({CsvTable::number(D0), std::to_string(k + 1), CsvTable::number(p.value),
                          threshold_verdict_name(p.point.verdict), p.met ? "true" : "false",
                          std::to_string(p.point.samples), CsvTable::number(p.point.cs.lo),
                          CsvTable::number(p.point.cs.hi),
                          r.answer ? CsvTable::number(s.grid[*r.answer]) : "",
                          p_sequence_name(p.point.sequence)});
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
    out["points"].push_back({{"D0", D0},
                             {"answer", value(r.answer)},
                             {"last_failing", value(r.last_failing)},
                             {"first_passing", value(r.first_passing)},
                             {"probes", probes},
                             {"contradictions", contradictions}});
  }
  out["samples_used"] = used;
  spdlog::get(kLoggerName)
      ->info(
          "search: {} samples in all over {} D0 value(s); with probability at least {:g} no "
          "probe's verdict is wrong",
          used, e.D0_mps2.size(), target.confidence);
  return out;
}

}  // namespace platoon::cli
