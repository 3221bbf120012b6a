#pragma once
//! What a sample contributes to the paired comparisons (contrasts) of two experiments on the same
//! platoons: its number of collisions and its severity, exactly as the tally counted them.

#include <cstdint>

namespace platoon {

struct SampleRecord {
  std::int32_t collisions = 0;  //!< N(j): collisions in the sample
  //! severity(j) (the mean relative velocity at impact, 0 without a collision) in ExactSum's
  //! 2^-40 m/s units, so sums of records equal the tally's sums bit for bit. validate.h bounds
  //! speeds so that this fits in 64 bits.
  std::int64_t severity_units = 0;

  bool collided() const { return collisions > 0; }
  double severity_mps() const { return static_cast<double>(severity_units) * 0x1.0p-40; }
  bool operator==(const SampleRecord& o) const = default;
};

}  // namespace platoon
