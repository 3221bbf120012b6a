#pragma once
//! An exact, mergeable histogram of fixed-width bins (counts in integers, min and max exact), so
//! histograms merged in any order (threads, blocks, ranks, shards) are identical, like the tallies.
//! Bins are sparse (only those seen are stored): bin b holds [origin + b w, origin + (b + 1) w).

#include <cstdint>
#include <map>

namespace platoon {

class Histogram {
 public:
  //! Bins of width `width` (> 0) starting at `origin`.
  explicit Histogram(double width = 1, double origin = 0) : width_(width), origin_(origin) {}

  //! Adds one finite value (throws std::invalid_argument on NaN or infinity).
  void add(double x);
  //! Adds another histogram with the same bins (throws std::invalid_argument otherwise).
  void merge(const Histogram& o);

  std::int64_t count() const { return count_; }
  //! The exact smallest and largest values added (0 when empty).
  double min() const { return min_; }
  double max() const { return max_; }
  double width() const { return width_; }
  double origin() const { return origin_; }
  //! Bin index -> count, for the bins that hold something.
  const std::map<std::int64_t, std::int64_t>& bins() const { return bins_; }
  //! The bin a value falls in.
  std::int64_t bin_of(double x) const;

  //! The q-quantile (0 <= q <= 1) by linear interpolation inside the bin that holds it, clamped to
  //! [min, max]: exact to within one bin width. NaN when empty.
  double quantile(double q) const;

  //! Rebuilds a histogram from stored parts (for readers of result files); checks consistency.
  static Histogram from_parts(double width, double origin, std::map<std::int64_t, std::int64_t> bins,
                              double min, double max);

  bool operator==(const Histogram& o) const = default;

 private:
  double width_, origin_;
  std::map<std::int64_t, std::int64_t> bins_;
  std::int64_t count_ = 0;
  double min_ = 0, max_ = 0;
};

}  // namespace platoon
