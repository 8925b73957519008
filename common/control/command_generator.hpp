#pragma once
// Fourth-order depth command generator, paper eq (33):
// (s^2 + 2 zeta1 w1 s + w1^2)(s^2 + 2 zeta2 w2 s + w2^2) hr = w1^2 w2^2 h*, zero initial conditions.
// Optional rate limit (DepthReference.max_depth_rate_mps): the filter's peak rate grows with the step
// (0.224 w h* for zeta = 1: 3.4 m/s for a 150 m step at w = 0.1), while the vehicle holds pitch near zero
// and can only heave at a fraction of a metre per second. With a limit the reference cruises at it and
// then decelerates along the filter's own free response; steps whose rate stays below the limit are
// unchanged (the paper's figures), and 0 means no limit.
#include <Eigen/Dense>
#include <string>

#include "model/units.hpp"

namespace dive::control {

struct CommandGeneratorParams {
  double omega1_radps = 0.1, zeta1 = 1.0;
  double omega2_radps = 0.1, zeta2 = 1.0;
  // After a hand-back the reference moves from where it agrees with the backup's planes to where it lands
  // on the target (DepthAutopilot::restart_reference) over this long: a braking change of a few degrees
  // of plane then arrives in steps far below the hand-back gate's bumpless bound.
  double handback_landing_s = 2.0;
  // A restarted or handed-back course may run this far past the target before it is braked (ft): braking
  // a course that crosses by centimetres stops the vehicle short and leaves it creeping in at the
  // generator's pace (handed back 1.23 m short closing at 0.066 m/s: within 0.6 m after 33 s with none,
  // 14 s with 3 cm). 3 cm keeps a surfacing 2 cm inside watchdog.yaml operating_limits.min_depth_m.
  double landing_tolerance_ft = model::ft_from_m(0.03);
  [[nodiscard]] std::string validate() const;
};

class CommandGenerator {
 public:
  explicit CommandGenerator(const CommandGeneratorParams& p);
  // Advances by dt_s with the target held; returns the reference depth hr at the end of the step.
  double step(double target, double dt_s);
  [[nodiscard]] double reference() const { return state_(0); }
  [[nodiscard]] double reference_rate() const { return state_(1); }
  // Restarts at `depth` moving at `rate` (bumpless start from the vehicle's current motion), with the
  // reference accelerating at `acceleration` (a landing_reference.hpp braking) and no jerk.
  void reset(double depth, double rate = 0.0, double acceleration = 0.0);
  // The filter in error coordinates (hr - h*, hr', hr'', hr'''): x' = A x with the target held.
  [[nodiscard]] const Eigen::Matrix4d& matrix() const { return a_; }

  // Largest |hr'| in the reference's units per second; 0 = no limit. Non-finite or negative: no limit
  // is not a safe reading, so callers validate first (the autopilot's reference gate does).
  void set_max_rate(double max_rate_per_s) { max_rate_per_s_ = max_rate_per_s; }
  [[nodiscard]] double max_rate() const { return max_rate_per_s_; }

 private:
  Eigen::Matrix4d a_;  // companion form of the 4th-order filter, state (hr, hr', hr'', hr''')
  double gain_;
  double max_rate_per_s_ = 0.0;
  Eigen::Vector4d state_ = Eigen::Vector4d::Zero();
};

}  // namespace dive::control
