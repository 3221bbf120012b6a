#pragma once
//! An order-independent sum of doubles over a wide range: fixed point with 2^-kFractionBits
//! resolution in a signed integer of kLimbs 64-bit limbs (a small Kulisch-style accumulator).
//!
//! ExactSum (core/exact_sum.h) resolves 2^-40 ~ 9e-13, too coarse for the likelihood ratios of
//! importance sampling (weights of 1e-12 and their squares of 1e-24). WideSum holds every double
//! in [2^-kFractionBits, 2^kIntegerBits) exactly: a term is split into its 53-bit significand and
//! its exponent and added into the limbs at its place, so every order and every split of the
//! terms gives the same bits. Only the part of a term below 2^-kFractionBits (~ 6e-61) is rounded
//! away, per term (to nearest), which does not depend on the order either.

#include <array>
#include <cstdint>
#include <string>

namespace platoon {

class WideSum {
 public:
  static constexpr int kLimbs = 6;           //!< 384 bits
  static constexpr int kFractionBits = 200;  //!< resolution 2^-200
  //! Largest magnitude of a term or of the sum: 2^(384 - 200 - 2) leaves room for 2^40 terms.
  static constexpr int kIntegerBits = kLimbs * 64 - kFractionBits - 2 - 40;

  //! Adds x exactly (its bits below 2^-kFractionBits rounded to nearest); throws
  //! std::overflow_error when x is not finite or |x| >= 2^kIntegerBits.
  void add(double x);
  void merge(const WideSum& o);
  //! The sum rounded to a double (from its top 128 significant bits: deterministic).
  double value() const;
  bool operator==(const WideSum& o) const = default;
  bool is_zero() const;

  //! Lossless text form: the limbs as hexadecimal, most significant first, '-'-free (two's
  //! complement), for partial sums written to files.
  std::string to_string() const;
  //! Reads to_string's form; throws std::invalid_argument on anything else.
  static WideSum from_string(const std::string& s);

 private:
  std::array<std::uint64_t, kLimbs> limb_{};  //!< little endian, two's complement
};

}  // namespace platoon
