#pragma once
// Fourth-order depth command generator, paper eq (33):
// (s^2 + 2 zeta1 w1 s + w1^2)(s^2 + 2 zeta2 w2 s + w2^2) hr = w1^2 w2^2 h*, zero initial conditions.
#include <Eigen/Dense>
#include <string>

namespace dive::control {

struct CommandGeneratorParams {
  double omega1_radps = 0.1, zeta1 = 1.0;
  double omega2_radps = 0.1, zeta2 = 1.0;
  [[nodiscard]] std::string validate() const;
};

class CommandGenerator {
 public:
  explicit CommandGenerator(const CommandGeneratorParams& p);
  // Advances by dt_s with the target held; returns the reference depth hr at the end of the step.
  double step(double target, double dt_s);
  [[nodiscard]] double reference() const { return state_(0); }
  [[nodiscard]] double reference_rate() const { return state_(1); }
  // Restarts at `depth` moving at `rate` (bumpless start from the vehicle's current motion).
  void reset(double depth, double rate = 0.0);

 private:
  Eigen::Matrix4d a_;  // companion form of the 4th-order filter, state (hr, hr', hr'', hr''')
  double gain_;
  Eigen::Vector4d state_ = Eigen::Vector4d::Zero();
};

}  // namespace dive::control
