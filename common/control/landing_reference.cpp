#include "control/landing_reference.hpp"

#include <unsupported/Eigen/MatrixFunctions>

#include <algorithm>
#include <cmath>
#include <limits>

namespace dive::control {

LandingReference::LandingReference(const Eigen::MatrixXd& a, const Eigen::RowVectorXd& depth_row, double horizon_s,
                                   int points)
    : depth_row_(depth_row), response_(points, a.cols()) {
  const Eigen::MatrixXd step = (a * (horizon_s / points)).exp();
  Eigen::RowVectorXd row = depth_row;
  for (int k = 0; k < points; ++k) {
    row = row * step;
    response_.row(k) = row;
  }
}

namespace {
double slowest_time_constant_s(const Eigen::MatrixXd& a) {
  const Eigen::VectorXcd poles = a.eigenvalues();
  double slowest_decay = std::numeric_limits<double>::infinity();
  for (const auto& pole : poles) slowest_decay = std::min(slowest_decay, -pole.real());
  return 1.0 / slowest_decay;
}
}  // namespace

LandingReference::LandingReference(const Eigen::MatrixXd& a, const Eigen::RowVectorXd& depth_row)
    : LandingReference(a, depth_row, kLandingHorizonTimeConstants * slowest_time_constant_s(a),
                       static_cast<int>(kLandingHorizonTimeConstants) * kLandingPointsPerTimeConstant) {}

double LandingReference::solve(const Eigen::VectorXd& x0, Eigen::Index free, double preferred,
                               double tolerance) const {
  // The side the response starts on: the depth error of the initial state itself (t = 0).
  const double side_error = depth_row_.dot(x0);
  if (side_error == 0.0 || !std::isfinite(side_error)) return preferred;
  const double side = side_error > 0.0 ? 1.0 : -1.0;
  // side * (f_k + p g_k) >= -tolerance for every k, f_k the response with the free coordinate at 0: a
  // lower or an upper bound on p from each instant.
  double lower = -std::numeric_limits<double>::infinity(), upper = std::numeric_limits<double>::infinity();
  for (Eigen::Index k = 0; k < response_.rows(); ++k) {
    const double g = side * response_(k, free);
    const double f = side * (response_.row(k).dot(x0) - response_(k, free) * x0(free)) + tolerance;
    if (g > 0.0)
      lower = std::max(lower, -f / g);
    else if (g < 0.0)
      upper = std::min(upper, -f / g);
  }
  if (lower > upper) return lower;  // no landing without crossing: brake as the early instants demand
  return std::clamp(preferred, lower, upper);
}

}  // namespace dive::control
