//! `platoon run`: one experiment from flags and/or a JSON config, over a list of D0 values; prints
//! a table to stdout and, with --out PREFIX, writes PREFIX.json and PREFIX.csv atomically.

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <map>
#include <optional>

#include "cli/command_registry.h"
#include "cli/interrupt.h"
#include "cli/logging.h"
#include "cli/progress.h"
#include "core/parallel.h"
#include "io/atomic_file.h"
#include "io/csv_table.h"
#include "io/experiment_json.h"
#include "io/json_fields.h"
#include "io/json_text.h"
#include "io/pmf_json.h"
#include "io/provenance.h"
#include "io/result_json.h"
#include "kernel/simulate.h"
#include "model/validate.h"
#include "stability/string_stability_region.h"
#include "stats/metrics.h"

namespace platoon::cli {

namespace {

//! Largest --threads accepted.
constexpr int kMaxThreads = 4096;

//! Every flag of the command, bound by CLI11; `given` says which ones the user set.
struct RunFlags {
  std::string config, out, pmf_file;
  bool dump_default = false;
  int threads = 0;
  int followers = 0, r = 0, pmf_count = 0;
  std::string coordination, integrator, samples, seed, pmf_shape;
  double tau = 0, tau0 = 0, ka = 0, kv = 0, kp = 0, hw = 0, d = 0, v0 = 0, T = 0, h = 0;
  double pmf_lower = 0, pmf_upper = 0, pmf_mean = 0, pmf_sigma = 0;
  std::vector<double> D0, pmf_values, pmf_probabilities;
  bool followers_stop_at_rest = false, leader_lag = false;
  std::map<std::string, CLI::Option*> opt;  //!< by flag name without dashes

  bool given(const std::string& name) const {
    const auto it = opt.find(name);
    return it != opt.end() && it->second->count() > 0;
  }
};

[[noreturn]] void flag_error(const std::string& flag, const std::string& value,
                             const std::string& allowed) {
  throw FieldError(flag, "command line",
                   fmt::format("--{} = {} is not allowed: {}", flag, value, allowed));
}

int choice(const std::string& flag, const std::string& value,
           const std::vector<std::string>& allowed) {
  for (std::size_t i = 0; i < allowed.size(); ++i)
    if (value == allowed[i]) return static_cast<int>(i);
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : " | ") + a;
  flag_error(flag, value,
             fmt::format("expected {} (did you mean {}?)", list, nearest_key(value, allowed)));
}

//! An integer flag that may be written 20000, 2e4 or 1e6.
std::int64_t parse_count(const std::string& flag, const std::string& text, std::int64_t lo,
                         std::int64_t hi, const std::string& allowed) {
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (!text.empty() && *end == '\0' && errno == 0) {
    if (v < lo || v > hi) flag_error(flag, text, allowed);
    return v;
  }
  const double x = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(x) || x != std::floor(x) ||
      x < static_cast<double>(lo) || x > static_cast<double>(hi))
    flag_error(flag, text, allowed);
  return static_cast<std::int64_t>(x);
}

std::uint64_t parse_seed(const std::string& text) {
  errno = 0;
  char* end = nullptr;
  if (text.empty() || text[0] == '-') flag_error("seed", text, "an integer in 0..2^64-1");
  const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
  if (*end != '\0' || errno != 0) flag_error("seed", text, "an integer in 0..2^64-1");
  return v;
}

void add_flags(CLI::App* cmd, RunFlags& f) {
  auto& o = f.opt;
  o["config"] = cmd->add_option("--config", f.config,
                                "experiment JSON file (- for stdin); flags override it");
  o["out"] = cmd->add_option("--out", f.out, "write PREFIX.json and PREFIX.csv (atomically)");
  o["dump-default"] = cmd->add_flag(
      "--dump-default", f.dump_default,
      "print the experiment (the defaults, with any config and flags) as JSON and exit");
  o["threads"] = cmd->add_option("--threads", f.threads, "threads (default: all cores)");
  o["followers"] =
      cmd->add_option("--followers", f.followers, "N, followers behind the leader (10)");
  o["coordination"] = cmd->add_option("--coordination", f.coordination, "none | cacc (cacc)");
  o["r"] =
      cmd->add_option("--r", f.r, "predecessors each follower listens to: 1 CACC, >= 2 CACC+ (1)");
  o["tau"] = cmd->add_option("--tau", f.tau, "actuator lag tau, s (0.5)");
  o["tau0"] =
      cmd->add_option("--tau0", f.tau0, "lag bound of the string-stability region, s (0.5)");
  o["ka"] = cmd->add_option("--ka", f.ka, "acceleration gain per predecessor (0.2)");
  o["kv"] = cmd->add_option("--kv", f.kv, "velocity gain per predecessor, 1/s (0.92)");
  o["kp"] = cmd->add_option("--kp", f.kp, "spacing gain per predecessor, 1/s^2 (0.03)");
  o["hw"] = cmd->add_option("--hw", f.hw, "time headway, s (0.86)");
  o["d"] = cmd->add_option("--d", f.d, "standstill spacing, m (6)");
  o["v0"] = cmd->add_option("--v0", f.v0, "initial speed, m/s (25)");
  o["T"] = cmd->add_option("--T", f.T, "horizon, s (50)");
  o["h"] = cmd->add_option("--h", f.h, "time step, s (0.01)");
  o["D0"] = cmd->add_option("--D0", f.D0,
                            "leader decelerations, m/s^2: one value or a list (4.75 .. 9.75)")
                ->delimiter(',');
  o["samples"] = cmd->add_option("--samples", f.samples, "n, Monte Carlo samples per D0 (2000)");
  o["seed"] = cmd->add_option("--seed", f.seed, "seed of the generator (1)");
  o["integrator"] = cmd->add_option("--integrator", f.integrator, "paper | exact (paper)");
  o["followers-stop-at-rest"] = cmd->add_flag("--followers-stop-at-rest", f.followers_stop_at_rest,
                                              "brakes never drive a follower backwards");
  o["leader-lag"] = cmd->add_flag("--leader-lag", f.leader_lag,
                                  "the leader's command passes through the lag tau");
  o["pmf"] =
      cmd->add_option("--pmf", f.pmf_file, "deceleration pmf JSON file (see --dump-default's pmf)");
  o["pmf-shape"] = cmd->add_option("--pmf-shape", f.pmf_shape, "normal | uniform | table (normal)");
  o["pmf-lower"] =
      cmd->add_option("--pmf-lower", f.pmf_lower, "lowest value of the grid, m/s^2 (4.75)");
  o["pmf-upper"] =
      cmd->add_option("--pmf-upper", f.pmf_upper, "highest value of the grid, m/s^2 (9.75)");
  o["pmf-count"] = cmd->add_option("--pmf-count", f.pmf_count, "values on the grid (11)");
  o["pmf-mean"] = cmd->add_option("--pmf-mean", f.pmf_mean, "normal shape's mean, m/s^2 (7.25)");
  o["pmf-sigma"] = cmd->add_option("--pmf-sigma", f.pmf_sigma, "normal shape's sigma, m/s^2 (1.2)");
  o["pmf-values"] =
      cmd->add_option("--pmf-values", f.pmf_values, "table shape's values, m/s^2")->delimiter(',');
  o["pmf-probabilities"] =
      cmd->add_option("--pmf-probabilities", f.pmf_probabilities, "table shape's probabilities")
          ->delimiter(',');
}

//! Where each field's value came from, when not from the config: field path -> origin.
using Origins = std::map<std::string, std::string>;

//! Applies the --pmf file and the --pmf-* flags over the pmf `p`.
void apply_pmf_flags(const RunFlags& f, PmfSpec& p, Origins& origins, std::string& pmf_text) {
  if (f.given("pmf")) {
    pmf_text = read_text_file(f.pmf_file);
    const std::string where = f.pmf_file == "-" ? "<stdin>" : f.pmf_file;
    const auto j = parse_json_text(pmf_text, where);
    try {
      p = pmf_from_json(j, where, "pmf");
    } catch (const FieldError& e) {
      throw with_line(e, pmf_text);
    }
    origins["pmf"] = where;
  }
  if (f.given("pmf-shape")) {
    p.shape = static_cast<PmfSpec::Shape>(
        choice("pmf-shape", f.pmf_shape, {"table", "normal", "uniform"}));
  } else if (f.given("pmf-values") || f.given("pmf-probabilities")) {
    p.shape = PmfSpec::Shape::table;
  }
  const auto set = [&](const char* flag, const char* field, auto& target, const auto& value) {
    if (!f.given(flag)) return;
    target = value;
    origins[std::string("pmf.") + field] = fmt::format("command line (--{})", flag);
  };
  set("pmf-lower", "lower", p.lower_mps2, f.pmf_lower);
  set("pmf-upper", "upper", p.upper_mps2, f.pmf_upper);
  set("pmf-count", "count", p.count, f.pmf_count);
  set("pmf-mean", "mean", p.mean_mps2, f.pmf_mean);
  set("pmf-sigma", "sigma", p.sigma_mps2, f.pmf_sigma);
  set("pmf-values", "values", p.values_mps2, f.pmf_values);
  set("pmf-probabilities", "probabilities", p.probabilities, f.pmf_probabilities);
  const bool table = p.shape == PmfSpec::Shape::table, normal = p.shape == PmfSpec::Shape::normal;
  for (const char* flag : {"pmf-lower", "pmf-upper", "pmf-count", "pmf-mean", "pmf-sigma",
                           "pmf-values", "pmf-probabilities"}) {
    const std::string name = flag;
    const bool used = name == "pmf-values" || name == "pmf-probabilities" ? table
                      : name == "pmf-mean" || name == "pmf-sigma"         ? normal
                                                                          : !table;
    if (f.given(name) && !used)
      throw FieldError(
          name, "command line",
          fmt::format(
              "--{} is not used by pmf shape \"{}\" (normal takes --pmf-lower/-upper/-count/"
              "-mean/-sigma, uniform --pmf-lower/-upper/-count, table --pmf-values/-probabilities)",
              name, shape_name(p.shape)));
  }
}

//! The experiment the flags describe: the config (or the defaults), then every flag given.
Experiment build_experiment(const RunFlags& f, std::string& where, std::string& config_text,
                            Origins& origins, std::string& pmf_text) {
  Experiment e;
  where = "command line";
  if (f.given("config")) {
    where = f.config == "-" ? "<stdin>" : f.config;
    config_text = read_text_file(f.config);
    e = parse_experiment_text(config_text, where);
  }
  Scenario& s = e.scenario;
  const auto set = [&](const char* flag, auto& target, const auto& value) {
    if (!f.given(flag)) return;
    target = value;
    origins[flag] = fmt::format("command line (--{})", flag);
  };
  set("followers", s.followers, f.followers);
  if (f.given("coordination")) {
    s.coordination = choice("coordination", f.coordination, {"none", "cacc"}) == 0
                         ? Coordination::none
                         : Coordination::cacc;
    origins["coordination"] = "command line (--coordination)";
  }
  set("r", s.r, f.r);
  set("tau", s.tau_s, f.tau);
  set("tau0", s.tau0_s, f.tau0);
  set("ka", s.ka, f.ka);
  set("kv", s.kv, f.kv);
  set("kp", s.kp, f.kp);
  set("hw", s.hw_s, f.hw);
  set("d", s.d_m, f.d);
  set("v0", s.v0_mps, f.v0);
  set("T", s.T_s, f.T);
  set("h", s.h_s, f.h);
  set("D0", e.D0_mps2, f.D0);
  if (f.given("samples")) {
    e.samples =
        parse_count("samples", f.samples, 1, kMaxSamples,
                    fmt::format("samples (n) must be an integer in 1..2^40 ({})", kMaxSamples));
    origins["samples"] = "command line (--samples)";
  }
  if (f.given("seed")) {
    e.seed = parse_seed(f.seed);
    origins["seed"] = "command line (--seed)";
  }
  if (f.given("integrator")) {
    s.options.integrator = choice("integrator", f.integrator, {"paper", "exact"}) == 0
                               ? Integrator::paper
                               : Integrator::exact;
    origins["options"] = "command line (--integrator)";
  }
  set("followers-stop-at-rest", s.options.followers_stop_at_rest, f.followers_stop_at_rest);
  set("leader-lag", s.options.leader_lag, f.leader_lag);
  apply_pmf_flags(f, s.decel, origins, pmf_text);
  return e;
}

//! validate() with each error pointed at where its value came from: a flag, a file's line.
void validate_with_origins(const Experiment& e, const std::string& where,
                           const std::string& config_text, const Origins& origins,
                           const std::string& pmf_text) {
  try {
    validate(e, where);
  } catch (const FieldError& err) {
    std::string key = err.field();
    if (const auto b = key.find('['); b != std::string::npos) key = key.substr(0, b);
    for (const std::string& k : {err.field(), key, key.substr(0, key.find('.'))}) {
      const auto it = origins.find(k);
      if (it == origins.end()) continue;
      if (k == "pmf" && !pmf_text.empty() && it->second.rfind("command line", 0) != 0)
        throw with_line(FieldError(err.field(), it->second, err.detail()), pmf_text);
      throw FieldError(err.field(), it->second, err.detail());
    }
    if (!config_text.empty()) throw with_line(err, config_text);
    throw;
  }
}

std::string table_text(const Experiment& e, const std::vector<Tally>& tallies) {
  struct Row {
    std::string D0, p, n, s, sc;
  };
  std::vector<Row> rows = {{"D0", "P [95% interval]", "N +- se", "S +- se", "S|collision"}};
  for (std::size_t j = 0; j < tallies.size(); ++j) {
    const Metrics m = summarize(tallies[j]);
    rows.push_back(
        {fmt::format("{:g}", e.D0_mps2[j]),
         fmt::format("{:.4f} [{:.4f}, {:.4f}]", m.p_collision.mean, m.p_collision.lo,
                     m.p_collision.hi),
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
      s.hw_s, s.v0_mps, e.samples, e.seed, semantics_name(s.options));
  for (const auto& r : rows)
    out += fmt::format("{:>{}}  {:<{}}  {:>{}}  {:>{}}  {:>{}}\n", r.D0, w[0], r.p, w[1], r.n, w[2],
                       r.s, w[3], r.sc, w[4]);
  return out;
}

int run(const RunFlags& f) {
  auto log = spdlog::get(kLoggerName);
  std::string where, config_text, pmf_text;
  Origins origins;
  const Experiment e = build_experiment(f, where, config_text, origins, pmf_text);
  validate_with_origins(e, where, config_text, origins, pmf_text);
  if (f.given("threads") && (f.threads < 1 || f.threads > kMaxThreads))
    flag_error("threads", std::to_string(f.threads),
               fmt::format("threads must be in 1..{}", kMaxThreads));
  if (f.dump_default) {
    std::cout << experiment_to_json(e).dump(2) << '\n';
    return 0;
  }
  if (f.given("out")) {
    if (f.out.empty() || f.out.back() == '/')
      flag_error("out", f.out.empty() ? "\"\"" : f.out,
                 "a path prefix such as results/run1 (PREFIX.json, PREFIX.csv)");
    ensure_writable_directory(parent_directory(f.out));
  }

  for (const auto& w : warnings(e)) log->warn("{}", w);
  std::optional<bool> stable;
  if (e.scenario.coordination == Coordination::cacc) {
    const Scenario& s = e.scenario;
    stable = inside_region(s.r, s.ka, s.kv, s.kp, s.hw_s, s.tau0_s);
    if (!*stable)
      log->warn(
          "gains (ka, kv, kp) = ({}, {}, {}) lie outside the string-stability region for r = {} "
          "(hw = {} s, tau0 = {} s); running anyway: the region is a sufficient condition",
          s.ka, s.kv, s.kp, s.r, s.hw_s, s.tau0_s);
  }

  const int threads = f.given("threads") ? f.threads : 0;
  RunInfo info = start_run(e.seed, threads);
  Progress progress("run", e.samples * static_cast<std::int64_t>(e.D0_mps2.size()), "samples");
  RunControl control;
  control.threads = threads;
  control.cancel = &interrupt_flag();
  control.on_samples_done = [&progress](std::int64_t n) { progress.add(n); };
  const std::vector<Tally> tallies = simulate(e, control);
  progress.finish();
  finish_run(info);

  std::cout << table_text(e, tallies) << std::flush;
  if (f.given("out")) {
    nlohmann::json doc = result_to_json(e, tallies, info);
    doc["string_stable_region"] = stable ? nlohmann::json(*stable) : nlohmann::json(nullptr);
    write_file_atomically(f.out + ".json", doc.dump(2) + "\n");
    write_file_atomically(f.out + ".csv", experiment_table(e, tallies).to_string());
    log->info("wrote {}.json and {}.csv", f.out, f.out);
  }
  return 0;
}

RegisterCommand reg{"run", 10, [](CLI::App& app) -> std::function<int()> {
                      auto* cmd = app.add_subcommand(
                          "run", "simulate one experiment over a list of D0 values");
                      auto flags = std::make_shared<RunFlags>();
                      add_flags(cmd, *flags);
                      return [flags] { return run(*flags); };
                    }};

}  // namespace

}  // namespace platoon::cli
