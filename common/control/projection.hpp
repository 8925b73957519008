#pragma once
// Smooth projection operator of the paper (Pomet & Praly / Hovakimyan & Cao form) for a scalar
// estimate confined to |p - centre| <= half_width.
#include <algorithm>
#include <cmath>

namespace dive::control {

struct ProjectionBounds {
  double lower = -20.0;
  double upper = 20.0;
  double epsilon = 1e-4;  // 0 < epsilon < 1: width of the smoothing band

  [[nodiscard]] double centre() const { return 0.5 * (upper + lower); }
  [[nodiscard]] double half_width() const { return 0.5 * (upper - lower); }
};

// c(p) = ((1 + eps) ((p - centre)/half_width)^2 - 1) / eps: <= 0 inside the inner set, 1 on the bound.
inline double projection_convex(double p, const ProjectionBounds& b) {
  const double r = (p - b.centre()) / b.half_width();
  return ((1.0 + b.epsilon) * r * r - 1.0) / b.epsilon;
}

// Proj(p, f): f inside the inner set or when f points inwards, else f scaled by (1 - c(p)),
// which is zero on the bound, so the continuous-time estimate never leaves [lower, upper].
// Outside the outer set (possible inside an RK4 stage) p is treated as on the bound: the outward
// component is removed but no (1 - c) < 0 reversal is applied, which would make the law stiff.
inline double project(double p, double f, const ProjectionBounds& b) {
  p = std::clamp(p, b.lower, b.upper);
  const double c = projection_convex(p, b);
  const double gradient = (p - b.centre());  // sign of dc/dp
  if (c <= 0.0 || gradient * f <= 0.0) return f;
  return f * (1.0 - c);
}

// A discrete step can overshoot the bound (c > 1); the implementation clamps back onto it.
inline double clamp_to_bounds(double p, const ProjectionBounds& b) { return std::clamp(p, b.lower, b.upper); }

inline bool at_bound(double p, const ProjectionBounds& b) { return projection_convex(p, b) >= 0.0; }

}  // namespace dive::control
