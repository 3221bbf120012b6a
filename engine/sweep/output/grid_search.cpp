#include "sweep/output/grid_search.h"

#include <cmath>
#include <stdexcept>

namespace platoon {

const char* search_want_name(SearchWant w) {
  return w == SearchWant::smallest ? "smallest" : "largest";
}

int search_max_probes(std::size_t grid_size) {
  int k = 0;
  while ((std::size_t{1} << k) < grid_size) ++k;  // ceil(log2(grid_size))
  return 1 + k;
}

ThresholdSpec probe_target(const ThresholdSpec& target, std::size_t grid_size) {
  ThresholdSpec t = target;
  t.confidence = 1 - (1 - target.confidence) / search_max_probes(grid_size);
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

SearchResult bisect_grid(
    const std::vector<double>& grid, SearchWant want, const ThresholdSpec& target,
    const std::function<ThresholdPoint(std::size_t, const ThresholdSpec&)>& probe) {
  if (grid.empty()) throw std::invalid_argument("a search needs at least one grid value");
  for (std::size_t i = 1; i < grid.size(); ++i)
    if (!(grid[i - 1] < grid[i]))
      throw std::invalid_argument("a search grid must be strictly increasing");
  SearchResult r;
  const std::size_t g = grid.size();
  r.max_probes = search_max_probes(g);
  const ThresholdSpec t = probe_target(target, g);
  r.probe_confidence = t.confidence;
  // Work in "rank" k = 0 .. g - 1 from the unfavourable end: the claim holds for k >= answer.
  const auto index_of = [&](std::size_t k) { return want == SearchWant::smallest ? k : g - 1 - k; };
  const auto run = [&](std::size_t k) {
    SearchProbe p;
    p.index = index_of(k);
    p.value = grid[p.index];
    p.point = probe(p.index, t);
    p.met = p.point.met(t);
    r.probes.push_back(p);
    return p.met;
  };
  // The favourable end first: if even it fails, no grid value is shown to meet the target.
  if (!run(g - 1)) {
    r.last_failing = index_of(g - 1);
  } else {
    std::ptrdiff_t lo = -1, hi = static_cast<std::ptrdiff_t>(g - 1);  // lo fails, hi passes
    while (hi - lo > 1) {
      const std::ptrdiff_t mid = lo + (hi - lo) / 2;
      (run(static_cast<std::size_t>(mid)) ? hi : lo) = mid;
    }
    r.answer = r.first_passing = index_of(static_cast<std::size_t>(hi));
    if (lo >= 0) r.last_failing = index_of(static_cast<std::size_t>(lo));
  }
  for (std::size_t i = 0; i < r.probes.size(); ++i)
    for (std::size_t j = 0; j < r.probes.size(); ++j)
      if (r.probes[i].index < r.probes[j].index &&
          contradict(r.probes[i], r.probes[j], want, target.side))
        r.contradictions.emplace_back(i, j);
  return r;
}

}  // namespace platoon
