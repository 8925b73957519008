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
#pragma once

#include <chrono>
#include <optional>

#include "config/config_loader.hpp"
#include "config/watchdog_config.hpp"
#include "control/backup_controller.hpp"
#include "dds/dive_topics.hpp"
#include "dds/reader.hpp"
#include "dds/shutdown.hpp"
#include "dds/waitset.hpp"
#include "dds/writer.hpp"
#include "node/cli_options.hpp"
#include "node/service_config.hpp"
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
  void take_references();
  void adopt_mission_from_ack();
  void resend_mission_if_missing();
  void take_status();
  void on_state(const dive_VehicleState& s, bool nominal);
  [[nodiscard]] supervision::SupervisorInputs inputs(bool operator_resume) const;
  void publish(const supervision::SupervisorDecision& decision);
  void take_planes_now(supervision::Mode mode);
  [[nodiscard]] double seconds_since(Clock::time_point t) const;

  const node::CommonOptions& common_;
  const node::ServiceConfig& svc_;
  model::DivePlaneModel nominal_model_;
  control::BackupController backup_;
  supervision::Supervisor supervisor_;
  supervision::ReferenceModelResponse envelope_;
  model::PlaneAngles safe_;

  dds::QosProfiles qos_;
  dds::Participant participant_;
  dds::Topic<dive_VehicleState> state_topic_;
  dds::Topic<dive_HydroplaneCommand> command_topic_;
  dds::Topic<dive_DepthReference> reference_topic_;
  dds::Topic<dive_AutopilotStatus> status_topic_;
  dds::Topic<dive_SupervisorEvent> event_topic_;
  dds::Topic<dive_OperatorRequest> request_topic_;
  dds::Reader<dive_VehicleState> state_reader_;
  dds::Reader<dive_AutopilotStatus> status_reader_;
  dds::Reader<dive_DepthReference> reference_reader_;
  dds::Reader<dive_OperatorRequest> request_reader_;
  dds::Writer<dive_HydroplaneCommand> standby_writer_;
  dds::Writer<dive_HydroplaneCommand> override_writer_;
  dds::Writer<dive_DepthReference> reference_writer_;  // holds the mission for a restarted autopilot
  dds::Writer<dive_SupervisorEvent> event_writer_;
  dds::WaitSet waitset_;
  dds::ReadCondition state_ready_, status_ready_, reference_ready_, request_ready_;
  dds::ShutdownSignal shutdown_;

  Clock::time_point started_at_ = Clock::now();
  std::optional<Clock::time_point> last_state_at_, last_status_at_, last_resend_;
  std::optional<dive_VehicleState> last_state_;
  std::optional<dive_AutopilotStatus> last_status_;
  std::optional<double> target_ft_;
  std::optional<dive_DepthReference> mission_;
  double envelope_error_m_ = 0.0;
  dive_HydroplaneCommand cmd_{};
  dive_SupervisorEvent event_{};
  std::uint64_t cmd_seq_ = 0, event_seq_ = 0;
  bool override_registered_ = false;
  double last_debug_s_ = -1.0;
};

}  // namespace dive::watchdog
