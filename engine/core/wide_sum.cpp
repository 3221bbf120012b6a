#include "core/wide_sum.h"

#include <cmath>
#include <stdexcept>

#include "core/exact_sum.h"

namespace platoon {

namespace {

//! Adds (or subtracts) m 2^(64 idx + bit) into the limbs, carrying (borrowing) upwards.
void add_at(std::array<std::uint64_t, WideSum::kLimbs>& limb, int idx, int bit, std::uint64_t m,
            bool negative) {
  const UInt128 v = static_cast<UInt128>(m) << bit;
  const std::uint64_t parts[2] = {static_cast<std::uint64_t>(v),
                                  static_cast<std::uint64_t>(v >> 64)};
  std::uint64_t carry = 0;
  for (int i = idx; i < WideSum::kLimbs; ++i) {
    const std::uint64_t p = i - idx < 2 ? parts[i - idx] : 0;
    if (i - idx >= 2 && carry == 0) break;
    if (!negative) {
      const UInt128 s = static_cast<UInt128>(limb[i]) + p + carry;
      limb[i] = static_cast<std::uint64_t>(s);
      carry = static_cast<std::uint64_t>(s >> 64);
    } else {
      const UInt128 sub = static_cast<UInt128>(p) + carry;
      carry = static_cast<UInt128>(limb[i]) < sub ? 1 : 0;
      limb[i] = static_cast<std::uint64_t>(static_cast<UInt128>(limb[i]) - sub);
    }
  }
}

}  // namespace

void WideSum::add(double x) {
  if (x == 0) return;
  if (!std::isfinite(x) || std::abs(x) >= std::ldexp(1.0, kIntegerBits))
    throw std::overflow_error("WideSum: term out of range or not finite");
  int e = 0;
  const double m = std::frexp(std::abs(x), &e);                     // |x| = m 2^e, m in [0.5, 1)
  std::uint64_t M = static_cast<std::uint64_t>(std::ldexp(m, 53));  // exact, < 2^53
  int pos = e - 53 + kFractionBits;                                 // the place of M's lowest bit
  if (pos < 0) {
    const int shift = -pos;
    if (shift >= 55) return;  // below half a unit: rounds to 0
    const std::uint64_t q = M >> shift, rem = M & ((std::uint64_t{1} << shift) - 1);
    const std::uint64_t half = std::uint64_t{1} << (shift - 1);
    M = q + ((rem > half || (rem == half && (q & 1))) ? 1 : 0);
    pos = 0;
    if (M == 0) return;
  }
  add_at(limb_, pos / 64, pos % 64, M, x < 0);
}

void WideSum::merge(const WideSum& o) {
  std::uint64_t carry = 0;
  for (int i = 0; i < kLimbs; ++i) {
    const UInt128 s = static_cast<UInt128>(limb_[i]) + o.limb_[i] + carry;
    limb_[i] = static_cast<std::uint64_t>(s);
    carry = static_cast<std::uint64_t>(s >> 64);
  }
}

bool WideSum::is_zero() const {
  for (std::uint64_t l : limb_)
    if (l) return false;
  return true;
}

double WideSum::value() const {
  std::array<std::uint64_t, kLimbs> mag = limb_;
  const bool negative = (mag[kLimbs - 1] >> 63) != 0;
  if (negative) {  // two's complement negation
    std::uint64_t carry = 1;
    for (auto& l : mag) {
      const UInt128 s = static_cast<UInt128>(~l) + carry;
      l = static_cast<std::uint64_t>(s);
      carry = static_cast<std::uint64_t>(s >> 64);
    }
  }
  int top = kLimbs - 1;
  while (top >= 0 && mag[top] == 0) --top;
  if (top < 0) return 0.0;
  double v = std::ldexp(static_cast<double>(mag[top]), 64 * top - kFractionBits);
  if (top >= 1) v += std::ldexp(static_cast<double>(mag[top - 1]), 64 * (top - 1) - kFractionBits);
  return negative ? -v : v;
}

namespace {

constexpr int kCompactShift = WideSum::kFractionBits - WideSum::kCompactFractionBits;

//! Two's complement limbs shifted right by `bits` (arithmetic: the sign fills from the top).
template <std::size_t L>
std::array<std::uint64_t, L> shifted_right(const std::array<std::uint64_t, L>& a, int bits) {
  const std::uint64_t fill = (a[L - 1] >> 63) ? ~std::uint64_t{0} : 0;
  std::array<std::uint64_t, L> out{};
  const int whole = bits / 64, part = bits % 64;
  for (std::size_t i = 0; i < L; ++i) {
    const std::size_t src = i + static_cast<std::size_t>(whole);
    const std::uint64_t lo = src < L ? a[src] : fill;
    const std::uint64_t hi = src + 1 < L ? a[src + 1] : fill;
    out[i] = part == 0 ? lo : (lo >> part) | (hi << (64 - part));
  }
  return out;
}

//! Two's complement limbs shifted left by `bits` (zeros from the bottom).
template <std::size_t L>
std::array<std::uint64_t, L> shifted_left(const std::array<std::uint64_t, L>& a, int bits) {
  std::array<std::uint64_t, L> out{};
  const int whole = bits / 64, part = bits % 64;
  for (std::size_t i = 0; i < L; ++i) {
    if (static_cast<int>(i) < whole) continue;
    const std::size_t src = i - static_cast<std::size_t>(whole);
    const std::uint64_t lo = src >= 1 ? a[src - 1] : 0;
    out[i] = part == 0 ? a[src] : (a[src] << part) | (lo >> (64 - part));
  }
  return out;
}

std::string hex_limbs(const std::uint64_t* limb, int count) {
  static const char* digits = "0123456789abcdef";
  std::string s;
  for (int i = count - 1; i >= 0; --i)
    for (int k = 15; k >= 0; --k) s.push_back(digits[(limb[i] >> (4 * k)) & 0xf]);
  return s;
}

}  // namespace

std::string WideSum::to_string() const {
  // The compact (old) layout holds the sum when its bits below 2^-200 are 0 and the rest fits in
  // kCompactLimbs limbs of two's complement: the limbs above are the sign's extension.
  const auto compact = shifted_right(limb_, kCompactShift);
  bool fits = shifted_left(compact, kCompactShift) == limb_;
  const std::uint64_t fill = (compact[kCompactLimbs - 1] >> 63) ? ~std::uint64_t{0} : 0;
  for (int i = kCompactLimbs; fits && i < kLimbs; ++i)
    fits = compact[static_cast<std::size_t>(i)] == fill;
  return fits ? hex_limbs(compact.data(), kCompactLimbs) : hex_limbs(limb_.data(), kLimbs);
}

WideSum WideSum::from_string(const std::string& s) {
  const bool compact = s.size() == static_cast<std::size_t>(kCompactLimbs) * 16;
  if (!compact && s.size() != static_cast<std::size_t>(kLimbs) * 16)
    throw std::invalid_argument("WideSum: expected " + std::to_string(kCompactLimbs * 16) + " or " +
                                std::to_string(kLimbs * 16) + " hexadecimal digits, got '" + s +
                                "'");
  WideSum w;
  const int count = compact ? kCompactLimbs : kLimbs;
  for (std::size_t c = 0; c < s.size(); ++c) {
    const char ch = s[c];
    int d = -1;
    if (ch >= '0' && ch <= '9') d = ch - '0';
    if (ch >= 'a' && ch <= 'f') d = ch - 'a' + 10;
    if (d < 0) throw std::invalid_argument("WideSum: bad hexadecimal digit in '" + s + "'");
    const int i = count - 1 - static_cast<int>(c / 16);
    w.limb_[static_cast<std::size_t>(i)] =
        (w.limb_[static_cast<std::size_t>(i)] << 4) | static_cast<std::uint64_t>(d);
  }
  if (compact) {  // sign-extend the old layout's limbs, then move its point to 2^-kFractionBits
    const std::uint64_t fill = (w.limb_[kCompactLimbs - 1] >> 63) ? ~std::uint64_t{0} : 0;
    for (int i = kCompactLimbs; i < kLimbs; ++i) w.limb_[static_cast<std::size_t>(i)] = fill;
    w.limb_ = shifted_left(w.limb_, kCompactShift);
  }
  return w;
}

}  // namespace platoon
