#include "core/pmf.h"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace platoon {

namespace {

std::vector<double> even_grid(const PmfSpec& spec) {
  if (spec.count < 1) throw std::invalid_argument(fmt::format("pmf.count must be >= 1, got {}", spec.count));
  if (!(spec.lower_mps2 > 0) || !std::isfinite(spec.upper_mps2) || spec.upper_mps2 < spec.lower_mps2)
    throw std::invalid_argument(fmt::format("pmf needs 0 < lower <= upper, got lower = {}, upper = {}",
                                            spec.lower_mps2, spec.upper_mps2));
  if (spec.count == 1 && spec.upper_mps2 != spec.lower_mps2)
    throw std::invalid_argument("pmf.count = 1 needs lower == upper");
  std::vector<double> v(spec.count);
  for (int j = 0; j < spec.count; ++j)
    v[j] = spec.count == 1 ? spec.lower_mps2
                           : spec.lower_mps2 + (spec.upper_mps2 - spec.lower_mps2) * j / (spec.count - 1);
  return v;
}

}  // namespace

Pmf::Pmf(const PmfSpec& spec) {
  switch (spec.shape) {
    case PmfSpec::Shape::table: {
      values_ = spec.values_mps2;
      probs_ = spec.probabilities;
      if (values_.empty()) throw std::invalid_argument("pmf.values must not be empty");
      if (values_.size() != probs_.size())
        throw std::invalid_argument(fmt::format(
            "pmf.values and pmf.probabilities must have the same length, got {} and {}",
            values_.size(), probs_.size()));
      double total = 0;
      for (std::size_t j = 0; j < values_.size(); ++j) {
        if (!(values_[j] > 0) || !std::isfinite(values_[j]))
          throw std::invalid_argument(fmt::format("pmf.values[{}] must be > 0, got {}", j, values_[j]));
        if (!(probs_[j] >= 0) || !std::isfinite(probs_[j]))
          throw std::invalid_argument(fmt::format("pmf.probabilities[{}] must be >= 0, got {}", j, probs_[j]));
        total += probs_[j];
      }
      if (std::abs(total - 1.0) > 1e-9)
        throw std::invalid_argument(fmt::format(
            "pmf.probabilities must sum to 1 within 1e-9, got {:.12g}", total));
      break;
    }
    case PmfSpec::Shape::normal: {
      if (!(spec.sigma_mps2 > 0) || !std::isfinite(spec.sigma_mps2))
        throw std::invalid_argument(fmt::format("pmf.sigma must be > 0, got {}", spec.sigma_mps2));
      if (!std::isfinite(spec.mean_mps2))
        throw std::invalid_argument("pmf.mean must be a finite number");
      values_ = even_grid(spec);
      probs_.resize(values_.size());
      double total = 0;
      for (std::size_t j = 0; j < values_.size(); ++j) {
        const double z = (values_[j] - spec.mean_mps2) / spec.sigma_mps2;
        probs_[j] = std::exp(-0.5 * z * z);
        total += probs_[j];
      }
      if (!(total > 0)) throw std::invalid_argument("pmf.normal puts no mass on the grid");
      for (double& p : probs_) p /= total;
      break;
    }
    case PmfSpec::Shape::uniform: {
      values_ = even_grid(spec);
      probs_.assign(values_.size(), 1.0 / static_cast<double>(values_.size()));
      break;
    }
  }
  cdf_.resize(probs_.size());
  double run = 0;
  for (std::size_t j = 0; j < probs_.size(); ++j) cdf_[j] = (run += probs_[j]);
  cdf_.back() = 1.0;
}

double Pmf::mean() const {
  double m = 0;
  for (std::size_t j = 0; j < values_.size(); ++j) m += values_[j] * probs_[j];
  return m;
}

}  // namespace platoon
