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

// std::clamp(p, lower, upper) for lower <= upper, NaN passed through, but by value: compilers then emit
// max/min instructions instead of branching between the addresses std::clamp's references name.
inline double clamp_value(double p, double lower, double upper) {
  const double at_least_lower = lower > p ? lower : p;
  return upper < at_least_lower ? upper : at_least_lower;
}

// c(p) = ((1 + eps) ((p - centre)/half_width)^2 - 1) / eps: <= 0 inside the inner set, 1 on the bound.
inline double projection_convex(double p, const ProjectionBounds& b) {
  const double r = (p - b.centre()) / b.half_width();
  return ((1.0 + b.epsilon) * r * r - 1.0) / b.epsilon;
}

// Proj(p, f): f inside the inner set or when f points inwards, else f scaled by (1 - c(p)),
// which is zero on the bound, so the continuous-time estimate never leaves [lower, upper].
// Outside the outer set (possible inside an RK4 stage) p is treated as on the bound: the outward
// component is removed but no (1 - c) < 0 reversal is applied, which would make the law stiff.
// The tests are ordered so that the common case (inside, or pointing inwards) costs no division; c's
// sign is its numerator's (epsilon > 0), so the result is the same to the last bit as c computed first;
// and c <= 0 while |r| < 1/2 ((1 + epsilon) r^2 < 1/2 for epsilon < 1), answered without the division.
// project_within is Proj for p already in [lower, upper] (the law clamps every RK4 stage first), with
// the bound's centre() and half_width() computed once by the caller.
inline double project_within(double p, double f, double centre, double half_width, double epsilon) {
  const double gradient = (p - centre);  // sign of dc/dp
  if (gradient * f <= 0.0) return f;
  if (std::abs(gradient) < 0.5 * half_width) return f;
  const double r = gradient / half_width;
  const double c_numerator = (1.0 + epsilon) * r * r - 1.0;
  if (c_numerator <= 0.0) return f;
  return f * (1.0 - c_numerator / epsilon);
}

inline double project(double p, double f, const ProjectionBounds& b) {
  return project_within(clamp_value(p, b.lower, b.upper), f, b.centre(), b.half_width(), b.epsilon);
}

// A discrete step can overshoot the bound (c > 1); the implementation clamps back onto it.
inline double clamp_to_bounds(double p, const ProjectionBounds& b) { return clamp_value(p, b.lower, b.upper); }

// c(p) >= 0, tested on c's numerator (the same sign, epsilon > 0), which saves the division. c >= 0 needs
// r^2 >= 1 / (1 + epsilon) > 1/2 (epsilon < 1), so |r| < 1/2 is inside without the division: the same answer.
inline bool at_bound(double p, const ProjectionBounds& b) {
  const double offset = p - b.centre();
  if (std::abs(offset) < 0.5 * b.half_width()) return false;
  const double r = offset / b.half_width();
  return (1.0 + b.epsilon) * r * r - 1.0 >= 0.0;
}

}  // namespace dive::control
