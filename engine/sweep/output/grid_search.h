#pragma once
//! A design search (issue 20): the smallest (or largest) value on a grid of one field at which a
//! threshold target (threshold_target.h) is met, by bisection. Every probe is a threshold test on
//! the same samples (common random numbers: the same seed gives the same platoons at every grid
//! value), so neighbouring probes differ by the field alone.
//!
//! Error control: at most K = 1 + ceil(log2(grid size)) probes (the grid's favourable end first,
//! then the bisection), each run at confidence 1 - alpha / K (alpha = 1 - the target's
//! confidence). By the union bound, with probability at least 1 - alpha no probe's verdict is
//! wrong; then, if the claim is monotone in the field, the answer meets the target. The answer is
//! the first value *shown* to meet it: an undecided probe counts as failing, so the true boundary
//! may lie below the answer (the bracket says where: the last value failing, the first passing).
//!
//! Monotonicity is assumed (a larger spacing is no less safe, for example) and checked: two
//! probes whose sequences say the opposite (for the smallest value meeting P <= p0: a smaller
//! value with its sequence wholly below that of a larger value) are reported as contradictions.

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sweep/run/threshold_target.h"
#include "sweep/spec/search_spec.h"
#include "sweep/spec/threshold_spec.h"

namespace platoon {

//! One threshold test of the search.
struct SearchProbe {
  std::size_t index = 0;  //!< into the grid
  double value = 0;       //!< the grid value
  ThresholdPoint point;   //!< verdict, sequence and n
  bool met = false;       //!< point.met(target at the probe confidence)
};

struct SearchResult {
  std::optional<std::size_t> answer;         //!< grid index of the answer; none when no value met
  std::optional<std::size_t> last_failing;   //!< grid index next to the answer that failed
  std::optional<std::size_t> first_passing;  //!< = answer
  std::vector<SearchProbe> probes;           //!< in the order they ran
  int max_probes = 0;                        //!< K
  double probe_confidence = 0;               //!< 1 - alpha / K
  //! Pairs (i, j) of indices into `probes` whose sequences contradict monotonicity.
  std::vector<std::pair<std::size_t, std::size_t>> contradictions;
};

//! K = 1 + ceil(log2(grid_size)) for a grid of at least one value.
int search_max_probes(std::size_t grid_size);

//! The threshold target each probe runs: `target` at confidence 1 - (1 - confidence) / K.
ThresholdSpec probe_target(const ThresholdSpec& target, std::size_t grid_size);

//! The bisection one probe at a time, for callers that run many searches side by side (a sweep's
//! `search`, search_sweep.h, runs every combination's next probe in one round): next() names the
//! grid index to probe, record() takes its point, until done(); then result() is what
//! bisect_grid returns. The order of probes depends only on the verdicts recorded.
class GridBisection {
 public:
  //! Throws std::invalid_argument for an empty or unsorted grid.
  GridBisection(std::vector<double> grid, SearchWant want, const ThresholdSpec& target);
  //! Whether the answer is known (no probe left).
  bool done() const { return done_; }
  //! The grid index of the next probe; only while !done().
  std::size_t next() const;
  //! The threshold test every probe runs (probe_target).
  const ThresholdSpec& probe() const { return probe_; }
  //! Records the point of the probe next() named.
  void record(const ThresholdPoint& point);
  //! The answer, bracket, probes and contradictions; only once done().
  SearchResult result() const;

 private:
  std::size_t index_of(std::size_t rank) const;
  std::vector<double> grid_;
  SearchWant want_;
  ThresholdSpec target_, probe_;
  SearchResult r_;
  bool done_ = false;
  // Ranks from the unfavourable end: the claim holds for rank >= answer. lo_ fails, hi_ passes.
  std::ptrdiff_t lo_ = -1, hi_ = 0, next_ = 0;
};

//! Bisection over `grid` (sorted increasing, at least one value): `probe(index, t)` runs the
//! threshold test t at grid[index] and returns its point. For `smallest`, the claim is assumed
//! to hold from some value on; for `largest`, up to some value. Throws std::invalid_argument for
//! an empty or unsorted grid.
SearchResult bisect_grid(
    const std::vector<double>& grid, SearchWant want, const ThresholdSpec& target,
    const std::function<ThresholdPoint(std::size_t, const ThresholdSpec&)>& probe);

}  // namespace platoon
