#include "control/vehicle_estimator.hpp"

#include <cmath>

namespace dive::control {

namespace {

constexpr int kHeave = 0, kPitch = 1, kPitchRate = 2, kDepth = 3;

VehicleEstimator::Filter::Model vehicle_model(const model::DivePlaneModel& nominal, double speed_ftps,
                                              const VehicleEstimatorParams& p) {
  VehicleEstimator::Filter::Model m;
  const Eigen::Matrix3d free = nominal.linearised_free_dynamics();  // rows w', theta', Q' over (w, theta, Q)
  m.a.setZero();
  m.a.topLeftCorner<3, 3>() = free;
  m.a(kDepth, kHeave) = 1.0;
  m.a(kDepth, kPitch) = -speed_ftps;
  const Eigen::Matrix2d b0 = nominal.input_matrix_rad();  // rows w', Q'
  m.b.setZero();
  m.b.row(kHeave) = b0.row(0);
  m.b.row(kPitchRate) = b0.row(1);
  m.c.setIdentity();
  m.process_noise_density.setZero();
  m.process_noise_density(kHeave, kHeave) = p.heave_accel_density;
  m.process_noise_density(kPitchRate, kPitchRate) = p.pitch_accel_density;
  m.measurement_noise = Eigen::Vector4d(std::pow(p.heave_noise_std_ftps, 2), std::pow(p.pitch_noise_std_rad, 2),
                                        std::pow(p.pitch_rate_noise_std_radps, 2), std::pow(p.depth_noise_std_ft, 2))
                            .asDiagonal();
  return m;
}

Eigen::Vector4d to_vector(const model::PlantState& s) {
  return {s.heave_ftps, s.pitch_rad, s.pitch_rate_radps, s.depth_ft};
}

}  // namespace

std::string VehicleEstimatorParams::validate() const {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(depth_noise_std_ft) || !positive(pitch_noise_std_rad) || !positive(heave_noise_std_ftps) ||
      !positive(pitch_rate_noise_std_radps))
    return "every sensor noise standard deviation must be > 0 (a perfect sensor needs no filter)";
  if (!(std::isfinite(heave_accel_density) && heave_accel_density >= 0.0) ||
      !(std::isfinite(pitch_accel_density) && pitch_accel_density >= 0.0))
    return "the process noise densities must be >= 0";
  return {};
}

VehicleEstimator::VehicleEstimator(const model::DivePlaneModel& nominal, double speed_ftps,
                                   const VehicleEstimatorParams& p)
    : filter_(vehicle_model(nominal, speed_ftps, p)), initial_covariance_(vehicle_model(nominal, speed_ftps, p).measurement_noise) {}

void VehicleEstimator::reset(const model::PlantState& measured) {
  filter_.reset(to_vector(measured), initial_covariance_);
}

model::PlantState VehicleEstimator::update(const model::PlantState& measured, const model::PlaneAngles& applied,
                                           double dt_s) {
  if (!filter_.initialised()) reset(measured);
  else filter_.update(to_vector(measured), Eigen::Vector2d(applied.bow_rad, applied.stern_rad), dt_s);
  const auto& x = filter_.state();
  return {x(kHeave), x(kPitch), x(kPitchRate), x(kDepth)};
}

}  // namespace dive::control
