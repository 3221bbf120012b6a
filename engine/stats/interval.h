#pragma once
//! A closed interval [lo, hi] of real values: what every interval estimate in stats/ returns.

namespace platoon {

//! A closed interval [lo, hi]; lo <= hi for every interval the stats layer returns.
struct Interval {
  double lo = 0, hi = 0;
  //! Half the width, (hi - lo) / 2, in the unit of the bounds.
  double halfwidth() const { return 0.5 * (hi - lo); }
  //! Whether lo <= x <= hi (the bounds belong to the interval).
  bool contains(double x) const { return lo <= x && x <= hi; }
};

}  // namespace platoon
