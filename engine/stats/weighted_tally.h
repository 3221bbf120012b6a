#pragma once
//! Running sums of importance-weighted outcomes (docs/MODEL.md, "Rare events"): for every sample
//! its likelihood ratio w, and w times the event indicator, the collision count, the severity and
//! each link's indicator, with their squares, in WideSum (core/wide_sum.h), so that tallies merged
//! in any order (threads, blocks, ranks, shards) give the same bits even for weights of 1e-12.
//! Also kept for a crude run whose event is not "any collision" (then every w is 1).

#include <cstdint>
#include <vector>

#include "core/wide_sum.h"

namespace platoon {

struct WeightedTally {
  bool on = false;                     //!< false: not kept (crude sampling of any collision)
  int event_from = 1;                  //!< the event: a collision of follower event_from or behind
  std::int64_t event_samples = 0;      //!< samples in the event, unweighted
  WideSum weight, weight_sq;           //!< sum of w and w^2 over every sample
  WideSum event, event_sq;             //!< sum of w I and (w I)^2, I = 1 in the event
  WideSum collisions, collisions_sq;   //!< sum of w N(j) and (w N(j))^2
  WideSum severity, severity_sq;       //!< sum of w severity(j) and its square
  std::vector<WideSum> link, link_sq;  //!< [l - 1]: sum of w CS_l and (w CS_l)^2
  double max_event_weight = 0;         //!< the largest w of a sample in the event (max: exact)
  double max_weight = 0;               //!< the largest w of any sample
  //! The proposal the samples came from: q_lj, N rows of the pmf's count (empty under crude),
  //! and the cross-entropy pilot's platoons; the same in every part of one grid point.
  std::vector<double> proposal;
  std::int64_t pilot_samples = 0;
  //! The samples are an exact enumeration (model/enumeration.h): every combination once, so the
  //! weighted means are exact and their standard errors 0 (stats/metrics.h).
  bool exact = false;

  WeightedTally() = default;
  //! A tally that is kept, for a platoon of `followers` and the event of links event_from..N.
  static WeightedTally kept(int followers, int event_from);
  //! Adds one sample of weight w: whether it is in the event, its collisions and severity.
  void add_sample(double w, bool in_event, int sample_collisions, double sample_severity);
  //! Adds follower l's (1-based) collision in a sample of weight w.
  void add_link(int l, double w) {
    link[static_cast<std::size_t>(l - 1)].add(w);
    link_sq[static_cast<std::size_t>(l - 1)].add(w * w);
  }
  //! Adds another tally of the same grid point; one that is not kept changes nothing.
  void merge(const WeightedTally& o);
  bool operator==(const WeightedTally& o) const = default;
};

}  // namespace platoon
