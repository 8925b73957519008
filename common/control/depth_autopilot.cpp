#include "control/depth_autopilot.hpp"

#include <algorithm>
#include <cmath>

#include "model/units.hpp"

namespace dive::control {

using model::kRadPerDeg;

model::PlaneAngles planes_from_deg(const Vector2& command_deg) {
  return {command_deg(0) * kRadPerDeg, command_deg(1) * kRadPerDeg};
}

namespace {
constexpr Eigen::Index kGeneratorStates = 4, kReferenceModelStates = 2;
using Matrix6 = Eigen::Matrix<double, kGeneratorStates + kReferenceModelStates, kGeneratorStates + kReferenceModelStates>;
using Vector6 = Eigen::Matrix<double, kGeneratorStates + kReferenceModelStates, 1>;

// The command generator's output hr driving the law's depth reference model
// h'' = -2 zeta w h' - w^2 (h - hr), in error coordinates (the target is the origin).
Matrix6 generator_then_reference_model(const Eigen::Matrix4d& generator, const L1Params& law) {
  const double w = law.omega1_radps, zeta = law.zeta1;
  Matrix6 a = Matrix6::Zero();
  a.topLeftCorner<kGeneratorStates, kGeneratorStates>() = generator;
  a(4, 5) = 1.0;
  a(5, 0) = w * w;
  a(5, 4) = -w * w;
  a(5, 5) = -2.0 * zeta * w;
  return a;
}
Eigen::RowVectorXd depth_of_reference_model() {
  Eigen::RowVectorXd c = Eigen::RowVectorXd::Zero(kGeneratorStates + kReferenceModelStates);
  c(kGeneratorStates) = 1.0;
  return c;
}
}  // namespace

DepthAutopilot::DepthAutopilot(const DepthAutopilotParams& p, const Eigen::Matrix2d& design_input_deg)
    : p_(p), law_(p.law, design_input_deg), generator_(p.command), estimator_(p.estimator, model::DivePlaneModel(p.nominal_plant), p.speed_ftps),
      clock_(p.clock), landing_(generator_then_reference_model(generator_.matrix(), p.law), depth_of_reference_model()) {}

void DepthAutopilot::set_target(double target_ft, double max_rate_ftps) {
  target_ft_ = target_ft;
  generator_.set_max_rate(max_rate_ftps);
  if (last_x_) law_.move_depth_origin((*last_x_)(0), *last_x_);
}

void DepthAutopilot::initialise(const Vector4& x, const model::PlaneAngles& applied) {
  law_.reset(x);
  law_.set_command(Vector2(applied.bow_rad, applied.stern_rad) / kRadPerDeg);
  if (!target_ft_) target_ft_ = x(0);
  restart_reference(x, 1.0);
}

void DepthAutopilot::track_applied(bool tracking) {
  if (tracking_ && !tracking) since_handback_s_ = 0.0;
  if (tracking) since_handback_s_.reset();
  tracking_ = tracking;
}

bool DepthAutopilot::restart_reference(const Vector4& x, double landing_weight, Untouched untouched) {
  const double depth_ft = x(0), rate_ftps = x(2), target_ft = *target_ft_;
  const double preferred_ft = depth_ft + 2.0 * p_.law.zeta1 * rate_ftps / p_.law.omega1_radps;
  if (landing_weight <= 0.0) {
    generator_.reset(preferred_ft, rate_ftps);
    return false;
  }
  Vector6 start;
  start << 0.0, rate_ftps, 0.0, 0.0, depth_ft - target_ft, rate_ftps;
  constexpr Eigen::Index kReferenceDepth = 0;
  const double preferred_offset_ft = preferred_ft - target_ft;
  const double offset_ft = landing_.solve(start, kReferenceDepth, preferred_offset_ft, p_.command.landing_tolerance_ft);
  // The preferred value itself when it lands (no round trip through the offset: bit-identical).
  if (offset_ft == preferred_offset_ft) {
    if (untouched == Untouched::Never) generator_.reset(preferred_ft, rate_ftps);
    return false;
  }
  const double weight = std::min(landing_weight, 1.0);
  generator_.reset(target_ft + preferred_offset_ft + weight * (offset_ft - preferred_offset_ft), rate_ftps);
  return true;
}

DepthAutopilot::Output DepthAutopilot::update(const Sample& sample) {
  const SampleClock::Tick tick = clock_.observe(sample.time_s);
  using Verdict = SampleClock::Verdict;
  // A first sample, a restarted plant or a gap: the estimator's memory is of another time (or none), so
  // it restarts at the measurement. A step advances it over dt with the planes the vehicle reports as
  // applied over that step (the law's command, or the backup's, or the safe planes: whatever moved it).
  // A repeat is the last sample again (StateEstimator::repeat).
  Vector4 x;
  if (tick.verdict == Verdict::First || tick.verdict == Verdict::Reset || tick.verdict == Verdict::Gap)
    x = estimator_.restart(sample.state);
  else if (tick.verdict == Verdict::Step)
    x = estimator_.step(sample.state, sample.applied, tick.dt_s);
  else
    x = estimator_.repeat(sample.state);
  double reference_ft = generator_.reference();
  if (tick.verdict == Verdict::First || tick.verdict == Verdict::Reset) {
    initialise(x, sample.applied);
    reference_ft = generator_.reference();
  } else if (tick.verdict == Verdict::Step) {
    if (tracking_) {
      law_.set_command(Vector2(sample.applied.bow_rad, sample.applied.stern_rad) / kRadPerDeg);
      // The law agrees with the planes it is handed, and takes them over on a course to the target.
      restart_reference(x, 0.0);
    } else if (since_handback_s_) {
      // Only a course that needs braking is ramped in; one that lands as it is flies on untouched (the
      // generator is not slaved to the vehicle any longer than the hand-back needs).
      *since_handback_s_ += tick.dt_s;
      const bool braked =
          restart_reference(x, *since_handback_s_ / p_.command.handback_landing_s, Untouched::IfItLands);
      if (!braked || *since_handback_s_ >= p_.command.handback_landing_s) since_handback_s_.reset();
    }
    reference_ft = generator_.reference();
    // The generator steps first: it needs nothing of the law, so its serial RK4 overlaps the law's in
    // the CPU instead of waiting behind it (the law still gets the reference of the sample's start).
    generator_.step(*target_ft_, tick.dt_s);
    law_.update(x, Vector2(reference_ft, 0.0), tick.dt_s);
  }
  last_x_ = x;
  const Vector2 command_deg = law_.command_deg();
  return {tick, command_deg, planes_from_deg(command_deg), reference_ft};
}

}  // namespace dive::control
