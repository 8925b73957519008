// WatchdogNode: the DDS edge of the watchdog. Reads vehicle state, autopilot status, references and
// operator requests; runs the backup controller on every state; feeds the pure Supervisor; publishes
// the backup's commands (standby or override writer) and every mode change.
// - In NOMINAL the backup's command goes out on a standby writer (ownership strength below the
//   autopilot's), so if the autopilot's writer dies the plant falls to the backup by DDS exclusive
//   ownership even before the watchdog notices.
// - In BACKUP/SAFE it goes out on an override writer stronger than the autopilot: a live but
//   diverging or restarted autopilot cannot drive until the supervisor hands the planes back.
// - Hold and recovery timers run on the vehicle's (simulated) time, so lockstep soaks and
//   time-multiplied runs judge the dynamics as in real time; sample ages (deadlines) are wall time.
//   Vehicle time goes through control::SampleClock: a restarted plant (time going back) restarts the
//   supervisor and the backup (TIME_RESET), and the timers run on a timeline that never goes back.
// - The mission is the latest request the autopilot accepted (from its status), whoever sent it and
//   whatever its id; it is re-sent only to an autopilot that reports none (node/mission.hpp).
// - Outside NOMINAL the override command is rewritten every wait slice even without new states, so
//   ownership and the writer's lease hold for as long as BACKUP or SAFE lasts.
#pragma once

#include <array>
#include <chrono>
#include <optional>

#include "config/config_loader.hpp"
#include "config/watchdog_config.hpp"
#include "control/awake_clock.hpp"
#include "control/backup_controller.hpp"
#include "control/sample_clock.hpp"
#include "dds/dive_topics.hpp"
#include "dds/reader.hpp"
#include "dds/shutdown.hpp"
#include "dds/waitset.hpp"
#include "dds/writer.hpp"
#include "node/cli_options.hpp"
#include "node/service_config.hpp"
#include "node/vehicle_dds.hpp"
#include "node/wire.hpp"
#include "supervision/reference_model.hpp"
#include "supervision/supervisor.hpp"

namespace dive::watchdog {

class WatchdogNode {
 public:
  WatchdogNode(const node::CommonOptions& common, const sim::SimConfig& sim_cfg, const node::ServiceConfig& svc,
               const config::WatchdogConfig& wd);
  // Runs until SIGINT/SIGTERM.
  void run();

 private:
  using Clock = std::chrono::steady_clock;

  bool take_operator_resume();
  void adopt_mission_from_ack();
  void resend_mission_if_missing();
  void take_status();
  void on_state(const dive_VehicleState& s, bool nominal);
  // Not const: it pairs statuses with states by step (the rings below) for the hand-back gap.
  [[nodiscard]] supervision::SupervisorInputs inputs(bool operator_resume);
  void publish(const supervision::SupervisorDecision& decision);
  void take_planes_now(supervision::Mode mode);
  void hold_planes_without_state();
  void write_override();
  void restart_on_time_reset();
  [[nodiscard]] double seconds_since(Clock::time_point t) const;
  double awake_now_s();

  const node::CommonOptions& common_;
  const node::ServiceConfig& svc_;
  model::DivePlaneModel nominal_model_;
  control::BackupController backup_;
  supervision::Supervisor supervisor_;
  supervision::ReferenceModelResponse envelope_;
  model::PlaneAngles safe_;

  node::VehicleDds dds_;
  dds::Topic<dive_OperatorRequest> request_topic_;  // the watchdog's alone: operator resume requests
  dds::Reader<dive_VehicleState> state_reader_;
  dds::Reader<dive_AutopilotStatus> status_reader_;
  dds::Reader<dive_OperatorRequest> request_reader_;
  dds::Writer<dive_HydroplaneCommand> standby_writer_;
  dds::Writer<dive_HydroplaneCommand> override_writer_;
  dds::Writer<dive_DepthReference> reference_writer_;  // holds the mission for a restarted autopilot
  dds::Writer<dive_SupervisorEvent> event_writer_;
  dds::WaitSet waitset_;
  dds::ReadCondition state_ready_, status_ready_, request_ready_;
  dds::ShutdownSignal shutdown_;

  Clock::time_point started_at_ = Clock::now();
  std::optional<Clock::time_point> last_resend_, last_override_write_;
  std::optional<double> last_state_at_s_, last_status_at_s_;     // on awake_
  control::SampleClock clock_;
  control::AwakeClock awake_;  // ages are judged on the time this watchdog ran
  double status_deadline_s_;
  node::Heartbeat heartbeat_;  // renewed on every state answered: a frozen or state-blind watchdog goes stale
  std::optional<std::string> time_reset_detail_;  // set by on_state, acted on by run()
  std::optional<dive_VehicleState> last_state_;
  std::optional<dive_AutopilotStatus> last_status_;
  // inputs(): planes by step, so the hand-back gap compares the law's answer to state s with the planes
  // applied in state s (status.step == state.step), never samples of different steps.
  struct PlanesAtStep {
    std::uint64_t step = 0;
    double bow_rad = 0.0, stern_rad = 0.0;
  };
  static constexpr std::size_t kGapRingSize = 64;  // > the states that can arrive between two pairings
  std::array<std::optional<PlanesAtStep>, kGapRingSize> applied_by_step_{}, law_by_step_{};
  double command_gap_rad_ = 0.0;  // of the newest paired step
  std::optional<double> target_ft_;
  std::optional<dive_DepthReference> mission_;
  double envelope_error_m_ = 0.0;
  dive_HydroplaneCommand cmd_{};
  dive_SupervisorEvent event_{};
  std::uint64_t cmd_seq_ = 0, event_seq_ = 0, override_write_failures_ = 0, take_errors_ = 0;
  bool override_registered_ = false;
  double last_debug_s_ = -1.0;
  // Wire validation (node/wire.hpp): a sample failing it is dropped, counted and logged (rate-limited).
  node::WireLimits wire_limits_{0.0};  // set from sim.yaml's plane limit in the constructor
  std::uint64_t invalid_samples_ = 0;
  void count_invalid(const char* topic, const std::string& why);
};

}  // namespace dive::watchdog
