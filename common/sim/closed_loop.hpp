#pragma once
// Closed-loop runner: plant + command generator + L1 autopilot stepped at a fixed sample time,
// no DDS, no clock. Used by dive-sim, the tests and the benchmarks.
#include <functional>
#include <optional>

#include "control/measurement_filter.hpp"
#include "control/command_generator.hpp"
#include "control/l1_autopilot.hpp"
#include "model/disturbance.hpp"
#include "model/dive_plane_model.hpp"
#include "sim/metrics.hpp"

namespace dive::sim {

struct ScenarioParams {
  double initial_depth_ft = 0.0;   // the paper starts at rest at the surface reference, x(0) = 0
  double target_depth_ft = 10.0;
  double uncertainty_au = 1.6;   // B0m = au * B0 (the controller's design matrix)
  double duration_s = 300.0;
  double sample_time_s = 0.001;  // plant step = control sample period
  double settling_band = 0.02;
  double settle_hold_s = 20.0;   // converged if inside the band for this long at the end
  double divergence_pitch_deg = 45.0;  // a run is aborted as diverged beyond this pitch
};

struct SimConfig {
  model::PlantParams plant;
  model::DisturbanceParams disturbance;
  control::L1Params autopilot;
  control::CommandGeneratorParams command;
  control::MeasurementFilterParams measurement_filter;  // dive-autopilot only (the batch runs are noise-free)
  ScenarioParams scenario;
};

struct SimSample {
  double time_s;
  model::PlantState state;
  double reference_ft;
  control::Vector2 command_deg;
  const control::L1Status* status;
};

struct SimResult {
  ManoeuvreMetrics metrics;
  long steps = 0;
};

// Controller measurement x = (h ft, theta deg, h' ft/s, Q deg/s) from the plant state.
control::Vector4 controller_state(const model::PlantState& s, double speed_ftps);
// The design matrix B0m = au * B0 in controller units for a plant.
Eigen::Matrix2d design_input_matrix(const model::DivePlaneModel& plant, double au);

// Runs one scenario; `observer` (optional) sees every sample (for CSV output).
SimResult run_scenario(const SimConfig& cfg, const std::function<void(const SimSample&)>& observer = {});

}  // namespace dive::sim
