#pragma once
//! Follower l's parameters in sample i (docs/MODEL.md, "The vehicles" and "Reproducible
//! randomness"): its maximum deceleration D_l, its actuator lag tau_l and whether it is connected.
//! One pure function of (seed, sample, vehicle); the scalar reference and the batch kernel both
//! call it.
//!
//!  - D_l   = pmf.sample(uniform01(seed, i, l, Stream::max_decel)): the paper's draw, unchanged;
//!  - tau_l = tau (lag fixed), or tau_min + (tau_max - tau_min) u with u = uniform01(seed, i, l,
//!            Stream::lag), so in [tau_min, tau_max) (lag uniform);
//!  - truck (model/dynamics/class_stage.h): l in trucks.positions, or u < trucks.share with
//!            u = uniform01(seed, i, l, Stream::vehicle_class); a truck draws D_l from the trucks'
//!            pmf with the same uniform, and has the trucks' lag (fixed) and dead time;
//!  - dead_steps: the follower's class's dead time in steps (model/dynamics/actuator_stage.h);
//!  - connected: every follower (all); l in connected_list (list; entries outside 1..N name no
//!            follower and are ignored, validation refuses them); u < penetration with
//!            u = uniform01(seed, i, l, Stream::connected) (penetration: 1 connects every
//!            follower, 0 none). The leader (vehicle 0) is always connected and draws nothing.
//! Under importance sampling (model/sampling.h) D_l = the support value whose interval of the
//! proposal's CDF holds the same uniform (model/proposal.h), and `weight` = p(D_l) / q_l(D_l); for
//! a mixture proposal, follower 1's weight is the whole platoon's p(x) / q(x) and the others' 1.
//! Under exact enumeration (model/enumeration.h) no uniform is drawn: D_l = the support value of
//! sample i's l-th mixed-radix digit j, and `weight` = p_j J (the uniform proposal's ratio).
//! A stream is drawn only when its model needs it; each has its own counter, so adding one never
//! shifts another.

#include <cstdint>
#include <vector>

#include "core/pmf.h"
#include "model/dynamics/stages.h"
#include "model/enumeration.h"
#include "model/proposal.h"
#include "model/scenario.h"

namespace platoon {

//! One follower's parameters in one sample.
struct FollowerParams {
  double max_decel_mps2 = 0;  //!< D_l
  double tau_s = 0;           //!< tau_l
  bool connected = true;      //!< sends and receives V2V messages
  double weight = 1;          //!< p(D_l) / q_l(D_l): 1 under crude sampling
  bool truck = false;         //!< of the second class (model/dynamics/class_stage.h)
  std::int64_t dead_steps = 0;  //!< the brake dead time theta_l / h
};

//! The draw of every follower's parameters for one scenario and seed; building it does the
//! per-scenario work (a copy of the pmf, the list as a table), draw() the per-(sample, vehicle)
//! work.
class FollowerDraw {
 public:
  FollowerDraw(const Scenario& s, const Pmf& pmf, std::uint64_t seed);
  //! The same under importance sampling from `proposal` (its followers must be s.followers);
  //! with trucks, `truck_proposal` is the trucks' (the same g over their own pmf). When
  //! s.sampling is exact, the enumeration instead (the proposal is then the uniform one).
  FollowerDraw(const Scenario& s, const Pmf& pmf, std::uint64_t seed, Proposal proposal,
               Proposal truck_proposal = {});
  //! Follower l (1..N) of sample `sample`: a pure function of (seed, sample, l).
  FollowerParams draw(std::uint64_t sample, int l) const;
  //! Followers 1..N of one sample, [l - 1] = follower l.
  std::vector<FollowerParams> draw_all(std::uint64_t sample) const;
  //! The pmf a follower of the class draws its D_l from (the cars' without trucks).
  const Pmf& pmf(bool truck) const { return truck ? truck_pmf_ : pmf_; }

 private:
  Pmf pmf_;
  Proposal proposal_;
  bool importance_ = false;
  bool enumerates_ = false;  //!< exact enumeration: D_l from the sample's digits, not a uniform
  Enumeration enumeration_;
  std::uint64_t seed_;
  int followers_;
  LagModel lag_;
  double tau_s_, tau_min_s_, tau_span_s_;
  Connectivity connectivity_;
  double penetration_;
  std::vector<char> listed_;  //!< [l] = 1 when follower l is in connected_list
  ClassStage::Params classes_;
  Pmf truck_pmf_;  //!< the trucks' (the cars' without trucks)
  Proposal truck_proposal_;
  Enumeration truck_enumeration_;  //!< over the trucks' pmf (exact enumeration)
  std::vector<char> trucks_listed_;  //!< [l] = 1 when follower l is in trucks.positions
  double truck_tau_s_ = 0;
  std::int64_t dead_steps_ = 0, truck_dead_steps_ = 0;
};

}  // namespace platoon
