#include "control/command_generator.hpp"

#include <cmath>
#include <sstream>

namespace dive::control {

std::string CommandGeneratorParams::validate() const {
  std::ostringstream err;
  for (auto [v, name] : {std::pair{omega1_radps, "omega1_radps"}, {omega2_radps, "omega2_radps"},
                         {zeta1, "zeta1"}, {zeta2, "zeta2"}, {handback_landing_s, "handback_landing_s"}})
    if (!(std::isfinite(v) && v > 0.0)) {
      err << name << " must be a finite number > 0";
      break;
    }
  if (err.tellp() == 0 && !(std::isfinite(landing_tolerance_ft) && landing_tolerance_ft >= 0.0))
    err << "landing_tolerance_ft must be a finite number >= 0";
  return err.str();
}

CommandGenerator::CommandGenerator(const CommandGeneratorParams& p) {
  // Denominator (s^2 + a1 s + b1)(s^2 + a2 s + b2) = s^4 + c3 s^3 + c2 s^2 + c1 s + c0.
  const double a1 = 2 * p.zeta1 * p.omega1_radps, b1 = p.omega1_radps * p.omega1_radps;
  const double a2 = 2 * p.zeta2 * p.omega2_radps, b2 = p.omega2_radps * p.omega2_radps;
  const double c3 = a1 + a2, c2 = b1 + b2 + a1 * a2, c1 = a1 * b2 + a2 * b1, c0 = b1 * b2;
  a_ << 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, -c0, -c1, -c2, -c3;
  gain_ = c0;
}

double CommandGenerator::step(double target, double dt_s) {
  // Companion form written out on plain doubles: the shift rows, and the last row in the dense product's
  // order without its 12 zero terms (each added an exact 0: the same result to the last bit). Not Eigen
  // vectors built from scalars: each was stored lane by lane and reloaded as one 16-byte pair, a
  // store-forwarding stall per stage (18 % of this function's samples).
  const double r0 = a_(3, 0), r1 = a_(3, 1), r2 = a_(3, 2), r3 = a_(3, 3), input = gain_ * target;
  auto jerk_rate = [&](double x0, double x1, double x2, double x3) {
    return r0 * x0 + r1 * x1 + r2 * x2 + r3 * x3 + input;
  };
  const double x0 = state_(0), x1 = state_(1), x2 = state_(2), x3 = state_(3);
  const double half_h = 0.5 * dt_s;
  // k = f(x) = (x1, x2, x3, jerk_rate(x)): the first three slopes are the stage's own states.
  const double k1_0 = x1, k1_1 = x2, k1_2 = x3, k1_3 = jerk_rate(x0, x1, x2, x3);
  const double s2_0 = x0 + half_h * k1_0, s2_1 = x1 + half_h * k1_1, s2_2 = x2 + half_h * k1_2,
               s2_3 = x3 + half_h * k1_3;
  const double k2_0 = s2_1, k2_1 = s2_2, k2_2 = s2_3, k2_3 = jerk_rate(s2_0, s2_1, s2_2, s2_3);
  const double s3_0 = x0 + half_h * k2_0, s3_1 = x1 + half_h * k2_1, s3_2 = x2 + half_h * k2_2,
               s3_3 = x3 + half_h * k2_3;
  const double k3_0 = s3_1, k3_1 = s3_2, k3_2 = s3_3, k3_3 = jerk_rate(s3_0, s3_1, s3_2, s3_3);
  const double s4_0 = x0 + dt_s * k3_0, s4_1 = x1 + dt_s * k3_1, s4_2 = x2 + dt_s * k3_2, s4_3 = x3 + dt_s * k3_3;
  const double k4_0 = s4_1, k4_1 = s4_2, k4_2 = s4_3, k4_3 = jerk_rate(s4_0, s4_1, s4_2, s4_3);
  const double h6 = dt_s / 6.0;
  state_(0) = x0 + h6 * (k1_0 + 2 * k2_0 + 2 * k3_0 + k4_0);
  state_(1) = x1 + h6 * (k1_1 + 2 * k2_1 + 2 * k3_1 + k4_1);
  state_(2) = x2 + h6 * (k1_2 + 2 * k2_2 + 2 * k3_2 + k4_2);
  state_(3) = x3 + h6 * (k1_3 + 2 * k2_3 + 2 * k3_3 + k4_3);
  if (max_rate_per_s_ > 0.0 && std::abs(state_(1)) > max_rate_per_s_) {
    // Cruise at the limit: clamp the rate and drop the acceleration and jerk that push it further out.
    // Deceleration starts by itself once c0 (h* - hr) < c1 |hr'|, i.e. 4 zeta / w * limit before the
    // target for zeta = 1: the free response from there reaches h* without overshoot (unit test).
    const double sign = state_(1) > 0.0 ? 1.0 : -1.0;
    state_(1) = sign * max_rate_per_s_;
    if (state_(2) * sign > 0.0) state_(2) = 0.0;
    if (state_(3) * sign > 0.0) state_(3) = 0.0;
  }
  return state_(0);
}

void CommandGenerator::reset(double depth, double rate, double acceleration) {
  state_ = Eigen::Vector4d(depth, rate, acceleration, 0);
}

}  // namespace dive::control
