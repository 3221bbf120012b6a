#pragma once
//! Identity of this build, recorded in every result.

namespace platoon {

//! The tool's version (CMake project version).
const char* tool_version();
//! The git commit the binary was built from, with "-dirty" when the tree had changes; "unknown"
//! outside git.
const char* git_commit();
//! The compiler that built the engine, e.g. "GNU 12.2.0".
const char* compiler_id();
//! Version of the result documents' layout; bumped whenever a field changes meaning.
inline constexpr int kSchemaVersion = 2;
//! Version of the model's numerics: bumped whenever the same scenario would give other numbers.
inline constexpr int kModelVersion = 2;
//! Version of the radar noise's draws (model/radar_noise.h): part of the identity of the jobs with
//! noise only (sweep/plan/job_id.cpp), so that changing the draws moves their job ids and no other's.
//! 1: one Philox draw per follower, 53-bit uniforms, Box-Muller in double; 2: one draw per two
//! followers, 32-bit uniforms, Box-Muller in float.
inline constexpr int kNoiseModelVersion = 2;

}  // namespace platoon
