#include "sweep/output/grid_search.h"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace platoon {

int search_max_probes(std::size_t grid_size) {
  int k = 0;
  while ((std::size_t{1} << k) < grid_size) ++k;  // ceil(log2(grid_size))
  return 1 + k;
}

ThresholdSpec probe_target(const ThresholdSpec& target, std::size_t grid_size) {
  ThresholdSpec t = target;
  t.confidence = 1 - (1 - target.confidence) / search_max_probes(grid_size);
  t.crude_fallback = true;  // an importance probe that sees no event is sampled again, crude
  return t;
}

namespace {

//! Whether probes a and b (a at the smaller grid value) contradict the monotone claim: their
//! sequences are disjoint in the direction the claim rules out.
bool contradict(const SearchProbe& a, const SearchProbe& b, SearchWant want, ThresholdSide side) {
  // "P falls along the grid" is expected when the claim P <= p0 holds from some value on, or
  // P >= p0 holds up to some value; otherwise P is expected to rise.
  const bool falls = (want == SearchWant::smallest) == (side == ThresholdSide::at_most);
  return falls ? a.point.cs.hi < b.point.cs.lo : a.point.cs.lo > b.point.cs.hi;
}

}  // namespace

GridBisection::GridBisection(std::vector<double> grid, SearchWant want, const ThresholdSpec& target)
    : grid_(std::move(grid)), want_(want), target_(target) {
  if (grid_.empty()) throw std::invalid_argument("a search needs at least one grid value");
  for (std::size_t i = 1; i < grid_.size(); ++i)
    if (!(grid_[i - 1] < grid_[i]))
      throw std::invalid_argument("a search grid must be strictly increasing");
  r_.max_probes = search_max_probes(grid_.size());
  probe_ = probe_target(target_, grid_.size());
  r_.probe_confidence = probe_.confidence;
  hi_ = next_ = static_cast<std::ptrdiff_t>(grid_.size() - 1);  // the favourable end first
}

std::size_t GridBisection::index_of(std::size_t rank) const {
  return want_ == SearchWant::smallest ? rank : grid_.size() - 1 - rank;
}

std::size_t GridBisection::next() const {
  if (done_) throw std::logic_error("GridBisection::next after the search is done");
  return index_of(static_cast<std::size_t>(next_));
}

void GridBisection::record(const ThresholdPoint& point) {
  SearchProbe p;
  p.index = next();
  p.value = grid_[p.index];
  p.point = point;
  p.met = point.met(probe_);
  p.crude = crude_pending_;
  r_.probes.push_back(p);
  if (point.no_event && !crude_pending_) {  // no claim: the same value again, crude
    crude_pending_ = true;
    return;
  }
  crude_pending_ = false;
  ++steps_;
  const std::ptrdiff_t g = static_cast<std::ptrdiff_t>(grid_.size());
  if (point.verdict == ThresholdVerdict::within_zone) {
    // P here is within the zone around p0: as far as the user cares, the boundary is here. With
    // P monotone, every value on the favourable side has P <= p0 + zone and every value on the
    // other side P >= p0 - zone: the search stops, its answer within the zone.
    r_.answer = r_.first_passing = p.index;
    r_.answer_in_zone = true;
    if (lo_ >= 0) r_.last_failing = index_of(static_cast<std::size_t>(lo_));
    done_ = true;
  } else if (steps_ == 1 && !p.passes()) {
    // Even the favourable end fails: no grid value is shown to meet the target; "none in the
    // grid" only if that probe showed the claim false.
    r_.last_failing = index_of(static_cast<std::size_t>(g - 1));
    r_.none_shown = point.refuted(probe_);
    done_ = true;
  } else if (steps_ > 1) {
    (p.passes() ? hi_ : lo_) = next_;
  }
  if (!done_ && hi_ - lo_ <= 1) {
    r_.answer = r_.first_passing = index_of(static_cast<std::size_t>(hi_));
    if (lo_ >= 0) r_.last_failing = index_of(static_cast<std::size_t>(lo_));
    done_ = true;
  }
  if (!done_) {
    next_ = lo_ + (hi_ - lo_) / 2;
    return;
  }
  for (std::size_t i = 0; i < r_.probes.size(); ++i)
    for (std::size_t j = 0; j < r_.probes.size(); ++j)
      if (r_.probes[i].index < r_.probes[j].index &&
          contradict(r_.probes[i], r_.probes[j], want_, target_.side))
        r_.contradictions.emplace_back(i, j);
}

SearchResult GridBisection::result() const {
  if (!done_) throw std::logic_error("GridBisection::result before the search is done");
  return r_;
}

SearchResult bisect_grid(
    const std::vector<double>& grid, SearchWant want, const ThresholdSpec& target,
    const std::function<ThresholdPoint(std::size_t, const ThresholdSpec&)>& probe) {
  GridBisection b(grid, want, target);
  while (!b.done()) b.record(probe(b.next(), b.probe()));
  return b.result();
}

}  // namespace platoon
