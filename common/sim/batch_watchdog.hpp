#pragma once
// The watchdog's per-vehicle logic (services/dive-watchdog/watchdog_lane.cpp) without DDS, for batch
// campaigns where the question is the supervision of the control law, not the transport. The same pure
// objects as the lane: Supervisor, BackupController, ReferenceModelResponse, SampleClock. What the lane
// learns from DDS arrives here as plain values, and what DDS alone decides is fixed:
//   - sample ages (state, status) are one plant step: a lockstep plant publishes each state once its
//     command arrived, so nothing is ever late;
//   - the autopilot's writers are alive (liveliness true), it never restarts, vehicle time never resets;
//   - the mission is the target of the autopilot's latest status, as adopt_mission_from_ack() learns it.
// Each cycle is the lane's cycle for one state with the status that preceded it:
//   on_status(status) -> begin_cycle() -> on_state(state) -> end_cycle(),
// and returns the planes the watchdog would write (backup, or SAFE's fixed angles).
// Pure: values and the vehicle's time in, planes and a decision out.
#include <cstdint>
#include <optional>

#include "control/backup_controller.hpp"
#include "control/sample_clock.hpp"
#include "model/dive_plane_model.hpp"
#include "supervision/autopilot_report.hpp"
#include "supervision/reference_model.hpp"
#include "supervision/supervisor.hpp"

namespace dive::sim {

// The fields of dive_AutopilotStatus the watchdog reads (autopilot_lane.cpp fill_status): the lane's own type.
using supervision::AutopilotReport;

// The fields of dive_VehicleState the watchdog reads (node::fill_vehicle_state), with the core's state.
struct VehicleReport {
  std::uint64_t step = 0;
  double time_s = 0.0;            // the vehicle's simulated time
  model::PlantState state;        // ft, rad (node::plant_state_from of the wire's)
  double depth_rate_mps = 0.0;    // h' = w cos(theta) - U sin(theta)
  model::PlaneAngles applied;     // planes applied when the state was taken
};

struct BatchWatchdogParams {
  supervision::SupervisorParams supervisor;
  control::BackupParams backup;
  double envelope_omega_radps = 0.1, envelope_zeta = 1.0;  // the L1 reference model's (autopilot.yaml)
  model::PlaneAngles safe;                                  // services.yaml plant.safe_*_deg (rad)
  control::SampleClockParams clock;                         // services.yaml autopilot.min/max_dt_s
};

class BatchWatchdog {
 public:
  BatchWatchdog(const BatchWatchdogParams& p, const model::DivePlaneModel& nominal_model);

  // One cycle of the lane; `status`: the autopilot's latest status (none before its first), `step_s`: the
  // plant step (the age of both samples). Returns the planes the watchdog writes this step.
  model::PlaneAngles cycle(const std::optional<AutopilotReport>& status, const VehicleReport& state, double step_s);

  [[nodiscard]] supervision::Mode mode() const { return supervisor_.mode(); }
  [[nodiscard]] const supervision::SupervisorDecision& decision() const { return supervisor_.decision(); }
  [[nodiscard]] const supervision::Supervisor& supervisor() const { return supervisor_; }
  [[nodiscard]] double envelope_error_m() const { return envelope_error_m_; }

 private:
  // WatchdogLane::on_state: backup slaved to the vehicle in NOMINAL, envelope on the autopilot's h_r.
  model::PlaneAngles on_state(const VehicleReport& v, bool nominal);
  // WatchdogLane::inputs: the supervisor's inputs, the hand-back gap paired by step.
  supervision::SupervisorInputs inputs(const VehicleReport& v, double step_s);

  BatchWatchdogParams p_;
  control::BackupController backup_;
  supervision::Supervisor supervisor_;
  supervision::ReferenceModelResponse envelope_;
  control::SampleClock clock_;
  std::optional<AutopilotReport> last_status_;
  std::optional<double> target_ft_;
  double envelope_error_m_ = 0.0;
  supervision::HandbackGap gap_;  // the lane's pairing by step
};

}  // namespace dive::sim
