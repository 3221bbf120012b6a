#include "core/exact_sum.h"

#include <algorithm>

namespace platoon {

std::string ExactSum::to_string() const {
  if (v_ == 0) return "0";
  const bool neg = v_ < 0;
  UInt128 u = neg ? static_cast<UInt128>(-(v_ + 1)) + 1 : static_cast<UInt128>(v_);
  std::string s;
  while (u > 0) {
    s.push_back(static_cast<char>('0' + static_cast<int>(u % 10)));
    u /= 10;
  }
  if (neg) s.push_back('-');
  std::reverse(s.begin(), s.end());
  return s;
}

ExactSum ExactSum::from_string(const std::string& s) {
  if (s.empty()) throw std::invalid_argument("ExactSum: empty string");
  std::size_t i = 0;
  const bool neg = s[0] == '-';
  if (neg) ++i;
  if (i == s.size() || s.size() - i > 38) throw std::invalid_argument("ExactSum: bad integer '" + s + "'");
  Int128 v = 0;
  for (; i < s.size(); ++i) {
    if (s[i] < '0' || s[i] > '9') throw std::invalid_argument("ExactSum: bad integer '" + s + "'");
    v = v * 10 + (s[i] - '0');
  }
  ExactSum e;
  e.v_ = neg ? -v : v;
  return e;
}

}  // namespace platoon
