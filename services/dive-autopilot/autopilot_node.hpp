// AutopilotNode: the DDS edge of dive-autopilot. The law is control::DepthAutopilot (pure, the same
// object dive-sim flies); this class only moves samples:
// - DepthReference: validated (wire, vehicle, the reference gate in reference_gate.hpp); an accepted
//   one becomes the mission (DepthAutopilot::set_target). The watchdog's re-send counts only for an
//   autopilot without a mission (node/mission.hpp).
// - SupervisorEvent: outside NOMINAL the law tracks the backup's applied planes (bumpless hand-back).
// - VehicleState: validated, converted by the one wire adapter (node/wire.hpp), answered with a
//   HydroplaneCommand carrying the state's step (lockstep) and an AutopilotStatus.
// A failed write is counted and logged rate-limited, never fatal: the next state is answered again.
#pragma once

#include <cstdint>
#include <string>

#include "config/config_loader.hpp"
#include "control/depth_autopilot.hpp"
#include "dds/dive_topics.hpp"
#include "dds/reader.hpp"
#include "dds/shutdown.hpp"
#include "dds/waitset.hpp"
#include "dds/writer.hpp"
#include "node/cli_options.hpp"
#include "node/heartbeat.hpp"
#include "node/service_config.hpp"
#include "node/vehicle_dds.hpp"
#include "node/wire.hpp"

namespace dive::autopilot {

// The DepthAutopilot dive-autopilot runs for a configuration: the law of sim.yaml / autopilot.yaml
// and the services.yaml dt policy. Shared with the test that flies the same case in batch.
control::DepthAutopilot make_depth_autopilot(const sim::SimConfig& sim_cfg, const node::AutopilotServiceParams& svc);

class AutopilotNode {
 public:
  AutopilotNode(const node::CommonOptions& common, const std::string& source_id, const sim::SimConfig& sim_cfg,
                const node::AutopilotServiceParams& svc);
  // Runs until SIGINT/SIGTERM.
  void run();

 private:
  void take_references();
  void take_mode();
  void on_state(const dive_VehicleState& s);
  void publish_status(const dive_VehicleState& s);
  void count_invalid(const char* topic, const std::string& why);
  void count_write_failure(const dds::WriteStatus& w, const char* topic);

  const node::CommonOptions& common_;
  node::AutopilotServiceParams svc_;
  control::DepthAutopilot autopilot_;
  node::WireLimits wire_limits_;

  node::VehicleDds dds_;
  dds::Reader<dive_SupervisorEvent> mode_reader_;
  dds::Reader<dive_VehicleState> state_reader_;
  dds::Reader<dive_DepthReference> reference_reader_;
  dds::Writer<dive_HydroplaneCommand> command_writer_;
  dds::Writer<dive_AutopilotStatus> status_writer_;
  dds::WaitSet waitset_;
  dds::ReadCondition state_ready_, reference_ready_;
  dds::ShutdownSignal shutdown_;
  // Renewed only when a state was answered with a command: a frozen or state-blind autopilot goes stale.
  node::Heartbeat heartbeat_;

  bool has_mission_ = false;  // a request accepted since start (the target before it is "hold depth")
  std::uint32_t rejected_ = 0;
  std::uint64_t last_request_id_ = 0, rejected_request_id_ = 0;
  std::string last_reject_;
  std::uint64_t command_seq_ = 0, status_seq_ = 0, write_failures_ = 0, take_errors_ = 0, invalid_samples_ = 0;
  dive_HydroplaneCommand cmd_{};
  dive_AutopilotStatus st_{};
};

}  // namespace dive::autopilot
