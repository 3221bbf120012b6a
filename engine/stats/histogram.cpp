#include "stats/histogram.h"

#include <cmath>
#include <stdexcept>

namespace platoon {

std::int64_t Histogram::bin_of(double x) const {
  return static_cast<std::int64_t>(std::floor((x - origin_) / width_));
}

void Histogram::add(double x) {
  if (!std::isfinite(x)) throw std::invalid_argument("Histogram: value not finite");
  ++bins_[bin_of(x)];
  if (count_ == 0 || x < min_) min_ = x;
  if (count_ == 0 || x > max_) max_ = x;
  ++count_;
}

void Histogram::merge(const Histogram& o) {
  if (o.width_ != width_ || o.origin_ != origin_)
    throw std::invalid_argument("Histogram::merge: histograms with other bins");
  if (o.count_ == 0) return;
  for (const auto& [b, c] : o.bins_) bins_[b] += c;
  if (count_ == 0 || o.min_ < min_) min_ = o.min_;
  if (count_ == 0 || o.max_ > max_) max_ = o.max_;
  count_ += o.count_;
}

double Histogram::quantile(double q) const {
  if (count_ == 0) return std::nan("");
  if (q <= 0) return min_;
  if (q >= 1) return max_;
  const double target = q * static_cast<double>(count_);
  std::int64_t below = 0;
  for (const auto& [b, c] : bins_) {
    if (static_cast<double>(below + c) >= target) {
      const double lo = origin_ + static_cast<double>(b) * width_;
      const double x = lo + width_ * (target - static_cast<double>(below)) / static_cast<double>(c);
      return x < min_ ? min_ : (x > max_ ? max_ : x);
    }
    below += c;
  }
  return max_;
}

Histogram Histogram::from_parts(double width, double origin, std::map<std::int64_t, std::int64_t> bins,
                                double min, double max) {
  if (!(width > 0) || !std::isfinite(width) || !std::isfinite(origin))
    throw std::invalid_argument("Histogram: bad bin width or origin");
  Histogram h(width, origin);
  for (const auto& [b, c] : bins) {
    if (c < 0) throw std::invalid_argument("Histogram: negative count");
    h.count_ += c;
  }
  for (auto it = bins.begin(); it != bins.end();)
    it = it->second == 0 ? bins.erase(it) : std::next(it);
  h.bins_ = std::move(bins);
  if (h.count_ > 0) {
    if (!std::isfinite(min) || !std::isfinite(max) || min > max ||
        h.bin_of(min) != h.bins_.begin()->first || h.bin_of(max) != h.bins_.rbegin()->first)
      throw std::invalid_argument("Histogram: min and max disagree with the bins");
    h.min_ = min;
    h.max_ = max;
  }
  return h;
}

}  // namespace platoon
