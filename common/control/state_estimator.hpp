#pragma once
// What the L1 law sees of the vehicle (issue 13): the autopilot's choice of state estimate from the
// measurements it receives, configured in autopilot.yaml `estimator:`:
//   none      the measurement itself (the paper's perfect measurements; the default, bit for bit the
//             law without any estimator)
//   low_pass  a first-order low-pass per controller channel (MeasurementFilter: the ad-hoc fix of
//             session 2, kept for comparison and old profiles)
//   kalman    a Kalman filter on the nominal dive-plane model (VehicleEstimator), predicting with the
//             planes the vehicle reports as applied
// Pure: measurement, applied planes and dt in, controller state x = (h ft, theta deg, h' ft/s, Q deg/s) out.
#include <optional>
#include <string>

#include "control/l1_autopilot.hpp"
#include "control/measurement_filter.hpp"
#include "control/vehicle_estimator.hpp"
#include "model/dive_plane_model.hpp"

namespace dive::control {

enum class EstimatorKind { None, LowPass, Kalman };

// "none" | "low_pass" | "kalman" (the config file's spelling).
const char* to_string(EstimatorKind k);

struct StateEstimatorParams {
  EstimatorKind kind = EstimatorKind::None;
  MeasurementFilterParams low_pass;  // kind low_pass
  VehicleEstimatorParams kalman;     // kind kalman

  [[nodiscard]] std::string validate() const;  // empty when valid (only the chosen kind is checked)
};

// Controller measurement x = (h ft, theta deg, h' ft/s, Q deg/s) from a plant state.
Vector4 controller_state(const model::PlantState& s, double speed_ftps);

class StateEstimator {
 public:
  // nominal: the model a Kalman estimator is built from (plant.yaml's plant, the one the law's design
  // matrix is scaled from); speed_ftps: the vehicle's forward speed U.
  StateEstimator(const StateEstimatorParams& p, const model::DivePlaneModel& nominal, double speed_ftps);

  // Forgets the past and starts at `measured` (a first sample, a restarted plant, a gap).
  Vector4 restart(const model::PlantState& measured);
  // The estimate after dt_s with `applied` held over it, corrected by `measured`. Missed samples
  // (sensor dropouts) are simply a longer dt: the model predicts across them.
  Vector4 step(const model::PlantState& measured, const model::PlaneAngles& applied, double dt_s);
  // A repeated sample (no time passed): the estimate stands. A Kalman filter must not take one
  // measurement twice; without an estimator the law sees what it is sent, as before.
  Vector4 repeat(const model::PlantState& measured);

  [[nodiscard]] EstimatorKind kind() const { return kind_; }
  // The Kalman filter, when kind is kalman (for tests and diagnostics).
  [[nodiscard]] const VehicleEstimator* kalman() const { return kalman_ ? &*kalman_ : nullptr; }

 private:
  EstimatorKind kind_;
  double speed_ftps_;
  MeasurementFilter low_pass_;
  std::optional<VehicleEstimator> kalman_;
};

}  // namespace dive::control
