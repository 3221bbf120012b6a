#pragma once
//! An order-independent sum of doubles over a wide range: fixed point with 2^-kFractionBits
//! resolution in a signed integer of kLimbs 64-bit limbs (a small Kulisch-style accumulator).
//!
//! ExactSum (core/exact_sum.h) resolves 2^-40 ~ 9e-13, too coarse for the likelihood ratios of
//! importance sampling (weights of 1e-12 and their squares of 1e-24). WideSum holds every double
//! in [2^-kFractionBits, 2^kIntegerBits) exactly: a term is split into its 53-bit significand and
//! its exponent and added into the limbs at its place, so every order and every split of the
//! terms gives the same bits. Only the part of a term below 2^-kFractionBits (~ 1.6e-330) is
//! rounded away, per term (to nearest), which does not depend on the order either.
//!
//! The numerically valid domain of a weight w (docs/MODEL.md, "Rare events"): w and w^2 are both
//! held exactly for 2^-511 <= w < 2^101 (w^2 is then a normal double, at least 2^-1022, whose 53
//! bits lie above 2^-kFractionBits; below 2^-511 the square itself, a double, loses bits). Until
//! 2026-12 the resolution was 2^-200 (6 limbs): the squares of weights below about 1e-30 were lost
//! (se = 0 and ESS = 0 however many samples shared the event). The text form of a sum that the
//! old layout holds exactly is still the old one (96 digits), so block files written before keep
//! their bytes and are read as they were.

#include <array>
#include <cstdint>
#include <string>

namespace platoon {

class WideSum {
 public:
  static constexpr int kLimbs = 21;           //!< 1344 bits
  //! Resolution 2^-1096: 200 + 14 limbs, so the limbs split the bits where the old layout's did
  //! and value(), read off the top two limbs, gives the old layout's doubles for its sums.
  static constexpr int kFractionBits = 1096;
  //! Largest magnitude of a term (2^206): 2^(1344 - 1096 - 2) leaves room for 2^40 terms.
  static constexpr int kIntegerBits = kLimbs * 64 - kFractionBits - 2 - 40;
  //! The layout before 2026-12 (6 limbs, 2^-200), still read and, where it is exact, written.
  static constexpr int kCompactLimbs = 6;
  static constexpr int kCompactFractionBits = 200;
  //! The smallest weight whose square the sums hold exactly (the square a normal double).
  static constexpr double kSquareFloor = 0x1p-511;

  //! Adds x exactly (its bits below 2^-kFractionBits rounded to nearest); throws
  //! std::overflow_error when x is not finite or |x| >= 2^kIntegerBits.
  void add(double x);
  void merge(const WideSum& o);
  //! The sum rounded to a double (from its top 128 significant bits: deterministic).
  double value() const;
  bool operator==(const WideSum& o) const = default;
  bool is_zero() const;

  //! Lossless text form: the limbs as hexadecimal, most significant first, '-'-free (two's
  //! complement), for partial sums written to files: kCompactLimbs limbs at 2^-200 (96 digits)
  //! where that layout holds the sum exactly, else all kLimbs (336 digits).
  std::string to_string() const;
  //! Reads either of to_string's forms; throws std::invalid_argument on anything else.
  static WideSum from_string(const std::string& s);

 private:
  std::array<std::uint64_t, kLimbs> limb_{};  //!< little endian, two's complement
};

}  // namespace platoon
