// AutopilotLane: one vehicle of dive-autopilot, i.e. what the single-vehicle node held before issue 12:
// its control::DepthAutopilot (the law), its mission and reject counters, its sequence numbers and the
// command/status samples it answers with (reused, never reallocated). No DDS calls and no clocks: the
// node (autopilot_node.hpp) dispatches samples to it by vehicle_id, passes the wall time in and writes
// command()/status() after on_state() returned true.
// Every sample is checked as docs/wire-validation.md says before it acts: its fields
// (node::invalid_reason), its stamps not ahead of this host's clock beyond the skew bound
// (node::stamp_reason), then its seq (and a state's step) moving forward for its writer and vehicle
// (node::WriterProgress, one per topic: a lane sees one instance, so one key per writer). The order
// matters: a malformed or future-stamped sample is never remembered as a writer's last.
// - DepthReference: validated (wire, the reference gate in reference_gate.hpp); an accepted one becomes
//   the mission (DepthAutopilot::set_target). The watchdog's re-send counts only without a mission. A
//   refused one is echoed in the status like any rejected request (count, reason, request id).
// - SupervisorEvent: outside NOMINAL the law tracks the backup's applied planes (bumpless hand-back).
// - VehicleState: validated, converted by the one wire adapter (node/wire.hpp) and answered with a
//   HydroplaneCommand carrying the state's step (lockstep) and an AutopilotStatus. A restarted plant is
//   a new writer: its seq and step start again and its time going back is TIME_RESET, not a refusal.
// Log lines name the vehicle ("[sub7] ...") when the process serves more than one.
#pragma once

#include <cstdint>
#include <string>

#include "config/config_loader.hpp"
#include "control/depth_autopilot.hpp"
#include "dds/dive_topics.hpp"
#include "node/service_config.hpp"
#include "node/wire.hpp"
#include "node/writer_progress.hpp"

namespace dive::autopilot {

// The DepthAutopilot dive-autopilot runs for a configuration: the law of sim.yaml / autopilot.yaml
// and the services.yaml dt policy. Shared with the tests that drive a lane without DDS.
control::DepthAutopilot make_depth_autopilot(const sim::SimConfig& sim_cfg, const node::AutopilotServiceParams& svc);

// Who wrote a sample, as the reader reports it (SampleInfo publication_handle and instance_handle):
// the key of node::WriterProgress. A restarted process is a new writer, so a new key.
struct SampleOrigin {
  std::uint64_t writer = 0;
  std::uint64_t instance = 0;
};

class AutopilotLane {
 public:
  AutopilotLane(const std::string& vehicle_id, const std::string& source_id, control::DepthAutopilot law,
                const node::AutopilotServiceParams& svc, node::WireLimits wire_limits, node::StampLimits stamp_limits,
                bool name_in_logs);

  [[nodiscard]] const std::string& vehicle_id() const noexcept { return vehicle_id_; }
  // now_ns: this host's wall clock (ns since the epoch), what the stamps are held to.
  void on_reference(const dive_DepthReference& r, std::int64_t now_ns, SampleOrigin from);
  // A request the node refused before the lane saw it (its writer's grant is not for this vehicle): counted
  // and echoed like any rejected request.
  void refuse_reference(const dive_DepthReference& r, const std::string& why);
  void on_mode(const dive_SupervisorEvent& e, std::int64_t now_ns, SampleOrigin from);
  // True when the state was answered: command() and status() then hold the answer, stamped now_ns.
  bool on_state(const dive_VehicleState& s, std::int64_t now_ns, SampleOrigin from);
  [[nodiscard]] const dive_HydroplaneCommand& command() const noexcept { return cmd_; }
  [[nodiscard]] const dive_AutopilotStatus& status() const noexcept { return st_; }
  // Whether the process runs with DDS Security: published in every status, so an insecure stack shows on the wire.
  void set_secured(bool secured) noexcept { st_.secured = secured; }
  // Each writer numbers only the samples it wrote (seq 1, 2, ...): the node reports each successful write,
  // so a failed one leaves no gap a recorder would count as lost.
  void command_written() noexcept { ++commands_written_; }
  void status_written() noexcept { ++statuses_written_; }

  [[nodiscard]] std::uint32_t rejected() const noexcept { return rejected_; }
  [[nodiscard]] std::uint64_t invalid_samples() const noexcept { return invalid_samples_; }
  // "[sub7] " when the process serves several vehicles, "" alone: the prefix of this lane's log lines.
  [[nodiscard]] const std::string& log_prefix() const noexcept { return log_prefix_; }

 private:
  void count_invalid(const char* topic, const std::string& why);
  // "" when the sample's fields, stamps and progress pass (in that order), else why not.
  std::string reference_refusal(const dive_DepthReference& r, std::int64_t now_ns, SampleOrigin from);
  void fill_status(const dive_VehicleState& s);

  std::string vehicle_id_, log_prefix_;
  node::AutopilotServiceParams svc_;
  control::DepthAutopilot autopilot_;
  node::WireLimits wire_limits_;
  node::StampLimits stamp_limits_;
  node::WriterProgress reference_progress_, event_progress_, state_progress_;

  bool has_mission_ = false;  // a request accepted since start (the target before it is "hold depth")
  std::uint32_t rejected_ = 0;
  std::uint64_t last_request_id_ = 0, rejected_request_id_ = 0;
  std::string last_reject_;
  std::uint64_t commands_written_ = 0, statuses_written_ = 0, invalid_samples_ = 0;
  dive_HydroplaneCommand cmd_{};
  dive_AutopilotStatus st_{};
};

}  // namespace dive::autopilot
