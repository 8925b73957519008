// WatchdogLane: the watchdog of one vehicle. Everything the single-vehicle watchdog held per process
// is held here per vehicle: the backup controller, the Supervisor, the reference-model envelope, the
// sample clock, the rings pairing law and applied planes by step, the mission, the last state and
// status, the sequence numbers and this vehicle's override registration. The node (watchdog_node.hpp)
// owns the DDS entities, shared by every lane, and hands each lane the samples of its vehicle.
// - In NOMINAL the backup's command goes out on the standby writer (ownership strength below the
//   autopilot's), so if the autopilot's writer dies the plant falls to the backup by DDS exclusive
//   ownership even before the watchdog notices.
// - In BACKUP/SAFE it goes out on the override writer, stronger than the autopilot, for this vehicle's
//   instance only; NOMINAL again unregisters that instance alone (other vehicles' instances untouched).
// - Autopilot liveliness is this vehicle's own (not the reader's writer count, which counts every
//   vehicle's autopilots): the liveliness of the writer of its latest status (the node tracks it per
//   writer), and the state of its status instance (NOT_ALIVE no writers or disposed, invalid samples
//   included, should Cyclone report it); alive again on a new valid sample.
// - Hold and recovery timers run on the vehicle's (simulated) time, so lockstep soaks and
//   time-multiplied runs judge the dynamics as in real time; sample ages (deadlines) are the node's
//   awake time (control/awake_clock.hpp). Vehicle time goes through control::SampleClock: a restarted
//   plant (time going back) restarts the supervisor and the backup (TIME_RESET).
// - The mission is the latest request the autopilot accepted (from its status), whoever sent it and
//   whatever its id; it is re-sent only to an autopilot that reports none (node/mission.hpp).
// - Outside NOMINAL the override command is rewritten every wait slice even without new states, so
//   ownership and the writer's lease hold for as long as BACKUP or SAFE lasts.
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>

#include "config/config_loader.hpp"
#include "config/watchdog_config.hpp"
#include "control/backup_controller.hpp"
#include "control/sample_clock.hpp"
#include "dds/dive_topics.hpp"
#include "dds/writer.hpp"
#include "node/service_config.hpp"
#include "node/wire.hpp"
#include "supervision/autopilot_report.hpp"
#include "supervision/reference_model.hpp"
#include "supervision/supervisor.hpp"

namespace dive::watchdog {

// The node's writers, shared by every lane; each lane writes only its own vehicle's instance.
struct LaneWriters {
  const dds::Writer<dive_HydroplaneCommand>& standby;
  const dds::Writer<dive_HydroplaneCommand>& override_command;
  const dds::Writer<dive_DepthReference>& reference;  // holds the mission for a restarted autopilot
  const dds::Writer<dive_SupervisorEvent>& event;
};

// Invalid samples of the whole process (one rate-limited log line for all vehicles).
class InvalidSamples {
 public:
  void count(const char* topic, const std::string& why);
  [[nodiscard]] std::uint64_t total() const { return count_; }

 private:
  std::uint64_t count_ = 0;
};

class WatchdogLane {
 public:
  using Clock = std::chrono::steady_clock;
  // Supervisor update rate without traffic; also how often BACKUP/SAFE rewrite the override.
  static constexpr auto kWaitSlice = std::chrono::milliseconds(20);

  // `log_prefix` starts every log line about this vehicle ("" for a single vehicle, "[sub7] " in a fleet).
  WatchdogLane(std::string vehicle_id, std::string log_prefix, const sim::SimConfig& sim_cfg,
               const model::DivePlaneModel& nominal_model, const node::ServiceConfig& svc,
               const config::WatchdogConfig& wd, const LaneWriters& writers, InvalidSamples& invalid,
               bool sequenced = false);

  [[nodiscard]] const std::string& vehicle_id() const { return vehicle_id_; }
  [[nodiscard]] supervision::Mode mode() const { return supervisor_.mode(); }
  [[nodiscard]] std::uint64_t override_write_failures() const { return override_write_failures_; }

  // Publishes the initial mode (the supervisor's start-up decision).
  void start();
  // Whether the process runs with DDS Security: published in every event, so an insecure stack shows on the wire.
  void set_secured(bool secured) noexcept { event_.secured = secured; }

  // One cycle of the lane, in this order (as the single-vehicle loop did it):
  //   request_resume / on_status*, begin_cycle, on_state*, end_cycle.
  void request_resume() { resume_requested_ = true; }
  // A status sample of this vehicle, valid or not (an invalid one only reports its instance's state).
  // `data` has passed wire validation when valid_data.
  // `publication_handle`: the writer (autopilot process) it came from.
  void on_status(const dive_AutopilotStatus& data, bool valid_data, bool instance_alive,
                 std::uint64_t publication_handle, double awake_s);
  // The writer of this vehicle's latest valid status (0 before the first).
  [[nodiscard]] std::uint64_t status_writer() const { return status_writer_; }
  // The mission from the autopilot's acknowledgement, its re-send, and the mode the states are answered in.
  void begin_cycle();
  // A vehicle state of this vehicle; true when it was answered with a command (heartbeat evidence).
  bool on_state(const dive_VehicleState& s, double awake_s);
  // Holds the planes outside NOMINAL, feeds the supervisor, publishes a transition. `writer_alive`:
  // the liveliness of status_writer() as the node's reader sees it.
  void end_cycle(double awake_s, double since_last_stall_s, bool writer_alive);
  [[nodiscard]] Clock::time_point last_cycle() const { return last_cycle_; }

  // Sequenced lockstep (node::sequenced_lockstep, docs/determinism.md): the verdict for state k is made
  // from state k and the autopilot's status for step k, whatever their arrival order. A state waits in
  // the queue until that status is in, or the autopilot is not expected to answer it (it did not answer
  // the state before), or the status deadline passed (a dead or frozen autopilot: that is the fault);
  // then on_state, end_cycle and the answer (standby when NOMINAL: the plant takes the autopilot's
  // answer; override otherwise). Returns the states answered.
  [[nodiscard]] bool sequenced() const { return sequenced_; }
  void queue_state(const dive_VehicleState& s) { pending_.push_back(s); }
  int process_ready(double awake_s, double since_last_stall_s, bool writer_alive);
  // Sequenced lockstep without a new state: the supervisor runs only when the plant has gone silent
  // for longer than the state timeout (a frozen plant goes SAFE), not on every wait slice.
  [[nodiscard]] bool plant_silent(double awake_s) const;

 private:
  void adopt_mission_from_ack();
  void resend_mission_if_missing();
  // Not const: it pairs statuses with states by step (the rings below) for the hand-back gap.
  [[nodiscard]] supervision::SupervisorInputs inputs(double awake_s, double since_last_stall_s, bool writer_alive);
  void publish(const supervision::SupervisorDecision& decision);
  void take_planes_now(supervision::Mode mode);
  void hold_planes_without_state();
  void write_standby();
  void write_override();
  void restart_on_time_reset();
  [[nodiscard]] bool status_in_for(std::uint64_t step, double awake_s) const;
  void answer();
  [[nodiscard]] static double seconds_since(Clock::time_point t);

  std::string vehicle_id_, log_;
  const node::ServiceConfig& svc_;
  const LaneWriters& writers_;
  InvalidSamples& invalid_;
  control::BackupController backup_;
  supervision::Supervisor supervisor_;
  supervision::ReferenceModelResponse envelope_;
  model::PlaneAngles safe_;
  node::WireLimits wire_limits_{0.0};  // set from sim.yaml's plane limit in the constructor
  double status_deadline_s_;

  control::SampleClock clock_;
  std::optional<Clock::time_point> last_resend_, last_override_write_;
  Clock::time_point last_cycle_{};
  std::optional<double> last_state_at_s_, last_status_at_s_;  // on the node's awake clock
  bool autopilot_instance_alive_ = false;  // this vehicle's status instance: has a live writer
  std::uint64_t status_writer_ = 0;
  bool resume_requested_ = false;          // an operator resume arrived this cycle
  bool nominal_this_cycle_ = false;        // the mode states are answered in (begin_cycle)
  std::optional<std::string> time_reset_detail_;  // set by on_state, acted on at once
  std::optional<dive_VehicleState> last_state_;
  std::optional<dive_AutopilotStatus> last_status_;
  supervision::HandbackGap gap_;  // inputs(): the hand-back gap, paired by step
  std::optional<double> target_ft_;
  std::optional<dive_DepthReference> mission_;
  double envelope_error_m_ = 0.0;
  dive_HydroplaneCommand cmd_{};
  dive_SupervisorEvent event_{};
  // Samples each writer wrote: the next one's seq is one more (write_standby, write_override, publish).
  std::uint64_t standby_written_ = 0, override_written_ = 0, events_written_ = 0, references_written_ = 0;
  std::uint64_t override_write_failures_ = 0;
  bool has_command_ = false;  // on_state computed a command: there is something to hold the planes with
  bool override_registered_ = false;
  double last_debug_s_ = -1.0;
  bool sequenced_;
  double state_timeout_s_;
  std::deque<dive_VehicleState> pending_;            // sequenced: states waiting for their status
  std::optional<std::uint64_t> last_answered_step_;  // sequenced: the last state answered
  model::PlaneAngles backup_planes_{};               // the backup's answer to the last state
};

}  // namespace dive::watchdog
