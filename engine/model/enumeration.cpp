#include "model/enumeration.h"

#include <stdexcept>

namespace platoon {

std::int64_t enumeration_count(int support, int followers) {
  std::int64_t c = 1;
  for (int l = 0; l < followers; ++l) {
    if (support > 1 && c > kMaxEnumeratedPlatoons / support) return kMaxEnumeratedPlatoons + 1;
    c *= support;
  }
  return c;
}

Enumeration::Enumeration(const Pmf& pmf, int followers)
    : support_(pmf.values().size()),
      count_(enumeration_count(static_cast<int>(pmf.values().size()), followers)),
      probability_(pmf.probabilities()) {
  if (count_ > kMaxEnumeratedPlatoons)
    throw std::invalid_argument("enumeration: more than " + std::to_string(kMaxEnumeratedPlatoons) +
                                " combinations");
  std::uint64_t place = 1;
  for (int l = 0; l < followers; ++l) {
    place_.push_back(place);
    if (support_ > 1) place *= support_;  // <= count_: no overflow
  }
  for (double p : probability_) factor_.push_back(p * static_cast<double>(support_));
}

double Enumeration::probability(std::uint64_t sample) const {
  double w = 1;
  for (std::size_t l = 1; l <= place_.size(); ++l)
    w *= probability_[static_cast<std::size_t>(index(sample, static_cast<int>(l)))];
  return w;
}

void resolve_enumeration(Experiment& e) {
  if (!e.scenario.sampling.exact() || e.scenario.followers < 1) return;
  const std::int64_t count = enumeration_count(
      static_cast<int>(Pmf(e.scenario.decel).values().size()), e.scenario.followers);
  if (count <= kMaxEnumeratedPlatoons) e.samples = count;
}

}  // namespace platoon
