//! `platoon bench`: vehicle-steps per second (samples x steps x followers / seconds) of the scalar
//! reference and of the kernel on one thread and on all threads, for r = 0 (no coordination) and
//! r = 1, 2, 3 at the paper's scenario (d = 6 m, D0 = 7.25 m/s^2); the median of --repeats runs.
//! `--informed`: the informed path's modes (loss, latency, noise, lags, connectivity) against the
//! ideal channel instead, and the floor of the noisy modes: their draws alone (bench_informed).
//! `--brakes`: how vehicles brake (leader profile, dead time, AEB, trucks) against the ideal
//! platoon with and without its early exit (the braking stages turn it off).

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <functional>
#include <iterator>
#include <iostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include "cli/command_registry.h"
#include "cli/flag_parse.h"
#include "cli/interrupt.h"
#include "cli/logging.h"
#include "core/parallel.h"
#include "core/pmf.h"
#include "kernel/batch_kernel.h"
#include "kernel/reference.h"
#include "kernel/simulate.h"
#include "model/validate.h"

namespace platoon::cli {

namespace {

struct BenchFlags {
  std::int64_t samples = 4096;
  std::int64_t reference_samples = 256;
  int repeats = 3;
  int threads = 0;
  std::uint64_t seed = 1;
  bool informed = false;  //!< the informed-path table instead (bench_informed)
  bool brakes = false;    //!< the braking modes' table instead (bench_modes)
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

//! Median over repeats of vehicle-steps per second of `body`, which simulates `samples` samples.
template <class F>
double rate(const Scenario& s, std::int64_t samples, int repeats, F&& body) {
  const double work = static_cast<double>(samples) * static_cast<double>(s.steps()) * s.followers;
  std::vector<double> rates;
  for (int k = 0; k < repeats; ++k) {
    if (interrupt_flag().load()) throw Cancelled();
    const auto t0 = std::chrono::steady_clock::now();
    body();
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rates.push_back(work / std::max(sec, 1e-9));
  }
  return median(rates);
}

//! The experiment a bench row runs: `s` at one D0, the flags' samples and seed, in `precision`.
Experiment bench_experiment(const Scenario& s, const BenchFlags& f, double D0,
                            Precision precision) {
  Experiment e;
  e.scenario = s;
  e.scenario.precision = precision;
  e.D0_mps2 = {D0};
  e.samples = f.samples;
  e.seed = f.seed;
  validate(e, "bench");
  return e;
}

//! The scalar reference's rate on `s` (--reference-samples samples, the median of --repeats).
double reference_rate(const Scenario& s, const BenchFlags& f, double D0) {
  const Pmf pmf(s.decel);
  volatile double sink = 0;
  const double r = rate(s, f.reference_samples, f.repeats, [&] {
    double acc = 0;
    for (std::int64_t i = 0; i < f.reference_samples; ++i)
      acc += reference_sample(s, pmf, D0, f.seed, static_cast<std::uint64_t>(i)).rv_sum();
    sink = sink + acc;
  });
  return r;
}

//! Medians over repeats of the rates of several bodies (each simulating `samples` samples), run in
//! turn within each repeat: a change of load on a shared machine then hits them alike, and the
//! ratios between them stay fair.
std::vector<double> interleaved_rates(const Scenario& s, std::int64_t samples, int repeats,
                                      const std::vector<std::function<void()>>& bodies) {
  const double work = static_cast<double>(samples) * static_cast<double>(s.steps()) * s.followers;
  std::vector<std::vector<double>> rates(bodies.size());
  for (int k = 0; k < repeats; ++k)
    for (std::size_t b = 0; b < bodies.size(); ++b) {
      if (interrupt_flag().load()) throw Cancelled();
      const auto t0 = std::chrono::steady_clock::now();
      bodies[b]();
      const double sec =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      rates[b].push_back(work / std::max(sec, 1e-9));
    }
  std::vector<double> out;
  for (auto& r : rates) out.push_back(median(r));
  return out;
}
int bench_informed(const BenchFlags& f);
int bench_brakes(const BenchFlags& f);

int bench(const BenchFlags& f) {
  const auto bad = [](const std::string& flag, auto value, const std::string& allowed) {
    throw FieldError(flag, "command line",
                     fmt::format("--{} = {} is not allowed: {}", flag, value, allowed));
  };
  if (f.samples < 1 || f.samples > (std::int64_t{1} << 30))
    bad("samples", f.samples, "samples must be in 1..2^30");
  if (f.reference_samples < 1 || f.reference_samples > (std::int64_t{1} << 30))
    bad("reference-samples", f.reference_samples, "reference-samples must be in 1..2^30");
  if (f.repeats < 1 || f.repeats > 1000) bad("repeats", f.repeats, "repeats must be in 1..1000");
  if (f.threads < 0 || f.threads > 4096)
    bad("threads", f.threads, "threads must be in 1..4096 (0: all cores)");
  if (f.informed && f.brakes)
    bad("brakes", "true", "--informed and --brakes each choose a table: give one of them");
  if (f.informed) return bench_informed(f);
  if (f.brakes) return bench_brakes(f);
  const int all = f.threads > 0 ? f.threads : hardware_threads();
  const double D0 = 7.25;

  std::cout << fmt::format(
      "# platoon bench: kernel ISA {}, {} threads (all), d = 6 m, D0 = {} m/s^2, "
      "kernel {} samples, reference {} samples, median of {} repeats\n",
      kernel_isa(), all, D0, f.samples, f.reference_samples, f.repeats);
  std::cout << fmt::format(
      "# rates in vehicle-steps per second (samples x K steps x followers / s, K even where the "
      "early exit stops a sample sooner); x: a rate over the reference's (one thread)\n");
  std::cout
      << "# double: the default, bit-identical flags to the reference, with the early exit "
         "where its proof applies (r = 1, kernel/horizon_bound.h); full: double 1T without it\n";
  std::cout << "# single: precision single (float lanes), validated statistically against double, "
               "not bit-identical to it; full horizon\n";
  const std::string nT = fmt::format("{}T", all);
  const auto row = [](auto... cells) {
    return fmt::format(
        "{:>2}  {:>10}  {:>10}  {:>10}  {:>10}  {:>10}  {:>8}  {:>8}  {:>8}  {:>8}  "
        "{:>10}  {:>8}  {:>8}\n",
        cells...);
  };
  std::cout << row("r", "reference", "double 1T", "double " + nT, "single 1T", "single " + nT,
                   "dbl/ref", "dbl/ref", "sgl/ref", "sgl/ref", "full 1T", "dbl/full", "sgl/full");
  std::cout << row("", "1T", "", "", "", "", "1T", nT, "1T", nT, "", "1T", "1T");
  const auto times = [](double x) { return fmt::format("{:.1f}x", x); };
  // Per r: the reference, then the kernel in double and in single precision, each on one thread
  // and on all, and double on one thread without the early exit.
  for (int r = 0; r <= 3; ++r) {
    Scenario s;
    s.d_m = 6.0;
    s.coordination = r == 0 ? Coordination::none : Coordination::cacc;
    s.r = std::max(r, 1);
    const Experiment e = bench_experiment(s, f, D0, Precision::double_precision);
    const Experiment e_single = bench_experiment(s, f, D0, Precision::single_precision);
    volatile double sink = 0;
    const double ref = reference_rate(s, f, D0);
    RunControl one;
    one.threads = 1;
    one.cancel = &interrupt_flag();
    RunControl many = one;
    many.threads = all;
    // Enough tasks for every thread to stay busy (the split never changes the result).
    many.chunk_samples = std::max<std::int64_t>(64, (f.samples / (8 * all)) / 64 * 64);
    const auto run = [&](const Experiment& x, const RunControl& c) {
      return [&x, &c, &sink] { sink = sink + simulate(x, c)[0].severity.value(); };
    };
    const auto full_horizon = [&] {
      force_full_horizon(true);
      sink = sink + simulate(e, one)[0].severity.value();
      force_full_horizon(false);
    };
    const std::vector<double> k = interleaved_rates(
        s, f.samples, f.repeats,
        {run(e, one), run(e_single, one), run(e, many), run(e_single, many), full_horizon});
    const double d1 = k[0], s1 = k[1], dn = k[2], sn = k[3], full1 = k[4];
    std::cout << row(r, fmt::format("{:.3e}", ref), fmt::format("{:.3e}", d1),
                     fmt::format("{:.3e}", dn), fmt::format("{:.3e}", s1),
                     fmt::format("{:.3e}", sn), times(d1 / ref), times(dn / ref), times(s1 / ref),
                     times(sn / ref), fmt::format("{:.3e}", full1),
                     fmt::format("{:.2f}x", d1 / full1), fmt::format("{:.2f}x", s1 / full1))
              << std::flush;
  }
  std::cout << "# r = 0: no coordination (Table I baseline); r = 1: CACC; r >= 2: CACC+\n";
  return 0;
}

// ---- The informed path (issue 12): imperfect information against the ideal fast path. --------

//! One row of the informed or the braking table: a name and what it turns on; full_horizon: run
//! without the early exit (force_full_horizon).
struct InformedMode {
  const char* name;
  void (*set)(Scenario&);
  bool full_horizon = false;
};

const InformedMode kInformedModes[] = {
    {"ideal (fast path)", [](Scenario&) {}},
    {"bernoulli 0.3",
     [](Scenario& s) {
       s.comms.loss = LossModel::bernoulli;
       s.comms.loss_p = 0.3;
     }},
    {"beacon+latency 0.1 s",
     [](Scenario& s) {
       s.comms.beacon_s = 0.1;
       s.comms.latency_s = 0.1;
     }},
    {"noise 0.2 m, 0.1 m/s",
     [](Scenario& s) {
       s.sensors.gap_noise_m = 0.2;
       s.sensors.rel_speed_noise_mps = 0.1;
     }},
    {"noise, radar 0.05 s",
     [](Scenario& s) {
       s.sensors.gap_noise_m = 0.2;
       s.sensors.rel_speed_noise_mps = 0.1;
       s.sensors.period_s = 0.05;
     }},
    {"tau uniform [0.2, 0.5]",
     [](Scenario& s) {
       s.vehicles.lag = LagModel::uniform;
       s.vehicles.tau_min_s = 0.2;
       s.vehicles.tau_max_s = 0.5;
     }},
    {"tau uniform, stop at rest",
     [](Scenario& s) {
       s.vehicles.lag = LagModel::uniform;
       s.vehicles.tau_min_s = 0.2;
       s.vehicles.tau_max_s = 0.5;
       s.options.followers_stop_at_rest = true;
     }},
    {"penetration 0.7",
     [](Scenario& s) {
       s.vehicles.connected = Connectivity::penetration;
       s.vehicles.penetration = 0.7;
     }},
    {"loss+latency+noise",
     [](Scenario& s) {
       s.comms.beacon_s = 0.1;
       s.comms.latency_s = 0.1;
       s.comms.loss = LossModel::bernoulli;
       s.comms.loss_p = 0.3;
       s.sensors.gap_noise_m = 0.2;
       s.sensors.rel_speed_noise_mps = 0.1;
     }},
};

//! The mode of kInformedModes with this name.
const InformedMode& informed_mode(std::string_view name) {
  for (const InformedMode& m : kInformedModes)
    if (name == m.name) return m;
  throw std::logic_error("bench: no informed mode '" + std::string(name) + "'");
}

//! `platoon bench --informed`: for r = 1..3, vehicle-steps per second of the reference and of the
//! kernel on one thread in each informed mode, and the kernel's rate as a fraction of the ideal
//! channel's (the fast path), all measured in this run; beside it the kernel in precision single
//! (the informed loop's float twin; on the ideal channel the fast path's float loop), measured in
//! turn with double (interleaved_rates), and its rate over double's.
//! The rows of a table of modes at one r (bench_informed, bench_brakes), printed as they are
//! measured; `ideal` (0 on entry) becomes the first mode's kernel rate.
void bench_modes(const BenchFlags& f, const InformedMode* modes, std::size_t count, int r,
                 double& ideal) {
  const double D0 = 7.25;
  for (std::size_t i = 0; i < count; ++i) {
    const InformedMode& m = modes[i];
    Scenario s;
    s.d_m = 6.0;
    s.r = r;
    m.set(s);
    const Experiment e = bench_experiment(s, f, D0, Precision::double_precision);
    const Experiment e_single = bench_experiment(s, f, D0, Precision::single_precision);
    volatile double sink = 0;
    const double ref = reference_rate(s, f, D0);
    RunControl one;
    one.threads = 1;
    one.cancel = &interrupt_flag();
    const bool full = m.full_horizon;
    const auto run = [&](const Experiment& x) {
      return [&x, &one, &sink, full] {
        if (full) force_full_horizon(true);
        sink = sink + simulate(x, one)[0].severity.value();
        if (full) force_full_horizon(false);
      };
    };
    const std::vector<double> k =
        interleaved_rates(s, f.samples, f.repeats, {run(e), run(e_single)});
    const double k1 = k[0], s1 = k[1];
    if (ideal == 0) ideal = k1;
    std::cout << fmt::format(
                     "{:>2}  {:<30}  {:>12.3e}  {:>12.3e}  {:>8.2f}x  {:>9.1f}x  {:>12.3e}  "
                     "{:>7.2f}x\n",
                     r, m.name, ref, k1, k1 / ideal, k1 / ref, s1, s1 / k1)
              << std::flush;
  }
}

//! The header of a table of modes.
void modes_header(const char* flag, const BenchFlags& f) {
  std::cout << fmt::format(
      "# platoon bench {}: kernel ISA {}, 1 thread, d = 6 m, D0 = 7.25 m/s^2, kernel {} "
      "samples, reference {} samples, median of {} repeats\n",
      flag, kernel_isa(), f.samples, f.reference_samples, f.repeats);
  std::cout << "# rates in vehicle-steps per second; 'of ideal' = kernel rate / the first row's "
               "(same r); single: precision single, validated statistically against double; "
               "sgl/dbl: its rate over the double kernel's (measured in turn)\n";
  std::cout << fmt::format("{:>2}  {:<30}  {:>12}  {:>12}  {:>9}  {:>10}  {:>12}  {:>8}\n", "r",
                           "mode", "reference", "kernel 1T", "of ideal", "kernel/ref", "single 1T",
                           "sgl/dbl");
}

//! How vehicles brake (issue 33), against the ideal platoon: its fast path (the early exit) and
//! its full horizon, since the dead time, AEB and trucks turn the early exit off
//! (kernel/horizon_bound.h; the leader's profile keeps it).
const InformedMode kBrakingModes[] = {
    {"ideal (fast path)", [](Scenario&) {}},
    {"ideal, full horizon", [](Scenario&) {}, true},
    {"leader jerk 10", [](Scenario& s) { s.leader.jerk_mps3 = 10; }},
    {"leader staged 3 for 0.5 s",
     [](Scenario& s) {
       s.leader.stage_decel_mps2 = 3;
       s.leader.stage_time_s = 0.5;
     }},
    {"dead time 0.2 s", [](Scenario& s) { s.brakes.dead_time_s = 0.2; }},
    {"AEB 1.5 s", [](Scenario& s) { s.brakes.aeb_ttc_s = 1.5; }},
    {"trucks share 0.3",
     [](Scenario& s) {
       s.trucks.members = TruckMembers::share;
       s.trucks.share = 0.3;
       s.trucks.tau_s = 0.7;
       s.trucks.dead_time_s = 0.3;
     }},
    {"all four",
     [](Scenario& s) {
       s.leader.jerk_mps3 = 10;
       s.brakes.dead_time_s = 0.2;
       s.brakes.aeb_ttc_s = 1.5;
       s.trucks.members = TruckMembers::share;
       s.trucks.share = 0.3;
       s.trucks.tau_s = 0.7;
       s.trucks.dead_time_s = 0.3;
     }},
};

int bench_brakes(const BenchFlags& f) {
  modes_header("--brakes", f);
  for (int r = 1; r <= 3; ++r) {
    double ideal = 0;
    bench_modes(f, kBrakingModes, std::size(kBrakingModes), r, ideal);
  }
  std::cout << "# the dead time, AEB and trucks turn the early exit off (the leader's profile keeps "
               "it): compare them with the full-horizon row\n";
  return 0;
}

int bench_informed(const BenchFlags& f) {
  const double D0 = 7.25;
  modes_header("--informed", f);
  for (int r = 1; r <= 3; ++r) {
    double ideal = 0;
    bench_modes(f, kInformedModes, std::size(kInformedModes), r, ideal);
    // The floor under every mode with noise: the kernel's radar-noise draws alone (one Philox
    // draw per two followers and step, as MODEL.md asks), without the dynamics. No informed run
    // with noise on can be faster than the second row.
    const std::pair<const char*, DrawFloor> floors[] = {
        {"floor: philox draws only", DrawFloor::philox},
        {"floor: noise draws only", DrawFloor::radar_noise}};
    for (const auto& [name, which] : floors) {
      Scenario s;
      s.d_m = 6.0;
      s.r = r;
      informed_mode("noise 0.2 m, 0.1 m/s").set(s);  // the draws of that mode, alone
      const int lanes = RunControl{}.lanes;
      BatchKernel kernel(s, D0, f.seed, lanes);
      volatile double sink = 0;
      const double k1 = rate(s, f.samples, f.repeats, [&] {
        double acc = 0;
        for (std::int64_t first = 0; first < f.samples; first += lanes) {
          if (interrupt_flag().load()) throw Cancelled();
          const auto count = static_cast<int>(std::min<std::int64_t>(lanes, f.samples - first));
          acc += kernel.draw_floor(static_cast<std::uint64_t>(first), count, which);
        }
        sink = sink + acc;
      });
      std::cout << fmt::format("{:>2}  {:<30}  {:>12}  {:>12.3e}  {:>8.2f}x  {:>10}\n", r, name,
                               "-", k1, k1 / ideal, "-")
                << std::flush;
    }
  }
  std::cout << "# floor rows: the radar-noise draws of the noisy modes alone (Philox4x32-10 per "
               "two followers and step; then Box-Muller in float), no dynamics: an upper bound on "
               "any rate with noise on\n";
  return 0;
}

RegisterCommand register_bench{
    "bench", 90, [](CLI::App& app) -> std::function<int()> {
      auto* cmd =
          app.add_subcommand("bench", "vehicle-steps per second of the reference and the kernel");
      auto f = std::make_shared<BenchFlags>();
      // Values are read as text and checked by the one flag rule (cli/flag_parse.h), so that
      // `--samples ''`, `--seed 0x5` or `--repeats 3.5` are refused here as everywhere else.
      auto* samples = cmd->add_option("--samples", "kernel samples per measurement (4096)");
      auto* reference =
          cmd->add_option("--reference-samples", "scalar reference samples per measurement (256)");
      auto* repeats =
          cmd->add_option("--repeats", "measurements per rate; the median is shown (3)");
      auto* threads =
          cmd->add_option("--threads", "threads of the 'all' column, 0 = all cores (0)");
      auto* seed = cmd->add_option("--seed", "seed of the generator (1)");
      auto* informed = cmd->add_flag("--informed")
                           ->description(
                               "the informed path instead: loss, latency, noise, lags, "
                               "connectivity against the ideal channel, and the noise draws "
                               "alone (the floor under any run with noise)");
      auto* brakes = cmd->add_flag("--brakes")
                         ->description(
                             "how vehicles brake instead: the leader's profile, dead time, AEB "
                             "and trucks against the ideal platoon with and without its early "
                             "exit");
      return [=] {
        constexpr std::int64_t kMaxSamples = std::int64_t{1} << 30;
        if (const std::string* v = single_flag_value(samples, "samples"))
          f->samples = parse_integer_flag("samples", *v, 1, kMaxSamples);
        if (const std::string* v = single_flag_value(reference, "reference-samples"))
          f->reference_samples = parse_integer_flag("reference-samples", *v, 1, kMaxSamples);
        if (const std::string* v = single_flag_value(repeats, "repeats"))
          f->repeats = static_cast<int>(parse_integer_flag("repeats", *v, 1, 1000));
        if (const std::string* v = single_flag_value(threads, "threads"))
          f->threads = static_cast<int>(parse_integer_flag("threads", *v, 0, 4096));
        if (const std::string* v = single_flag_value(seed, "seed"))
          f->seed = parse_unsigned_flag("seed", *v, 0, UINT64_MAX);
        f->informed = switch_given(informed, "informed");
        f->brakes = switch_given(brakes, "brakes");
        return bench(*f);
      };
    }};

}  // namespace

}  // namespace platoon::cli
