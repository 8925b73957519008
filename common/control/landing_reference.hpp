#pragma once
// A reference restarted against a moving vehicle must bring it to the target without running through
// it. Restarting a critically damped reference at the vehicle's depth and rate with nothing else set
// does not: its free response from depth error e and rate v crosses the target whenever v exceeds
// about w |e| (a 30 ft dive handed over near its end at 0.25 m/s overshoots by metres at w = 0.05 rad/s).
//
// LandingReference takes a stable linear system in error coordinates (the target is the origin), the row
// that reads the depth error off its state, and one free coordinate of the initial state (for example
// the reference's acceleration, or where the reference stands). solve() returns the value of that
// coordinate nearest the caller's preferred one for which the free response keeps the sign of the
// initial depth error over the horizon: it settles on the target from the side it starts on. The
// response is linear in the free coordinate, so each sampled instant bounds it from one side and the
// answer is the preferred value clamped into the intersection of those bounds.
// Pure: matrices at construction, state in, one number out; no allocation after construction.
#include <Eigen/Dense>

namespace dive::control {

// The response is checked over this many of the system's slowest time constants (a repeated pole's
// tail t^5 e^(-t/tau) peaks at 5 tau and is below 1e-6 of its peak by 40 tau), at this many instants
// per time constant.
inline constexpr double kLandingHorizonTimeConstants = 40.0;
inline constexpr int kLandingPointsPerTimeConstant = 10;

class LandingReference {
 public:
  // a: continuous system matrix; depth_row: c with depth error = c x; the response is checked at
  // `points` instants evenly spaced over (0, horizon_s].
  LandingReference(const Eigen::MatrixXd& a, const Eigen::RowVectorXd& depth_row, double horizon_s, int points);
  // The horizon and points above for the slowest time constant of a (1 / its eigenvalues' smallest
  // decay rate); a must be stable (every parameter set that validates gives a stable filter).
  LandingReference(const Eigen::MatrixXd& a, const Eigen::RowVectorXd& depth_row);

  // x0: the initial state (its free coordinate is ignored); returns the free coordinate's value.
  // `tolerance` (>= 0, the depth error's units): the response may run past the target by this much, so
  // a course that would cross it by less is left as preferred instead of braked to a stop short of it.
  // When no value keeps the sign everywhere (the vehicle is at the target and moving, or too fast to
  // stop before it), the bound of the early instants is returned (the braking they demand).
  [[nodiscard]] double solve(const Eigen::VectorXd& x0, Eigen::Index free, double preferred,
                             double tolerance = 0.0) const;

 private:
  Eigen::RowVectorXd depth_row_;
  Eigen::MatrixXd response_;  // row k: c exp(A t_k), the depth error at t_k per unit initial state
};

}  // namespace dive::control
