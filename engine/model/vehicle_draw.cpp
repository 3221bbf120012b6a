#include "model/vehicle_draw.h"

#include <cassert>
#include <utility>

#include "core/rng.h"

namespace platoon {

FollowerDraw::FollowerDraw(const Scenario& s, const Pmf& pmf, std::uint64_t seed)
    : pmf_(pmf),
      seed_(seed),
      followers_(s.followers),
      lag_(s.vehicles.lag),
      tau_s_(s.tau_s),
      tau_min_s_(s.vehicles.tau_min_s),
      tau_span_s_(s.vehicles.tau_max_s - s.vehicles.tau_min_s),
      connectivity_(s.vehicles.connected),
      penetration_(s.vehicles.penetration),
      listed_(static_cast<std::size_t>(s.followers > 0 ? s.followers + 1 : 1), 0) {
  assert(lag_ != LagModel::uniform || tau_span_s_ >= 0);
  for (int l : s.vehicles.connected_list)
    if (l >= 1 && l <= followers_) listed_[static_cast<std::size_t>(l)] = 1;
}

FollowerDraw::FollowerDraw(const Scenario& s, const Pmf& pmf, std::uint64_t seed, Proposal proposal)
    : FollowerDraw(s, pmf, seed) {
  assert(proposal.followers() == followers_);
  proposal_ = std::move(proposal);
  importance_ = true;
  if (s.sampling.exact()) {
    enumeration_ = Enumeration(pmf_, followers_);
    enumerates_ = true;
  }
}

FollowerParams FollowerDraw::draw(std::uint64_t sample, int l) const {
  assert(l >= 1 && l <= followers_);
  const auto vehicle = static_cast<std::uint32_t>(l);
  FollowerParams p;
  if (enumerates_) {  // exact enumeration: the sample's l-th digit, no uniform drawn
    const int j = enumeration_.index(sample, l);
    p.max_decel_mps2 = pmf_.values()[static_cast<std::size_t>(j)];
    p.weight = enumeration_.factor(j);
  } else if (importance_) {  // the proposal draws (model/proposal.h: a mixture's weight too)
    const ProposalDraw d = proposal_.draw(seed_, sample, l);
    p.max_decel_mps2 = pmf_.values()[static_cast<std::size_t>(d.index)];
    p.weight = d.weight;
  } else {
    p.max_decel_mps2 = pmf_.sample(uniform01(seed_, sample, vehicle, Stream::max_decel));
  }
  p.tau_s = lag_ == LagModel::fixed
                ? tau_s_
                : tau_min_s_ + tau_span_s_ * uniform01(seed_, sample, vehicle, Stream::lag);
  switch (connectivity_) {
    case Connectivity::all:
      p.connected = true;
      break;
    case Connectivity::list:
      p.connected = listed_[static_cast<std::size_t>(l)] != 0;
      break;
    case Connectivity::penetration:
      p.connected = uniform01(seed_, sample, vehicle, Stream::connected) < penetration_;
      break;
  }
  return p;
}

std::vector<FollowerParams> FollowerDraw::draw_all(std::uint64_t sample) const {
  std::vector<FollowerParams> out;
  out.reserve(static_cast<std::size_t>(followers_ > 0 ? followers_ : 0));
  for (int l = 1; l <= followers_; ++l) out.push_back(draw(sample, l));
  return out;
}

}  // namespace platoon
