#include "stats/holm.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numeric>

namespace platoon {

std::vector<double> holm_adjusted_log_p(const std::vector<double>& log_p) {
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < log_p.size(); ++i)
    if (!std::isnan(log_p[i])) order.push_back(i);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t x, std::size_t y) { return log_p[x] < log_p[y]; });
  std::vector<double> out = log_p;
  const std::size_t m = order.size();
  double running = -HUGE_VAL;  // the max over j <= i keeps the adjusted values monotone
  for (std::size_t j = 0; j < m; ++j) {
    const double scaled = std::log(static_cast<double>(m - j)) + log_p[order[j]];
    running = std::max(running, scaled);
    out[order[j]] = std::min(0.0, running);
  }
  return out;
}

}  // namespace platoon
