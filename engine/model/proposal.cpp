#include "model/proposal.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/rng.h"

namespace platoon {

namespace {

//! The row scaled by the power of two of its largest entry, and the scaled row's sum: exact
//! scaling, so y_j / sum and every product with it round as x_j / sum(x) did wherever that
//! neither overflows nor underflows, and the sum is at most row.size() where it would (1e308 x
//! 11, subnormal entries).
struct ScaledRow {
  std::vector<double> y;
  double total = 0;
};

ScaledRow scaled(const std::vector<double>& row) {
  double top = 0;
  for (double x : row) top = std::max(top, x);
  int e = 0;
  std::frexp(top, &e);
  ScaledRow r;
  for (double x : row) {
    r.y.push_back(std::ldexp(x, -e));
    r.total += r.y.back();
  }
  return r;
}

}  // namespace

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
    bool positive = false;
    for (double x : row) {
      if (!(x >= 0) || !std::isfinite(x))
        throw std::invalid_argument("proposal: weights must be finite and >= 0");
      positive = positive || x > 0;
    }
    if (!positive) throw std::invalid_argument("proposal: a row of weights sums to 0");
    const ScaledRow sr = scaled(row);
    std::vector<double> q;
    for (int j = 0; j < count_; ++j)  // in the order of operations it always had
      q.push_back(alpha * probs[static_cast<std::size_t>(j)] +
                  (1 - alpha) * sr.y[static_cast<std::size_t>(j)] / sr.total);
    add_row(probs, q);
  }
}

void Proposal::add_row(const std::vector<double>& probs, const std::vector<double>& q) {
  double running = 0, top = 0;
  for (int j = 0; j < count_; ++j) {
    const double pj = probs[static_cast<std::size_t>(j)], qj = q[static_cast<std::size_t>(j)];
    q_.push_back(qj);
    running += qj;
    cdf_.push_back(j == count_ - 1 ? 1.0 : running);
    // A point p never takes is never drawn by crude MC either: its ratio is 0.
    ratio_.push_back(qj > 0 ? pj / qj : 0.0);
    top = std::max(top, ratio_.back());
  }
  max_log2_weight_ += top > 0 ? std::log2(top) : 0.0;
}

Proposal Proposal::uniform(const Pmf& p, int followers) {
  Proposal u(static_cast<int>(p.values().size()), followers);
  const std::vector<double> q(p.values().size(), 1.0 / static_cast<double>(p.values().size()));
  for (int l = 1; l <= followers; ++l) u.add_row(p.probabilities(), q);
  return u;
}

std::vector<double> Proposal::tilt_row(const Pmf& p, double tilt_per_mps2) {
  const auto& values = p.values();
  const auto& probs = p.probabilities();
  const double mean = p.mean();
  std::vector<double> row;
  bool plain = true;
  double top = 0;
  for (std::size_t j = 0; j < values.size(); ++j) {
    row.push_back(probs[j] * std::exp(-tilt_per_mps2 * (values[j] - mean)));
    plain = plain && std::isfinite(row.back());
    top = std::max(top, row.back());
  }
  if (plain && top >= std::numeric_limits<double>::min()) return row;  // the formula as it was
  // Relative to the value the tilt favours most among those p takes (the smallest D for a
  // positive tilt, the largest for a negative one): every exponent is <= 0, and that value's
  // entry is p_j > 0, so the row is finite and not all zero.
  double ref = tilt_per_mps2 >= 0 ? std::numeric_limits<double>::infinity()
                                  : -std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < values.size(); ++j)
    if (probs[j] > 0)
      ref = tilt_per_mps2 >= 0 ? std::min(ref, values[j]) : std::max(ref, values[j]);
  for (std::size_t j = 0; j < values.size(); ++j)
    row[j] = probs[j] > 0 ? probs[j] * std::exp(-tilt_per_mps2 * (values[j] - ref)) : 0.0;
  return row;
}

double Proposal::tuned_max_log2_weight(const Pmf& p, double alpha, int followers) {
  const double floor = kTunedUniformShare / static_cast<double>(p.values().size());
  double top = 1;  // the first round's g is p itself: every ratio 1
  for (double pj : p.probabilities())
    if (pj > 0) top = std::max(top, pj / (alpha * pj + (1 - alpha) * floor));
  return followers * std::log2(top);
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
  if (spec.exact()) return uniform(p, followers);
  switch (spec.proposal) {
    case ProposalKind::tilt:
      return Proposal(p, {tilt_row(p, spec.tilt_per_mps2)}, spec.alpha, followers);
    case ProposalKind::table: {
      if (spec.shares.empty())
        return Proposal(p, table_rows(spec.table, count, followers), spec.alpha, followers);
      // A tuned mixture: shares.size() components of N rows each.
      const std::size_t part =
          static_cast<std::size_t>(count) * static_cast<std::size_t>(followers);
      if (spec.table.size() != part * spec.shares.size())
        throw std::invalid_argument("proposal mixture: " + std::to_string(spec.table.size()) +
                                    " weights for " + std::to_string(spec.shares.size()) +
                                    " components of " + std::to_string(part));
      std::vector<Proposal> parts;
      for (std::size_t k = 0; k < spec.shares.size(); ++k) {
        const std::vector<double> rows(
            spec.table.begin() + static_cast<std::ptrdiff_t>(k * part),
            spec.table.begin() + static_cast<std::ptrdiff_t>((k + 1) * part));
        parts.emplace_back(p, table_rows(rows, count, followers), spec.alpha, followers);
      }
      return mixture(parts, spec.shares);
    }
    case ProposalKind::cross_entropy:
      break;
  }
  throw std::logic_error("proposal: a cross_entropy proposal is tuned, not given");
}

std::vector<std::vector<double>> Proposal::component_rows(int k) const {
  std::vector<std::vector<double>> out;
  const std::size_t base = static_cast<std::size_t>(k) * followers_ * count_;
  for (int l = 0; l < followers_; ++l)
    out.emplace_back(q_.begin() + static_cast<std::ptrdiff_t>(base + l * count_),
                     q_.begin() + static_cast<std::ptrdiff_t>(base + (l + 1) * count_));
  return out;
}

std::vector<std::vector<double>> Proposal::rows() const {
  if (components_ == 1) return component_rows(0);
  std::vector<std::vector<double>> out(static_cast<std::size_t>(followers_),
                                       std::vector<double>(static_cast<std::size_t>(count_), 0.0));
  for (int k = 0; k < components_; ++k) {
    const auto rows_k = component_rows(k);
    for (int l = 0; l < followers_; ++l)
      for (int j = 0; j < count_; ++j)
        out[static_cast<std::size_t>(l)][static_cast<std::size_t>(j)] +=
            shares_[static_cast<std::size_t>(k)] *
            rows_k[static_cast<std::size_t>(l)][static_cast<std::size_t>(j)];
  }
  return out;
}

Proposal Proposal::mixture(const std::vector<Proposal>& parts, const std::vector<double>& shares) {
  if (parts.empty() || parts.size() != shares.size())
    throw std::invalid_argument("proposal mixture: one share per part, at least one part");
  if (parts.size() == 1) return parts.front();
  double total = 0;
  for (double x : shares) {
    if (!(x > 0) || !std::isfinite(x))
      throw std::invalid_argument("proposal mixture: shares must be positive and finite");
    total += x;
  }
  Proposal m(parts.front().count_, parts.front().followers_);
  m.components_ = static_cast<int>(parts.size());
  m.shares_.clear();
  m.share_cdf_.clear();
  m.max_log2_weight_ = std::numeric_limits<double>::infinity();
  double running = 0;
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const Proposal& q = parts[k];
    if (q.components_ != 1 || q.count_ != m.count_ || q.followers_ != m.followers_)
      throw std::invalid_argument("proposal mixture: parts of different shapes");
    m.q_.insert(m.q_.end(), q.q_.begin(), q.q_.end());
    m.cdf_.insert(m.cdf_.end(), q.cdf_.begin(), q.cdf_.end());
    m.ratio_.insert(m.ratio_.end(), q.ratio_.begin(), q.ratio_.end());
    const double share = shares[k] / total;
    m.shares_.push_back(share);
    running += share;
    m.share_cdf_.push_back(k + 1 == parts.size() ? 1.0 : running);
    // p / sum_k pi_k q_k <= p / (pi_k q_k) for every k: the best such bound.
    m.max_log2_weight_ = std::min(m.max_log2_weight_, q.max_log2_weight_ - std::log2(share));
  }
  return m;
}

double Proposal::platoon_weight(const int* j) const {
  if (components_ == 1) {
    double w = 1;
    for (int l = 1; l <= followers_; ++l) w *= ratio(l, j[l - 1]);
    return w;
  }
  // 1 / w = sum_k pi_k q_k(x) / p(x) = sum_k pi_k / w_k, in logs (w_k can be far from 1).
  std::vector<double> terms;
  double top = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < components_; ++k) {
    double log_w = 0;
    for (int l = 1; l <= followers_; ++l) {
      const double r = ratio(k, l, j[l - 1]);
      if (!(r > 0)) return 0.0;  // p(x) = 0: never drawn by crude sampling either
      log_w += std::log(r);
    }
    terms.push_back(std::log(shares_[static_cast<std::size_t>(k)]) - log_w);
    top = std::max(top, terms.back());
  }
  double sum = 0;
  for (double t : terms) sum += std::exp(t - top);
  return std::exp(-(top + std::log(sum)));
}

ProposalDraw Proposal::draw(std::uint64_t seed, std::uint64_t sample, int l) const {
  const auto uniform = [&](int m) {
    return uniform01(seed, sample, static_cast<std::uint32_t>(m), Stream::max_decel);
  };
  if (components_ == 1) {
    const int j = index(l, uniform(l));
    return {j, ratio(l, j)};
  }
  const int k = component(uniform01(seed, sample, 0, Stream::component));
  ProposalDraw d{index(k, l, uniform(l)), 1.0};
  if (l == 1) {  // the whole platoon's weight, on follower 1
    std::vector<int> j(static_cast<std::size_t>(followers_));
    for (int m = 1; m <= followers_; ++m)
      j[static_cast<std::size_t>(m - 1)] = index(k, m, uniform(m));
    d.weight = platoon_weight(j.data());
  }
  return d;
}

}  // namespace platoon
