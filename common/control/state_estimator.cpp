#include "control/state_estimator.hpp"

#include <cmath>

#include "model/sin_cos.hpp"
#include "model/units.hpp"

namespace dive::control {

using model::kDegPerRad;

const char* to_string(EstimatorKind k) {
  switch (k) {
    case EstimatorKind::None: return "none";
    case EstimatorKind::LowPass: return "low_pass";
    case EstimatorKind::Kalman: return "kalman";
  }
  return "?";
}

Vector4 controller_state(const model::PlantState& s, double speed_ftps) {
  const model::SinCos pitch = model::sin_cos(s.pitch_rad);
  const double depth_rate = s.heave_ftps * pitch.cos - speed_ftps * pitch.sin;
  return {s.depth_ft, s.pitch_rad * kDegPerRad, depth_rate, s.pitch_rate_radps * kDegPerRad};
}

std::string StateEstimatorParams::validate() const {
  switch (kind) {
    case EstimatorKind::None: return {};
    case EstimatorKind::LowPass: {
      const Vector4 taus = low_pass.taus();
      if (!taus.allFinite() || taus.minCoeff() < 0.0) return "low_pass: every time constant must be >= 0";
      if (!low_pass.enabled()) return "low_pass: every time constant is 0 (that is kind none)";
      return {};
    }
    case EstimatorKind::Kalman:
      if (auto e = kalman.validate(); !e.empty()) return "kalman: " + e;
      return {};
  }
  return "unknown estimator kind";
}

StateEstimator::StateEstimator(const StateEstimatorParams& p, const model::DivePlaneModel& nominal, double speed_ftps)
    : kind_(p.kind), speed_ftps_(speed_ftps), low_pass_(p.low_pass) {
  if (kind_ == EstimatorKind::Kalman) kalman_.emplace(nominal, speed_ftps, p.kalman);
}

Vector4 StateEstimator::restart(const model::PlantState& measured) {
  const Vector4 x = controller_state(measured, speed_ftps_);
  switch (kind_) {
    case EstimatorKind::None: return x;
    case EstimatorKind::LowPass: low_pass_.reset(x); return x;
    case EstimatorKind::Kalman: kalman_->reset(measured); return x;
  }
  return x;
}

Vector4 StateEstimator::step(const model::PlantState& measured, const model::PlaneAngles& applied, double dt_s) {
  switch (kind_) {
    case EstimatorKind::None: return controller_state(measured, speed_ftps_);
    case EstimatorKind::LowPass: return low_pass_.update(controller_state(measured, speed_ftps_), dt_s);
    case EstimatorKind::Kalman: return controller_state(kalman_->update(measured, applied, dt_s), speed_ftps_);
  }
  return controller_state(measured, speed_ftps_);
}

}  // namespace dive::control

namespace dive::control {

Vector4 StateEstimator::repeat(const model::PlantState& measured) {
  switch (kind_) {
    case EstimatorKind::None: return controller_state(measured, speed_ftps_);
    case EstimatorKind::LowPass: return low_pass_.update(controller_state(measured, speed_ftps_), 0.0);
    case EstimatorKind::Kalman: {
      const auto& e = kalman_->filter().state();  // (w, theta, Q, h)
      return controller_state({e(0), e(1), e(2), e(3)}, speed_ftps_);
    }
  }
  return controller_state(measured, speed_ftps_);
}

}  // namespace dive::control
