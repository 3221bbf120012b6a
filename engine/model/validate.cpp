#include "model/validate.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/pmf.h"

namespace platoon {

namespace {

//! Largest number of values a pmf may have (the sampler searches them linearly).
constexpr int kMaxPmfValues = 100000;

[[noreturn]] void fail(const std::string& where, const std::string& field, const std::string& value,
                       const std::string& allowed) {
  throw FieldError(field, where, fmt::format("{} = {} is not allowed: {}", field, value, allowed));
}

void finite(const std::string& where, const std::string& field, double x) {
  if (!std::isfinite(x))
    fail(where, field, fmt::format("{}", x), fmt::format("{} must be a finite number", field));
}

void positive(const std::string& where, const std::string& field, double x, const char* unit) {
  finite(where, field, x);
  if (!(x > 0))
    fail(where, field, fmt::format("{}", x), fmt::format("{} must be > 0 ({})", field, unit));
}

void non_negative(const std::string& where, const std::string& field, double x, const char* unit) {
  finite(where, field, x);
  if (!(x >= 0))
    fail(where, field, fmt::format("{}", x), fmt::format("{} must be >= 0 ({})", field, unit));
}

void validate_pmf(const PmfSpec& p, const std::string& where) {
  using Shape = PmfSpec::Shape;
  if (p.shape == Shape::table) {
    if (p.values_mps2.empty())
      fail(where, "pmf.values", "[]", "pmf.values must list at least one value");
    if (p.values_mps2.size() > static_cast<std::size_t>(kMaxPmfValues))
      fail(where, "pmf.values", fmt::format("a list of {}", p.values_mps2.size()),
           fmt::format("pmf.values may list at most {} values", kMaxPmfValues));
    if (p.values_mps2.size() != p.probabilities.size())
      fail(where, "pmf.probabilities", fmt::format("a list of {}", p.probabilities.size()),
           fmt::format("pmf.values and pmf.probabilities must have the same length ({} values)",
                       p.values_mps2.size()));
    for (std::size_t j = 0; j < p.values_mps2.size(); ++j)
      positive(where, fmt::format("pmf.values[{}]", j), p.values_mps2[j], "m/s^2");
    double total = 0;
    for (std::size_t j = 0; j < p.probabilities.size(); ++j) {
      non_negative(where, fmt::format("pmf.probabilities[{}]", j), p.probabilities[j],
                   "a probability");
      total += p.probabilities[j];
    }
    if (std::abs(total - 1.0) > 1e-9)
      fail(where, "pmf.probabilities", fmt::format("a list summing to {:.12g}", total),
           "pmf.probabilities must sum to 1 within 1e-9");
  } else {
    if (p.count < 1 || p.count > kMaxPmfValues)
      fail(where, "pmf.count", fmt::format("{}", p.count),
           fmt::format("pmf.count must be in 1..{}", kMaxPmfValues));
    positive(where, "pmf.lower", p.lower_mps2, "m/s^2");
    positive(where, "pmf.upper", p.upper_mps2, "m/s^2");
    if (p.upper_mps2 < p.lower_mps2)
      fail(where, "pmf.upper", fmt::format("{}", p.upper_mps2),
           fmt::format("pmf.upper must be >= pmf.lower ({})", p.lower_mps2));
    if (p.count == 1 && p.upper_mps2 != p.lower_mps2)
      fail(where, "pmf.count", "1",
           "pmf.count = 1 needs pmf.lower == pmf.upper (one value); use count >= 2");
    if (p.shape == Shape::normal) {
      finite(where, "pmf.mean", p.mean_mps2);
      positive(where, "pmf.sigma", p.sigma_mps2, "m/s^2");
    }
  }
  // The constructor is the last word (it is what the kernel uses): wrap whatever it still refuses.
  try {
    Pmf pmf(p);
  } catch (const std::invalid_argument& e) {
    throw FieldError("pmf", where, fmt::format("the pmf is not allowed: {}", e.what()));
  }
}

}  // namespace

void validate(const Experiment& e, const std::string& where) {
  const Scenario& s = e.scenario;
  if (s.followers < 1 || s.followers > kMaxFollowers)
    fail(where, "followers", fmt::format("{}", s.followers),
         fmt::format("followers (N) must be in 1..{}", kMaxFollowers));
  if (s.coordination == Coordination::cacc) {
    if (s.r < 1 || s.r > s.followers)
      fail(where, "r", fmt::format("{}", s.r),
           fmt::format("r must be in 1..followers (1..{}) when coordination is cacc", s.followers));
  } else if (s.r < 0 || s.r > s.followers) {
    fail(where, "r", fmt::format("{}", s.r),
         fmt::format("r must be in 0..followers (0..{}); it is unused when coordination is none",
                     s.followers));
  }
  positive(where, "tau", s.tau_s, "s");
  positive(where, "tau0", s.tau0_s, "s");
  finite(where, "ka", s.ka);
  finite(where, "kv", s.kv);
  finite(where, "kp", s.kp);
  non_negative(where, "hw", s.hw_s, "s");
  non_negative(where, "d", s.d_m, "m");
  non_negative(where, "v0", s.v0_mps, "m/s");
  positive(where, "T", s.T_s, "s");
  positive(where, "h", s.h_s, "s");
  if (s.h_s > s.tau_s / 5)
    fail(where, "h", fmt::format("{}", s.h_s),
         fmt::format(
             "h must be small against tau: h <= tau/5 = {} s (tau/20 = {} s or less is advised)",
             s.tau_s / 5, s.tau_s / 20));
  const double K = s.T_s / s.h_s;
  if (!(K <= kMaxSteps))
    fail(where, "T", fmt::format("{}", s.T_s),
         fmt::format("T/h must be at most {:g} steps, got {:g} (T = {} s, h = {} s)", kMaxSteps, K,
                     s.T_s, s.h_s));
  if (std::abs(K - std::round(K)) > 1e-9 * std::max(1.0, K))
    fail(
        where, "T", fmt::format("{}", s.T_s),
        fmt::format("T/h must be a whole number of steps within 1e-9, got T/h = {:.12g} (h = {} s)",
                    K, s.h_s));
  if (std::llround(K) < 1)
    fail(where, "T", fmt::format("{}", s.T_s), "T/h must be at least 1 step");

  if (e.D0_mps2.empty())
    fail(where, "D0", "[]", "D0 must list at least one leader deceleration (m/s^2, > 0)");
  for (std::size_t j = 0; j < e.D0_mps2.size(); ++j) {
    const std::string field = e.D0_mps2.size() == 1 ? "D0" : fmt::format("D0[{}]", j);
    positive(where, field, e.D0_mps2[j], "m/s^2");
  }
  validate_pmf(s.decel, where);
  if (e.samples < 1 || e.samples > kMaxSamples)
    fail(where, "samples", fmt::format("{}", e.samples),
         fmt::format("samples (n) must be in 1..2^40 ({})", kMaxSamples));
}

std::vector<std::string> warnings(const Experiment& e) {
  std::vector<std::string> w;
  const Scenario& s = e.scenario;
  if (s.h_s > s.tau_s / 20)
    w.push_back(fmt::format(
        "h = {} s is close to tau = {} s (more than tau/20 = {} s): the lag dynamics are "
        "stepped coarsely",
        s.h_s, s.tau_s, s.tau_s / 20));
  if (s.tau_s > s.tau0_s)
    w.push_back(fmt::format(
        "tau = {} s exceeds tau0 = {} s: the string-stability region, computed for lags up "
        "to tau0, does not cover this lag",
        s.tau_s, s.tau0_s));
  // Slowest possible stop: the smallest deceleration any vehicle can have.
  double slowest = e.D0_mps2.empty() ? 0 : *std::min_element(e.D0_mps2.begin(), e.D0_mps2.end());
  try {
    Pmf pmf(s.decel);
    for (double v : pmf.values()) slowest = std::min(slowest, v);
  } catch (const std::invalid_argument&) {
  }
  if (slowest > 0 && s.v0_mps > 0) {
    const double stop_s = s.v0_mps / slowest;
    const double margin_s = 10.0;
    if (s.T_s < stop_s + margin_s)
      w.push_back(fmt::format(
          "horizon T = {} s may be too short for the platoon to stop: braking from v0 = {} m/s "
          "at {} m/s^2 takes {:.3g} s; T >= {:.3g} s (that plus {} s) is advised",
          s.T_s, s.v0_mps, slowest, stop_s, stop_s + margin_s, margin_s));
  }
  if (s.v0_mps == 0) w.push_back("v0 = 0: the platoon is at rest and nothing can collide");
  std::vector<double> sorted = e.D0_mps2;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t j = 1; j < sorted.size(); ++j)
    if (sorted[j] == sorted[j - 1]) {
      w.push_back(fmt::format("D0 lists {} more than once: the same numbers are computed twice",
                              sorted[j]));
      break;
    }
  if (e.samples < 100)
    w.push_back(fmt::format("samples = {} is small: the estimates' standard errors will be large",
                            e.samples));
  if (s.T_s / s.h_s > 1e7)
    w.push_back(fmt::format("T/h = {:.3g} steps per sample: this run will be slow", s.T_s / s.h_s));
  return w;
}

}  // namespace platoon
