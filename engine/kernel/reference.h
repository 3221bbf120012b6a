#pragma once
//! The scalar reference: one sample simulated exactly as Algorithm 1 reads, the oracle of the tests.

#include <cstdint>
#include <functional>
#include <vector>

#include "core/pmf.h"
#include "kernel/sample_outcome.h"
#include "model/scenario.h"

namespace platoon {

//! Sees the state after every step k = 1..K: positions, speeds, accelerations of vehicles 0..N.
using StepObserver = std::function<void(std::int64_t k, const std::vector<double>& x_m,
                                        const std::vector<double>& v_mps, const std::vector<double>& a_mps2)>;

//! Simulates one platoon whose followers' maximum decelerations are given: D_mps2[l - 1] = D_l.
SampleOutcome reference_platoon(const Scenario& s, double D0_mps2, const std::vector<double>& D_mps2,
                                const StepObserver& observer = {});

//! Simulates sample `sample` of a scenario at leader deceleration D0 (MODEL.md, step by step),
//! with D_l = max_decel(pmf, seed, sample, l).
SampleOutcome reference_sample(const Scenario& s, const Pmf& pmf, double D0_mps2,
                               std::uint64_t seed, std::uint64_t sample);

}  // namespace platoon
