#pragma once
//! The scalar reference: one sample simulated exactly as Algorithm 1 reads, the oracle of the tests.

#include <cstdint>

#include "core/pmf.h"
#include "kernel/sample_outcome.h"
#include "model/scenario.h"

namespace platoon {

//! Simulates sample `sample` of a scenario at leader deceleration D0 (MODEL.md, step by step).
SampleOutcome reference_sample(const Scenario& s, const Pmf& pmf, double D0_mps2,
                               std::uint64_t seed, std::uint64_t sample);

}  // namespace platoon
