#pragma once
//! The scalar reference: one sample simulated exactly as Algorithm 1 reads, the oracle of the
//! tests. Each step the channel (model/information_channel.h) fills what every follower knows, then
//! the law (model/control_law.h) reads only that and the follower's own state.

#include <cstdint>
#include <functional>
#include <vector>

#include "core/pmf.h"
#include "kernel/sample_outcome.h"
#include "model/information_channel.h"
#include "model/measured_state.h"
#include "model/scenario.h"
#include "model/vehicle_draw.h"

namespace platoon {

//! Sees the state after every step k = 1..K: positions, speeds, accelerations of vehicles 0..N.
using StepObserver = std::function<void(std::int64_t k, const std::vector<double>& x_m,
                                        const std::vector<double>& v_mps, const std::vector<double>& a_mps2)>;
//! Sees every term the law reads at step k = 0..K-1, before that step's update.
using MeasurementObserver =
    std::function<void(std::int64_t k, int follower, int q, const MeasuredTerm& t)>;

//! Optional views into and overrides of one reference run (for hand-built tests).
struct ReferenceHooks {
  StepObserver observer;
  MeasurementObserver measured;
  LossOverride lost;  //!< replaces the loss process: lost(receiver, q, message)
};

//! Simulates one platoon with the given followers ([l - 1] = follower l); seed and sample key the
//! loss and noise draws.
SampleOutcome reference_run(const Scenario& s, double D0_mps2,
                            const std::vector<FollowerParams>& followers, std::uint64_t seed,
                            std::uint64_t sample, const ReferenceHooks& hooks = {});

//! Simulates one platoon whose followers' maximum decelerations are given: D_mps2[l - 1] = D_l;
//! every follower has the lag tau and the cars' dead time and is connected (but for a
//! Connectivity::list scenario, whose list is used, and trucks by position, which have the
//! trucks' lag and dead time); loss and noise, if any, are those of seed 0, sample 0.
SampleOutcome reference_platoon(const Scenario& s, double D0_mps2, const std::vector<double>& D_mps2,
                                const StepObserver& observer = {});

//! Simulates sample `sample` of a scenario at leader deceleration D0 (docs/MODEL.md, step by step),
//! with every follower's parameters from model/vehicle_draw.h.
SampleOutcome reference_sample(const Scenario& s, const Pmf& pmf, double D0_mps2,
                               std::uint64_t seed, std::uint64_t sample,
                               const ReferenceHooks& hooks = {});

}  // namespace platoon
