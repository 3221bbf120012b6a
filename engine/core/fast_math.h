#pragma once
//! Branch-free natural logarithm and sine/cosine in single precision, for the Gaussian draws of
//! the kernel's lanes (model/radar_noise.h). <cmath>'s functions are library calls that neither
//! vectorise nor promise the same bits everywhere; these are inline polynomials on IEEE float
//! operations, so under -ffp-contract=off every ISA and the scalar reference get the same bits.
//! Accuracy (tests/core/fast_math_test.cpp): a few units in the last place over their domains.

#include <cstdint>
#include <cstring>

#include "core/inline.h"

namespace platoon {

//! The bits of a float and back (std::bit_cast, spelled so that it inlines into SIMD loops).
PLATOON_INLINE std::uint32_t float_bits(float x) {
  std::uint32_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}
PLATOON_INLINE float float_of_bits(std::uint32_t b) {
  float x;
  std::memcpy(&x, &b, sizeof x);
  return x;
}

//! ln x in single precision for a positive normal finite float x (no zero, subnormal, infinity or
//! NaN: not checked). x = 2^e m with m in [sqrt(1/2), sqrt(2)), found from the bits; ln m =
//! 2 atanh(s) with s = (m - 1) / (m + 1), |s| <= 0.1716, by its Taylor series to s^11 (the next
//! term is < 3e-10 relative); ln x = e ln2_hi + (e ln2_lo + ln m), ln2_hi having 16 bits so that
//! e ln2_hi is exact.
PLATOON_INLINE float fast_logf(float x) {
  constexpr std::uint32_t kSqrtHalfBits = 0x3f3504f3u;  // sqrt(1/2), rounded
  constexpr std::uint32_t kOneBits = 0x3f800000u;
  // With x = 2^E M, M in [1, 2): adding bits(1) - bits(sqrt(1/2)) carries into the exponent
  // field exactly when M >= sqrt(2), so the field then holds e + 127 with m = x 2^-e in
  // [sqrt(1/2), sqrt(2)); m's bits are the low 23 bits put back over sqrt(1/2)'s.
  const std::uint32_t shifted = float_bits(x) + (kOneBits - kSqrtHalfBits);
  const float e = static_cast<float>(static_cast<std::int32_t>(shifted >> 23) - 127);
  const float m = float_of_bits((shifted & 0x007fffffu) + kSqrtHalfBits);
  const float f = m - 1.0f;
  const float s = f / (2.0f + f);
  const float z = s * s;
  // Horner in z, innermost first, written out step by step (a loop over the coefficients is not
  // always unrolled, and then not vectorised).
  float p = 1.0f / 9 + z * (1.0f / 11);
  p = 1.0f / 7 + z * p;
  p = 1.0f / 5 + z * p;
  p = 1.0f / 3 + z * p;
  const float two_s = 2.0f * s;
  const float ln_m = two_s + two_s * (z * p);       // 2 atanh(s) = 2s + 2s (z/3 + z^2/5 + ...)
  constexpr float kLn2Hi = 0.693145751953125f;      // 0x3f317200: 16 significant bits
  constexpr float kLn2Lo = 1.428606765330187e-06f;  // ln 2 - kLn2Hi, rounded
  return e * kLn2Hi + (e * kLn2Lo + ln_m);
}

//! sin and cos in single precision of the angle 2 pi w 2^-32, w a 32-bit word (a fraction of a
//! turn). The reduction is exact integer arithmetic: n = the nearest quarter turn (mod 4) from
//! w's top bits, the rest t = w << 2 as a signed word (t 2^-32 quarter turns, |t| <= 2^31), so
//! y = t (pi/2) 2^-32 with |y| <= pi/4 and one rounding; sin y and cos y by their Taylor
//! polynomials to y^9 and y^10 (next terms < 2e-9); n picks and negates them with bit selects.
PLATOON_INLINE void fast_sincos_turn(std::uint32_t w, float& sin_x, float& cos_x) {
  const std::uint32_t quadrant = (w >> 30) + ((w >> 29) & 1u);
  constexpr float kQuarterTurnUnit = 3.65729529994141e-10f;  // (pi/2) 2^-32, rounded
  const float y = static_cast<float>(static_cast<std::int32_t>(w << 2)) * kQuarterTurnUnit;
  const float z = y * y;
  float ps = -1.0f / 5040 + z * (1.0f / 362880);
  ps = 1.0f / 120 + z * ps;
  ps = -1.0f / 6 + z * ps;
  const float sin_y = y + y * (z * ps);
  float pc = 1.0f / 40320 + z * (-1.0f / 3628800);
  pc = -1.0f / 720 + z * pc;
  pc = 1.0f / 24 + z * pc;
  pc = -1.0f / 2 + z * pc;
  const float cos_y = 1.0f + z * pc;
  // n mod 4 = 0: (s, c); 1: (c, -s); 2: (-s, -c); 3: (-c, s), swapped and negated in the bits.
  const std::uint32_t odd = 0u - (quadrant & 1u);  // all ones when n is odd
  const std::uint32_t sin_bits = float_bits(sin_y), cos_bits = float_bits(cos_y);
  const std::uint32_t s = (cos_bits & odd) | (sin_bits & ~odd);
  const std::uint32_t c = (sin_bits & odd) | (cos_bits & ~odd);
  sin_x = float_of_bits(s ^ ((quadrant & 2u) << 30));
  cos_x = float_of_bits(c ^ (((quadrant + 1u) & 2u) << 30));
}

}  // namespace platoon
