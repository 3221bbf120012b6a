#include "stats/equivalence.h"

#include <stdexcept>

#include "stats/paired_mean.h"
#include "stats/paired_proportions.h"

namespace platoon {

namespace {

void check_alpha(double alpha) {
  if (!(alpha > 0 && alpha < 0.5)) throw std::invalid_argument("alpha must be in (0, 1/2)");
}

}  // namespace

const char* equivalence_name(Equivalence verdict) {
  switch (verdict) {
    case Equivalence::equivalent:
      return "equivalent";
    case Equivalence::a_lower:
      return "a_lower";
    case Equivalence::a_higher:
      return "a_higher";
    case Equivalence::inconclusive:
      return "inconclusive";
  }
  return "unknown";
}

EquivalenceResult equivalence_verdict(const Interval& tost, const Interval& two_sided,
                                      double margin) {
  if (!(margin > 0)) throw std::invalid_argument("the equivalence margin must be > 0");
  EquivalenceResult r;
  r.tost = tost;
  r.two_sided = two_sided;
  if (-margin < tost.lo && tost.hi < margin)
    r.verdict = Equivalence::equivalent;
  else if (two_sided.hi < 0)
    r.verdict = Equivalence::a_lower;
  else if (two_sided.lo > 0)
    r.verdict = Equivalence::a_higher;
  else
    r.verdict = Equivalence::inconclusive;
  return r;
}

EquivalenceResult paired_proportions_equivalence(std::int64_t n11, std::int64_t n10,
                                                 std::int64_t n01, std::int64_t n00, double margin,
                                                 double alpha) {
  check_alpha(alpha);
  return equivalence_verdict(newcombe_paired_difference(n11, n10, n01, n00, 1 - 2 * alpha),
                             newcombe_paired_difference(n11, n10, n01, n00, 1 - alpha), margin);
}

EquivalenceResult paired_means_equivalence(std::int64_t n, long double sum_d, long double sum_d_sq,
                                           double margin, double alpha) {
  check_alpha(alpha);
  const Estimate tost = paired_mean_difference(n, sum_d, sum_d_sq, 1 - 2 * alpha);
  const Estimate two_sided = paired_mean_difference(n, sum_d, sum_d_sq, 1 - alpha);
  return equivalence_verdict({tost.lo, tost.hi}, {two_sided.lo, two_sided.hi}, margin);
}

}  // namespace platoon
