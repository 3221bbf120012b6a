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
//!
//! An indifference zone (ThresholdSpec::zone, issue 34): a probe whose sequence lies inside
//! [p0 - zone, p0 + zone] stops there, and so does the search: P there is within the zone, so
//! (P monotone) every value on the favourable side has P <= p0 + zone and every value on the
//! other side P >= p0 - zone. Its value is the answer, "within the zone"
//! (SearchResult::answer_in_zone), and the bracket's first passing value. A probe
//! under importance sampling that sees no event (ThresholdPoint::no_event) claims nothing: the
//! same value is probed again by crude sampling (next_crude), whose verdict counts (issue 36).
//! "None in the grid" is said only when a probe has shown the claim false (none_shown); when
//! the favourable end is undecided the search says it could not decide.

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
  bool crude = false;     //!< the crude fall-back of an importance probe that saw no event
  //! Whether the bisection counts it as passing: met, or within the zone.
  bool passes() const { return met || point.verdict == ThresholdVerdict::within_zone; }
};

struct SearchResult {
  std::optional<std::size_t> answer;         //!< grid index of the answer; none when no value met
  std::optional<std::size_t> last_failing;   //!< grid index next to the answer that failed
  std::optional<std::size_t> first_passing;  //!< = answer
  //! The answer is a zone verdict's value: P there lies within [p0 - zone, p0 + zone].
  bool answer_in_zone = false;
  //! No answer, and a probe showed the claim false at the grid's favourable end: "none in the
  //! grid". No answer without it: undecided (the end's probe was capped or claimed nothing).
  bool none_shown = false;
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
  //! Whether the next probe is the crude fall-back of the one before (the same value).
  bool next_crude() const { return crude_pending_; }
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
  bool crude_pending_ = false;
  int steps_ = 0;  //!< probes that moved the bisection (a no-event probe does not)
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
