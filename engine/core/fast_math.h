#pragma once
//! Branch-free natural logarithm and sine/cosine on plain double arithmetic, for the Gaussian
//! draws of the kernel's lanes (model/radar_noise.h). <cmath>'s functions are library calls that
//! neither vectorise nor promise the same bits everywhere; these are inline polynomials, so
//! under -ffp-contract=off every ISA and the scalar reference get the same bits from them.
//! Accuracy (tests/core/fast_math_test.cpp): a few units in the last place, well under 1e-15
//! relative, over their documented domains.

#include <cstdint>
#include <cstring>

#include "core/inline.h"

namespace platoon {

//! The bits of a double and back (std::bit_cast, spelled so that it inlines into SIMD loops).
PLATOON_INLINE std::uint64_t double_bits(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}
PLATOON_INLINE double double_of_bits(std::uint64_t b) {
  double x;
  std::memcpy(&x, &b, sizeof x);
  return x;
}

//! ln x for a positive normal finite x (no zero, subnormal, infinity or NaN: not checked).
//! x = 2^e m with m in [sqrt(1/2), sqrt(2)), found from the bits; ln m = 2 atanh(s) with
//! s = (m - 1) / (m + 1), |s| <= 0.1716, by its Taylor series to s^23 (the next term is < 1e-19
//! relative); ln x = e ln2_hi + (e ln2_lo + ln m), ln2_hi having 32 bits so e ln2_hi is exact.
PLATOON_INLINE double fast_log(double x) {
  constexpr std::uint64_t kSqrtHalfBits = 0x3fe6a09e667f3bcdULL;  // sqrt(1/2)
  constexpr std::uint64_t kOneBits = 0x3ff0000000000000ULL;
  // With x = 2^E M, M in [1, 2): adding bits(1) - bits(sqrt(1/2)) carries into the exponent
  // field exactly when M >= sqrt(2), so the field then holds e + 1023 with m = x 2^-e in
  // [sqrt(1/2), sqrt(2)); m's bits are the low 52 bits put back over sqrt(1/2)'s.
  const std::uint64_t shifted = double_bits(x) + (kOneBits - kSqrtHalfBits);
  // The biased exponent as a double without an int64 -> double conversion (AVX2 has none):
  // 2^52 + n has the integer n in its low mantissa bits.
  const double biased =
      double_of_bits((shifted >> 52) | 0x4330000000000000ULL) - 4503599627370496.0;
  const double e = biased - 1023.0;
  const double m = double_of_bits((shifted & 0x000fffffffffffffULL) + kSqrtHalfBits);
  const double f = m - 1.0;
  const double s = f / (2.0 + f);
  const double z = s * s;
  // Horner in z, innermost first: z (1/3 + z (1/5 + ... + z (1/21 + z / 23))). Written out
  // step by step (a loop over the coefficients is not always unrolled, and then not vectorised).
  double p = 1.0 / 21 + z * (1.0 / 23);
  p = 1.0 / 19 + z * p;
  p = 1.0 / 17 + z * p;
  p = 1.0 / 15 + z * p;
  p = 1.0 / 13 + z * p;
  p = 1.0 / 11 + z * p;
  p = 1.0 / 9 + z * p;
  p = 1.0 / 7 + z * p;
  p = 1.0 / 5 + z * p;
  p = 1.0 / 3 + z * p;
  const double series = z * p;
  // 2 atanh(s) = 2s + 2s (z/3 + z^2/5 + ...), 2s exact.
  const double two_s = 2.0 * s;
  const double ln_m = two_s + two_s * series;
  constexpr double kLn2Hi = 6.93147180369123816490e-01;  // 0x3fe62e42fee00000: 32 significant bits
  constexpr double kLn2Lo = 1.90821492927058770002e-10;  // ln 2 - kLn2Hi
  return e * kLn2Hi + (e * kLn2Lo + ln_m);
}

//! sin x and cos x for |x| <= 2^20 (beyond that the reduction loses accuracy; not checked).
//! x = n pi/2 + y, n the nearest integer to x 2/pi (by the 1.5 * 2^52 rounding trick, exact in
//! round-to-nearest), y by a three-part Cody-Waite reduction (|y| <= pi/4 + tiny); sin y and cos y
//! by their Taylor polynomials to y^17 and y^18 (next terms < 1e-17); the quadrant n mod 4 picks
//! and negates them with selects.
PLATOON_INLINE void fast_sincos(double x, double& sin_x, double& cos_x) {
  constexpr double kTwoOverPi = 6.36619772367581382433e-01;
  constexpr double kRound = 6755399441055744.0;           // 1.5 * 2^52
  constexpr double kPio2_1 = 1.57079632673412561417e+00;  // first 33 bits of pi/2
  constexpr double kPio2_2 = 6.07710050630396597660e-11;  // next 33 bits
  constexpr double kPio2_3 = 2.02226624879595063154e-21;  // pi/2 - kPio2_1 - kPio2_2, rounded
  const double shifted = x * kTwoOverPi + kRound;
  const std::uint64_t quadrant = double_bits(shifted);  // low bits: n in two's complement
  const double n = shifted - kRound;
  // n kPio2_1 and n kPio2_2 are exact (|n| < 2^20, 33-bit constants).
  const double y = ((x - n * kPio2_1) - n * kPio2_2) - n * kPio2_3;
  const double z = y * y;
  // Horner in z = y^2, innermost first, step by step as in fast_log.
  double ps = -1.0 / 1307674368000 + z * (1.0 / 355687428096000);  // -1/15!, 1/17!
  ps = 1.0 / 6227020800 + z * ps;                                  // 1/13!
  ps = -1.0 / 39916800 + z * ps;
  ps = 1.0 / 362880 + z * ps;
  ps = -1.0 / 5040 + z * ps;
  ps = 1.0 / 120 + z * ps;
  ps = -1.0 / 6 + z * ps;
  const double sin_y = y + y * (z * ps);
  double pc = 1.0 / 20922789888000 + z * (-1.0 / 6402373705728000);  // 1/16!, -1/18!
  pc = -1.0 / 87178291200 + z * pc;                                  // -1/14!
  pc = 1.0 / 479001600 + z * pc;
  pc = -1.0 / 3628800 + z * pc;
  pc = 1.0 / 40320 + z * pc;
  pc = -1.0 / 720 + z * pc;
  pc = 1.0 / 24 + z * pc;
  pc = -1.0 / 2 + z * pc;
  const double cos_y = 1.0 + z * pc;
  // n mod 4 = 0: (s, c); 1: (c, -s); 2: (-s, -c); 3: (-c, s). Swapped and negated in the bits
  // (a negation is a sign flip), since SSE2 has no 64-bit integer compare to select on.
  const std::uint64_t odd = 0 - (quadrant & 1u);  // all ones when n is odd
  const std::uint64_t sin_bits = double_bits(sin_y), cos_bits = double_bits(cos_y);
  const std::uint64_t s = (cos_bits & odd) | (sin_bits & ~odd);
  const std::uint64_t c = (sin_bits & odd) | (cos_bits & ~odd);
  sin_x = double_of_bits(s ^ ((quadrant & 2u) << 62));
  cos_x = double_of_bits(c ^ (((quadrant + 1u) & 2u) << 62));
}

}  // namespace platoon
