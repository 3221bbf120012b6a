#pragma once
//! The statistical tests' random source: std::mt19937_64 with a fixed seed (its output sequence
//! is fixed by the standard) mapped to [0, 1) by hand, so that no test depends on a library's
//! std::*_distribution.

#include <cstdint>
#include <random>

namespace platoon::test {

//! Uniform doubles in [0, 1) from the top 53 bits of a seeded std::mt19937_64.
class SeededUniform {
 public:
  explicit SeededUniform(std::uint64_t seed) : engine_(seed) {}
  //! The next uniform in [0, 1).
  double operator()() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  //! 1 with probability p, else 0.
  int bernoulli(double p) { return (*this)() < p ? 1 : 0; }
  //! Successes in n Bernoulli(p) trials.
  std::int64_t binomial(std::int64_t n, double p) {
    std::int64_t s = 0;
    for (std::int64_t i = 0; i < n; ++i) s += bernoulli(p);
    return s;
  }
  //! An index drawn from cumulative probabilities cdf[0] <= ... <= cdf[k - 1] = 1.
  template <class Cdf>
  int categorical(const Cdf& cdf) {
    const double u = (*this)();
    int i = 0;
    while (i + 1 < static_cast<int>(cdf.size()) && u >= cdf[i]) ++i;
    return i;
  }

 private:
  std::mt19937_64 engine_;
};

}  // namespace platoon::test
