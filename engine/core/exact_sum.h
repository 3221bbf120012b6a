#pragma once
//! An order-independent sum of doubles: fixed point with 2^-40 resolution in a 128-bit integer.
//!
//! Floating-point addition is not associative, so sums merged in another order (other threads,
//! batch sizes, MPI ranks or shards) would differ in the last bits. Adding fixed-point integers is
//! exact, so every split of the samples gives the same bits.

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace platoon {

__extension__ typedef __int128 Int128;            //!< GCC/Clang's 128-bit integer
__extension__ typedef unsigned __int128 UInt128;

class ExactSum {
 public:
  static constexpr double kScale = 0x1.0p40;  //!< resolution 2^-40 ~ 9.1e-13 per term
  //! Largest magnitude a single term may have: 2^40 terms (validate.h's kMaxSamples) of 2^46 in
  //! 2^-40 units sum to at most 2^126, inside the 128-bit integer. validate.h bounds every speed
  //! (kMaxSpeedBound_mps) so that severities and their squares stay below it.
  static constexpr double kMaxTerm = 0x1.0p46;

  void add(double x) { v_ += fixed(x); }
  //! Adds a term already in 2^-40 units (as fixed() returns it).
  void add_fixed(Int128 units) { v_ += units; }
  //! x in 2^-40 units, rounded to nearest (ties to even); throws std::overflow_error when
  //! |x| > kMaxTerm or x is not finite.
  static Int128 fixed(double x) {
    if (!(std::abs(x) <= kMaxTerm)) throw std::overflow_error("ExactSum: term out of range or not finite");
    return to_fixed(x);
  }
  void merge(const ExactSum& o) { v_ += o.v_; }
  double value() const { return static_cast<double>(v_) / kScale; }
  bool operator==(const ExactSum& o) const { return v_ == o.v_; }

  //! Lossless text form (decimal integer of 2^-40 units), for partial sums written to files.
  std::string to_string() const;
  static ExactSum from_string(const std::string& s);

 private:
  static Int128 to_fixed(double x) {
    const double scaled = std::nearbyint(std::ldexp(x, 40));
    // |scaled| <= 2^86 fits: split into high and low 40-bit halves to convert without overflow.
    const double hi = std::trunc(std::ldexp(scaled, -40));
    const double lo = scaled - std::ldexp(hi, 40);
    return (static_cast<Int128>(static_cast<std::int64_t>(hi)) << 40) +
           static_cast<Int128>(static_cast<std::int64_t>(lo));
  }
  Int128 v_ = 0;
};

}  // namespace platoon
