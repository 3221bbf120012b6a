#pragma once
//! The robust string-stability region of the paper's Section II.B (Fig. 4), in closed form.
//!
//! With kta = r ka, ktv = r kv, ktp = r kp and htw = (r + 1) hw / 2, the paper's sufficient
//! condition for ||r H(s)||_inf <= 1 for every lag tau in (0, tau0] is
//!   ktv / a1 + ktp / b1 <= 1   and   ktv / a2 + ktp / b2 >= 1,
//!   a1 = (1 - kta^2) / (2 tau0), b1 = (1 - kta^2) / (2 tau0 htw),
//!   a2 = (1 - kta) / htw,        b2 = 2 (1 - kta) / htw^2,
//! non-empty only if kta in (0, 1) and htw > 2 tau0 / (1 + kta) (docs/MODEL.md, "Fig. 4").
//!
//! Writing |D_H(jw)|^2 - |r N_H(jw)|^2 = w^2 (A x^2 + B x + C) with x = w^2, A = tau^2,
//! B = 1 - kta^2 - 2 tau g, C = g^2 - ktv^2 - 2 ktp (1 - kta), g = ktv + ktp htw, the paper's
//! first inequality is B >= 0 at tau = tau0 and its second is C >= 0. C >= 0 is also necessary
//! (it is the low-frequency limit), but B >= 0 is not: the exact condition is C >= 0 and
//! 2 tau0 (g - sqrt(C)) <= 1 - kta^2 (plus D_H Hurwitz). `inside_exact` evaluates it; the
//! numerical |r H(jw)| check (transfer_function.h) is the independent test of both.

#include <array>
#include <vector>

namespace platoon {

//! The closed-form region for one r and the fixed (ka, hw, tau0); the (kv, kp) plane is per-term
//! gains.
struct StabilityRegion {
  int r = 1;              //!< predecessors each follower listens to
  double ka = 0;          //!< per-term acceleration gain
  double hw_s = 0;        //!< time headway
  double tau0_s = 0;      //!< upper bound of the uncertain lag tau in (0, tau0]
  double kta = 0;         //!< r ka
  double htw = 0;         //!< (r + 1) hw / 2, seconds
  double a1 = 0, b1 = 0;  //!< intercepts (ktv, ktp) of the first line, ktv/a1 + ktp/b1 = 1
  double a2 = 0, b2 = 0;  //!< intercepts (ktv, ktp) of the second line, ktv/a2 + ktp/b2 = 1
  bool nonempty = false;  //!< kta in (0, 1) and htw > 2 tau0 / (1 + kta)
};

//! The two left-hand sides at a gain point: inside iff lhs1 <= 1 and lhs2 >= 1.
struct RegionMargins {
  double lhs1 = 0;  //!< ktv / a1 + ktp / b1 (must be <= 1); 0.985 at the paper's point for r = 1
  double lhs2 = 0;  //!< ktv / a2 + ktp / b2 (must be >= 1); 1.003 at the paper's point for r = 1
};

//! The region's constants for r >= 1, ka, hw_s > 0, tau0_s > 0 (no validation: see nonempty).
StabilityRegion admissible_region(int r, double ka, double hw_s, double tau0_s);

//! Both left-hand sides at per-term gains (kv in 1/s, kp in 1/s^2).
RegionMargins region_margins(const StabilityRegion& region, double kv, double kp);

//! Whether (kv, kp) satisfies the paper's two inequalities (and kv, kp >= 0, region non-empty).
bool inside(const StabilityRegion& region, double kv, double kp);

//! Shorthand: inside(admissible_region(r, ka, hw_s, tau0_s), kv, kp).
bool inside_region(int r, double ka, double kv, double kp, double hw_s, double tau0_s);

//! The exact robust condition sup over tau in (0, tau0], w of |r H(jw)| <= 1 with D_H Hurwitz
//! (see the file comment); the paper's region is a subset of this set.
bool inside_exact(const StabilityRegion& region, double kv, double kp);

//! Vertices (kv, kp) of the region in the per-term gain plane, counter-clockwise, not closed
//! (the first vertex is not repeated); empty when the region is empty. The region is the convex
//! polygon {kv >= 0, kp >= 0, lhs1 <= 1, lhs2 >= 1}.
std::vector<std::array<double, 2>> region_polygon(const StabilityRegion& region);

}  // namespace platoon
