#include "stats/threshold_verdict.h"

namespace platoon {

const char* threshold_verdict_name(ThresholdVerdict v) {
  switch (v) {
    case ThresholdVerdict::below:
      return "below";
    case ThresholdVerdict::above:
      return "above";
    case ThresholdVerdict::undecided:
      return "undecided";
    case ThresholdVerdict::within_zone:
      return "within_zone";
  }
  return "undecided";
}

ThresholdVerdict threshold_verdict(const Interval& cs, double p0, double zone) {
  if (cs.hi < p0) return ThresholdVerdict::below;
  if (cs.lo > p0) return ThresholdVerdict::above;
  if (zone > 0 && cs.lo >= p0 - zone && cs.hi <= p0 + zone) return ThresholdVerdict::within_zone;
  return ThresholdVerdict::undecided;
}

}  // namespace platoon
