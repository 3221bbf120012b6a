#pragma once
//! ln Gamma for the stats layer, safe to call from parallel code.

#include <cmath>

namespace platoon {

//! ln |Gamma(x)|. glibc's lgamma also writes the global `signgam`, a data race when intervals are
//! computed in parallel; its reentrant lgammal_r does not.
inline long double log_gamma(long double x) {
#if defined(__GLIBC__)
  int sign = 0;
  return lgammal_r(x, &sign);
#else
  return std::lgamma(x);
#endif
}

}  // namespace platoon
