#include "control/command_generator.hpp"

#include <cmath>
#include <sstream>

namespace dive::control {

std::string CommandGeneratorParams::validate() const {
  std::ostringstream err;
  for (auto [v, name] : {std::pair{omega1_radps, "omega1_radps"}, {omega2_radps, "omega2_radps"},
                         {zeta1, "zeta1"}, {zeta2, "zeta2"}})
    if (!(std::isfinite(v) && v > 0.0)) {
      err << name << " must be a finite number > 0";
      break;
    }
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
  const Eigen::Vector4d input(0, 0, 0, gain_ * target);
  // Companion form written out: the shift rows and the last row in the dense product's order, without
  // its 12 zero terms (each added an exact 0: the same result to the last bit).
  auto f = [&](const Eigen::Vector4d& x) -> Eigen::Vector4d {
    return {x(1), x(2), x(3), a_(3, 0) * x(0) + a_(3, 1) * x(1) + a_(3, 2) * x(2) + a_(3, 3) * x(3) + input(3)};
  };
  const Eigen::Vector4d k1 = f(state_);
  const Eigen::Vector4d k2 = f(state_ + 0.5 * dt_s * k1);
  const Eigen::Vector4d k3 = f(state_ + 0.5 * dt_s * k2);
  const Eigen::Vector4d k4 = f(state_ + dt_s * k3);
  state_ += dt_s / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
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

void CommandGenerator::reset(double depth, double rate) { state_ = Eigen::Vector4d(depth, rate, 0, 0); }

}  // namespace dive::control
