#pragma once
// Hydroplane actuator: saturation at +-limit and an optional rate limit. Pure, dt passed in.
#include <algorithm>
#include <cmath>

#include "model/dive_plane_model.hpp"

namespace dive::model {

class PlaneActuator {
 public:
  PlaneActuator(double limit_rad, double rate_limit_radps) : limit_(limit_rad), rate_(rate_limit_radps) {}

  // Moves the planes toward the (finite) command over dt_s; non-finite commands are the caller's to reject.
  PlaneAngles apply(const PlaneAngles& command, double dt_s) {
    angles_.bow_rad = move(angles_.bow_rad, command.bow_rad, dt_s);
    angles_.stern_rad = move(angles_.stern_rad, command.stern_rad, dt_s);
    return angles_;
  }
  [[nodiscard]] const PlaneAngles& angles() const { return angles_; }

 private:
  double move(double current, double target, double dt_s) const {
    target = std::clamp(target, -limit_, limit_);
    if (rate_ <= 0.0) return target;
    const double max_step = rate_ * dt_s;
    return current + std::clamp(target - current, -max_step, max_step);
  }
  double limit_, rate_;
  PlaneAngles angles_{};
};

}  // namespace dive::model
