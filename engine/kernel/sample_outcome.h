#pragma once
//! What one Monte Carlo sample (one platoon) ends with: per-link collision flags and impact speeds.

#include <cstdint>
#include <vector>

namespace platoon {

struct SampleOutcome {
  std::vector<int> collided;    //!< [l - 1] = CS_l: follower l hit vehicle l - 1
  std::vector<double> rv_mps;   //!< [l - 1] = RV_l = v_l - v_{l-1} at impact, 0 without one
  //! [l - 1] = the step count k + 1 after whose step k the hit was seen (time (k + 1) h), 0 if none
  std::vector<std::int64_t> collision_step;

  int collisions() const {
    int c = 0;
    for (int f : collided) c += f;
    return c;
  }
  //! sum of RV_l in link order 1..N (the order the kernel adds them in).
  double rv_sum() const {
    double s = 0;
    for (double r : rv_mps) s += r;
    return s;
  }
  //! Algorithm 1's severity(i): the mean relative velocity over this sample's collisions, 0 if none.
  double severity() const {
    const int c = collisions();
    return c > 0 ? rv_sum() / c : 0.0;
  }
};

}  // namespace platoon
