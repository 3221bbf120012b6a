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
      listed_(static_cast<std::size_t>(s.followers > 0 ? s.followers + 1 : 1), 0),
      classes_(ClassStage::make(s)),
      truck_pmf_(s.trucks.present() ? Pmf(s.trucks.decel) : pmf),
      trucks_listed_(listed_.size(), 0),
      truck_tau_s_(s.trucks.tau_s) {
  assert(lag_ != LagModel::uniform || tau_span_s_ >= 0);
  for (int l : s.vehicles.connected_list)
    if (l >= 1 && l <= followers_) listed_[static_cast<std::size_t>(l)] = 1;
  for (int l : s.trucks.positions)
    if (l >= 1 && l <= followers_) trucks_listed_[static_cast<std::size_t>(l)] = 1;
  const ActuatorStage::Params a = ActuatorStage::make(s);
  dead_steps_ = a.dead_steps;
  truck_dead_steps_ = a.truck_dead_steps;
}

FollowerDraw::FollowerDraw(const Scenario& s, const Pmf& pmf, std::uint64_t seed, Proposal proposal,
                           Proposal truck_proposal)
    : FollowerDraw(s, pmf, seed) {
  assert(proposal.followers() == followers_);
  proposal_ = std::move(proposal);
  truck_proposal_ = classes_.mixed() ? std::move(truck_proposal) : proposal_;
  assert(truck_proposal_.followers() == followers_);
  importance_ = true;
  if (s.sampling.exact()) {
    enumeration_ = Enumeration(pmf_, followers_);
    truck_enumeration_ = classes_.mixed() ? Enumeration(truck_pmf_, followers_) : enumeration_;
    enumerates_ = true;
  }
}

FollowerParams FollowerDraw::draw(std::uint64_t sample, int l) const {
  assert(l >= 1 && l <= followers_);
  const auto vehicle = static_cast<std::uint32_t>(l);
  FollowerParams p;
  p.truck = ClassStage::is_truck(classes_, trucks_listed_, seed_, sample, l);
  const Pmf& pmf = p.truck ? truck_pmf_ : pmf_;
  if (enumerates_) {  // exact enumeration: the sample's l-th digit, no uniform drawn
    const Enumeration& e = p.truck ? truck_enumeration_ : enumeration_;
    const int j = e.index(sample, l);
    p.max_decel_mps2 = pmf.values()[static_cast<std::size_t>(j)];
    p.weight = e.factor(j);
  } else if (importance_) {  // the proposal draws (model/proposal.h: a mixture's weight too)
    const ProposalDraw d = (p.truck ? truck_proposal_ : proposal_).draw(seed_, sample, l);
    p.max_decel_mps2 = pmf.values()[static_cast<std::size_t>(d.index)];
    p.weight = d.weight;
  } else {
    p.max_decel_mps2 = pmf.sample(uniform01(seed_, sample, vehicle, Stream::max_decel));
  }
  p.dead_steps = p.truck ? truck_dead_steps_ : dead_steps_;
  if (p.truck)
    p.tau_s = truck_tau_s_;
  else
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
