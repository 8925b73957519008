#pragma once
// Closed-loop runner: the World stepped at a fixed sample time, one DepthAutopilot answering each
// sample -- the same two objects dive-plant and dive-autopilot run over DDS. No DDS, no clock.
// Used by dive-sim, the tests and the benchmarks. SimConfig::controller = lqr flies the watchdog's
// fixed-gain BackupController alone instead, on the same World and target (dive-sim robustness).
#include <functional>
#include <optional>

#include "control/backup_controller.hpp"
#include "control/depth_autopilot.hpp"
#include "model/disturbance.hpp"
#include "model/dive_plane_model.hpp"
#include "model/environment.hpp"
#include "sim/metrics.hpp"

namespace dive::sim {

struct ScenarioParams {
  double initial_depth_ft = 0.0;   // the paper starts at rest at the surface reference, x(0) = 0
  double target_depth_ft = 10.0;
  double uncertainty_au = 1.6;   // B0m = au * B0 (the controller's design matrix)
  double duration_s = 300.0;
  double sample_time_s = 0.001;  // plant step = control sample period
  double max_depth_rate_ftps = 0.0;  // reference rate limit (0 = none, the paper's generator)
  double settling_band = 0.02;
  double settle_hold_s = 20.0;   // converged if inside the band for this long at the end
  double divergence_pitch_deg = 45.0;  // a run is aborted as diverged beyond this pitch
};

// Which law flies the planes: the L1 DepthAutopilot (the paper's, the default) or the LQR backup alone.
enum class Controller { l1, lqr };

struct SimConfig {
  model::PlantParams plant;
  model::DisturbanceParams disturbance;
  control::L1Params autopilot;
  control::CommandGeneratorParams command;
  control::StateEstimatorParams estimator;  // none (the default; the paper's runs are noise-free)
  ScenarioParams scenario;
  model::SensorParams sensor;           // default: perfect measurements (the paper's)
  Controller controller = Controller::l1;
  control::BackupParams backup;         // the LQR, when controller = lqr (its `reference` is its generator)
};

struct SimSample {
  double time_s;
  model::PlantState state;
  double reference_ft;
  control::Vector2 command_deg;
  model::PlaneAngles command;  // the same in rad, as the planes take it
  const control::L1Status* status;  // the L1 law's; nullptr when the LQR flies
  model::PlaneAngles applied;  // the planes the actuator holds at this sample (rad)
};

struct SimResult {
  ManoeuvreMetrics metrics;
  long steps = 0;
};

// Controller measurement x = (h ft, theta deg, h' ft/s, Q deg/s) from the plant state.
using control::controller_state;
// The design matrix B0m = au * B0 in controller units for a plant.
Eigen::Matrix2d design_input_matrix(const model::DivePlaneModel& plant, double au);
// The DepthAutopilot of a configuration (the law, generator, filter and vehicle speed of `cfg`).
control::DepthAutopilotParams depth_autopilot_params(const SimConfig& cfg, const control::SampleClockParams& clock);

// What the autopilot receives of a measured state: identity in the batch runs; a test that compares
// with a DDS run passes the state through the wire adapters (node/wire.hpp) so rounding is the same.
using MeasurementChannel = std::function<model::PlantState(const model::PlantState&)>;

// Runs one scenario; `observer` (optional) sees every sample (for CSV output). The autopilot answers
// sample k (time k * dt) as dive-autopilot answers the plant's state k: the first sample initialises
// it (the planes stay where they are for one step), each later one integrates over dt.
SimResult run_scenario(const SimConfig& cfg, const std::function<void(const SimSample&)>& observer = {},
                       const MeasurementChannel& channel = {});

}  // namespace dive::sim
