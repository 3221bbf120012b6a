#pragma once
//! Everything the kernel's step body reads, derived once per batch from the Scenario: the one
//! translation of it. The stages' own constants (model/channel/stages.h, model/dynamics/stages.h)
//! are read as they are; what is here besides is the kernel's layout of them: which feed the law
//! reads (the ideal regrouped law or the measured terms, and where their messages come from), the
//! rings' sizes and the law's per-term constants.

#include <atomic>
#include <cstdint>
#include <vector>

#include "model/channel/stages.h"
#include "model/dynamics/stages.h"
#include "model/scenario.h"
#include "model/vehicle_dynamics.h"

namespace platoon {

class HorizonBound;

//! Where the law's quantities come from, fixed per batch.
enum class Feed {
  ideal,    //!< the true state of every predecessor, one lag for every follower: the law regrouped
            //!< (the paper's platoon, with or without the dynamics stages)
  direct,   //!< the true state, term by term as the reference: followers with lags of their own
  delayed,  //!< beacons and/or latency, nothing lost: every link holds the same message, one ring
            //!< per sender
  lossy     //!< messages may be lost: each link holds its own newest message
};

//! The per-batch constants of the step body.
struct KernelConfig {
  int followers = 0;
  int r = 0;  //!< 0 without coordination
  Coordination coordination = Coordination::cacc;
  ModelOptions options;
  std::int64_t steps = 0;
  StepConstants step;  //!< the scenario's tau: the leader's lag, and every follower's on Feed::ideal
  double ka = 0, kv = 0, kp = 0;
  std::vector<double> spacing_m;  //!< [q] = d q, q = 0..r
  std::vector<double> headway_s;  //!< [q] = q hw
  double D0_mps2 = 0;
  double tau_s = 0;
  double v0_mps = 0, gap0_m = 0;  //!< the initial speed and spacing d + hw v0

  ChannelStages channel;    //!< what a follower knows
  DynamicsStages dynamics;  //!< how vehicles brake
  Feed feed = Feed::ideal;
  std::int64_t ring_slots = 0;       //!< messages kept per sender: ceil(L / B) + 1, 0 without a ring
  std::uint32_t key0 = 0, key1 = 0;  //!< the seed as Philox key words

  const std::atomic<bool>* cancel = nullptr;  //!< seen every kCancelCheckSteps steps
  //! When set, a sample stops as soon as the bound proves its remaining steps change nothing.
  const HorizonBound* horizon = nullptr;
  //! How often (in steps) lanes are offered to it: every 2 s of the paper's h, 6% of the work of
  //! an r = 1 batch (every 1 s: 10%, and certificates only ~0.5 s sooner).
  std::int64_t horizon_check_steps = 200;
  //! The cross-entropy score (kernel/cross_entropy.h): the largest x_l - x_{l-1} over the steps
  //! and the links l >= score_from; 0: not kept.
  int score_from = 0;

  //! The law reads measured terms (Feed::direct and beyond): BatchKernel::informed().
  bool informed() const { return feed != Feed::ideal; }
  bool noise() const { return channel.radar.noisy(); }       //!< radar noise on
  bool sampled() const { return channel.radar.sampled(); }   //!< radar held between steps
  bool mixed() const { return channel.connectivity.mixed; }  //!< some follower unconnected
  std::int64_t beacon_steps() const { return channel.exchange.beacon_steps; }
  std::int64_t latency_steps() const { return channel.latency.latency_steps; }
  const LossParams& loss() const { return channel.loss.process; }
  //! A follower stage that keeps state is on (DynamicsStages::follower_stages_identity: the dead
  //! time's commands, an override's latch): the step body keeps them (Plan::brakes).
  bool brakes() const { return !dynamics.follower_stages_identity(); }
  //! Followers have lags of their own (drawn, or the trucks'): per-lane lag constants.
  bool lane_lags() const;

  static KernelConfig make(const Scenario& s, double D0_mps2, std::uint64_t seed);
};

//! How often (in steps) the step loop looks at the cancel flag: ~0.1 ms of work for a 10-car row.
inline constexpr std::int64_t kCancelCheckSteps = 1024;

}  // namespace platoon
