#include "model/proposal.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace platoon {

Proposal::Proposal(const Pmf& p, const std::vector<std::vector<double>>& g, double alpha,
                   int followers)
    : count_(static_cast<int>(p.values().size())), followers_(followers) {
  if (!(alpha > 0 && alpha <= 1)) throw std::invalid_argument("proposal: alpha must be in (0, 1]");
  if (g.size() != 1 && g.size() != static_cast<std::size_t>(followers))
    throw std::invalid_argument("proposal: one row or one row per follower");
  const auto& probs = p.probabilities();
  for (int l = 1; l <= followers; ++l) {
    const std::vector<double>& row = g.size() == 1 ? g[0] : g[static_cast<std::size_t>(l - 1)];
    if (row.size() != static_cast<std::size_t>(count_))
      throw std::invalid_argument("proposal: a row of " + std::to_string(row.size()) +
                                  " weights for a pmf of " + std::to_string(count_) + " values");
    double total = 0;
    for (double x : row) {
      if (!(x >= 0) || !std::isfinite(x))
        throw std::invalid_argument("proposal: weights must be finite and >= 0");
      total += x;
    }
    if (!(total > 0)) throw std::invalid_argument("proposal: a row of weights sums to 0");
    double running = 0;
    for (int j = 0; j < count_; ++j) {
      const double pj = probs[static_cast<std::size_t>(j)];
      const double q = alpha * pj + (1 - alpha) * row[static_cast<std::size_t>(j)] / total;
      q_.push_back(q);
      running += q;
      cdf_.push_back(j == count_ - 1 ? 1.0 : running);
      // A point p never takes is never drawn by crude MC either: its ratio is 0.
      ratio_.push_back(q > 0 ? pj / q : 0.0);
    }
  }
}

std::vector<std::vector<double>> Proposal::table_rows(const std::vector<double>& table, int count,
                                                      int followers) {
  const std::size_t c = static_cast<std::size_t>(count);
  if (table.size() == c) return {table};
  if (table.size() != c * static_cast<std::size_t>(followers))
    throw std::invalid_argument("proposal table: " + std::to_string(table.size()) +
                                " weights, expected " + std::to_string(count) + " or " +
                                std::to_string(count * followers));
  std::vector<std::vector<double>> rows;
  for (int l = 0; l < followers; ++l)
    rows.emplace_back(table.begin() + static_cast<std::ptrdiff_t>(l * c),
                      table.begin() + static_cast<std::ptrdiff_t>((l + 1) * c));
  return rows;
}

Proposal Proposal::from_spec(const Pmf& p, const SamplingSpec& spec, int followers) {
  const int count = static_cast<int>(p.values().size());
  switch (spec.proposal) {
    case ProposalKind::tilt: {
      const double mean = p.mean();
      std::vector<double> row;
      for (int j = 0; j < count; ++j)
        row.push_back(
            p.probabilities()[static_cast<std::size_t>(j)] *
            std::exp(-spec.tilt_per_mps2 * (p.values()[static_cast<std::size_t>(j)] - mean)));
      return Proposal(p, {row}, spec.alpha, followers);
    }
    case ProposalKind::table:
      return Proposal(p, table_rows(spec.table, count, followers), spec.alpha, followers);
    case ProposalKind::cross_entropy:
      break;
  }
  throw std::logic_error("proposal: a cross_entropy proposal is tuned, not given");
}

std::vector<std::vector<double>> Proposal::rows() const {
  std::vector<std::vector<double>> out;
  for (int l = 0; l < followers_; ++l)
    out.emplace_back(q_.begin() + static_cast<std::ptrdiff_t>(l * count_),
                     q_.begin() + static_cast<std::ptrdiff_t>((l + 1) * count_));
  return out;
}

}  // namespace platoon
