#pragma once
// The autopilot's estimate of the vehicle's state from noisy measurements (issue 13): a Kalman filter on
// the nominal dive-plane model linearised about rest, instead of a per-channel low-pass with time
// constants of its own. State (w ft/s, theta rad, Q rad/s, h ft), input the applied planes (rad):
//   (w', Q') = A_free (w, theta, Q) + B0 planes   (DivePlaneModel::linearised_free_dynamics, input_matrix_rad)
//   theta' = Q,  h' = w - U0 theta                 (h' = w cos theta - U0 sin theta at small angles)
// Every channel is measured (depth gauge, AHRS pitch and rate, DVL heave), each with its sensor's noise.
// The process noise stands for what the nominal model leaves out: the sea, the uncertainty (au) and the
// unmodelled nonlinearities, as white accelerations on heave and pitch.
// Pure: measurement, applied planes and dt in, estimate out.
#include <string>

#include "control/kalman_filter.hpp"
#include "model/dive_plane_model.hpp"

namespace dive::control {

struct VehicleEstimatorParams {
  // White acceleration densities: (ft/s^2)^2 / Hz on heave, (rad/s^2)^2 / Hz on pitch.
  double heave_accel_density = 0.0;
  double pitch_accel_density = 0.0;
  // The sensors' standard deviations (model::SensorParams' units); each must be > 0.
  double depth_noise_std_ft = 0.0;
  double pitch_noise_std_rad = 0.0;
  double heave_noise_std_ftps = 0.0;
  double pitch_rate_noise_std_radps = 0.0;

  [[nodiscard]] std::string validate() const;  // empty when valid
};

class VehicleEstimator {
 public:
  using Filter = KalmanFilter<4, 2, 4>;

  VehicleEstimator(const model::DivePlaneModel& nominal, double speed_ftps, const VehicleEstimatorParams& p);

  // Starts at `measured` with the sensors' variances as its uncertainty.
  void reset(const model::PlantState& measured);
  // The estimate after dt_s with `applied` held over it, corrected by `measured` (first call: reset).
  model::PlantState update(const model::PlantState& measured, const model::PlaneAngles& applied, double dt_s);

  [[nodiscard]] const Filter& filter() const { return filter_; }

 private:
  Filter filter_;
  Filter::StateMatrix initial_covariance_;
};

}  // namespace dive::control
