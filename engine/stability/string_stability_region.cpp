#include "stability/string_stability_region.h"

#include <cmath>

namespace platoon {

StabilityRegion admissible_region(int r, double ka, double hw_s, double tau0_s) {
  StabilityRegion s;
  s.r = r;
  s.ka = ka;
  s.hw_s = hw_s;
  s.tau0_s = tau0_s;
  s.kta = r * ka;
  s.htw = (r + 1) * hw_s / 2.0;
  s.a1 = (1.0 - s.kta * s.kta) / (2.0 * tau0_s);
  s.b1 = (1.0 - s.kta * s.kta) / (2.0 * tau0_s * s.htw);
  s.a2 = (1.0 - s.kta) / s.htw;
  s.b2 = 2.0 * (1.0 - s.kta) / (s.htw * s.htw);
  s.nonempty = r >= 1 && hw_s > 0 && tau0_s > 0 && s.kta > 0 && s.kta < 1 &&
               s.htw > 2.0 * tau0_s / (1.0 + s.kta);
  return s;
}

RegionMargins region_margins(const StabilityRegion& s, double kv, double kp) {
  const double ktv = s.r * kv, ktp = s.r * kp;
  return {ktv / s.a1 + ktp / s.b1, ktv / s.a2 + ktp / s.b2};
}

bool inside(const StabilityRegion& s, double kv, double kp) {
  if (!s.nonempty || !(kv >= 0) || !(kp >= 0)) return false;
  const RegionMargins m = region_margins(s, kv, kp);
  return m.lhs1 <= 1.0 && m.lhs2 >= 1.0;
}

bool inside_region(int r, double ka, double kv, double kp, double hw_s, double tau0_s) {
  return inside(admissible_region(r, ka, hw_s, tau0_s), kv, kp);
}

bool inside_exact(const StabilityRegion& s, double kv, double kp) {
  if (!(kv >= 0) || !(kp > 0) || !(s.tau0_s > 0) || !(s.kta >= 0) || !(s.kta < 1)) return false;
  const double ktv = s.r * kv, ktp = s.r * kp;
  const double g = ktv + ktp * s.htw;
  // Hurwitz for every tau in (0, tau0]: the Routh condition g > tau ktp is tightest at tau0.
  if (!(g > s.tau0_s * ktp)) return false;
  const double c = g * g - ktv * ktv - 2.0 * ktp * (1.0 - s.kta);
  if (c < 0) return false;
  return 2.0 * s.tau0_s * (g - std::sqrt(c)) <= 1.0 - s.kta * s.kta;
}

namespace {

using Point = std::array<double, 2>;

// Keeps the part of a convex polygon where f >= 0 for an affine f (one Sutherland-Hodgman pass).
template <class F>
std::vector<Point> clip(const std::vector<Point>& poly, F f) {
  std::vector<Point> out;
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Point& p = poly[i];
    const Point& q = poly[(i + 1) % n];
    const double fp = f(p), fq = f(q);
    if (fp >= 0) out.push_back(p);
    if ((fp >= 0) != (fq >= 0)) {
      const double t = fp / (fp - fq);
      out.push_back({p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])});
    }
  }
  return out;
}

}  // namespace

std::vector<std::array<double, 2>> region_polygon(const StabilityRegion& s) {
  if (!s.nonempty) return {};
  // The triangle below the first line in the positive quadrant, counter-clockwise.
  std::vector<Point> tri = {{0.0, 0.0}, {s.a1 / s.r, 0.0}, {0.0, s.b1 / s.r}};
  std::vector<Point> poly =
      clip(tri, [&](const Point& p) { return region_margins(s, p[0], p[1]).lhs2 - 1.0; });
  // Drop the duplicates a vertex lying exactly on the second line produces.
  std::vector<Point> out;
  for (const Point& p : poly)
    if (out.empty() || std::hypot(p[0] - out.back()[0], p[1] - out.back()[1]) > 1e-15)
      out.push_back(p);
  if (out.size() > 1 &&
      std::hypot(out.front()[0] - out.back()[0], out.front()[1] - out.back()[1]) <= 1e-15)
    out.pop_back();
  return out.size() >= 3 ? out : std::vector<Point>{};
}

}  // namespace platoon
