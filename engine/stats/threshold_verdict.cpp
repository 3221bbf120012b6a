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
  }
  return "undecided";
}

ThresholdVerdict threshold_verdict(const Interval& cs, double p0) {
  if (cs.hi < p0) return ThresholdVerdict::below;
  if (cs.lo > p0) return ThresholdVerdict::above;
  return ThresholdVerdict::undecided;
}

}  // namespace platoon
