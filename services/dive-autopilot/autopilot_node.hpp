// AutopilotNode: the DDS edge of dive-autopilot for every vehicle of common.vehicle_ids (issue 12: one
// participant, one reader per input topic, one writer per output topic, one waitset). Each vehicle is
// an AutopilotLane (autopilot_lane.hpp: the law, the mission, the answer samples); the node only moves
// samples and dispatches them by vehicle_id. A sample for a vehicle not served is ignored silently
// (other processes' vehicles share the topics).
//
// Threads (issue 12's latency path): a state is answered on Cyclone's receive thread, from the state
// reader's on_data_available listener. The lane work is a few microseconds, so this saves the hand-over
// to the main thread (a wake-up and a context switch). Measured on the loaded 2-core CI machine
// (dds_loop_latency at 100 Hz, 3 x 3000 samples each): p50 30-120 us lower than the waitset loop, lockstep
// 2-5x the steps/s; reused take buffers alone made no measurable difference. With DDS Security on, most
// of what remains over ddsperf's (unsecured) round trip is the security cost, not this loop. The callback takes references and supervisor events first, then the states, all under
// lanes_mutex_: the same order as the single-threaded loop had, so a reference or mode change that
// arrived before a state is applied before it. The main thread waits on the reference and event
// readers and the shutdown guard, takes those under the same mutex (so they act without states too),
// answers any state the listener left (a safety net: normally none) and beats the heartbeat. Cyclone
// allows dds_take and dds_write from a listener; the writes never block for long: both output topics
// are keep_last, and a reliable writer's max_blocking_s bounds the rest (a timeout is counted, the
// next state is answered again).
// A failed write is counted and logged rate-limited, never fatal.
#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "autopilot_lane.hpp"
#include "node/vehicle_grant.hpp"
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
#include "take_buffer.hpp"

namespace dive::autopilot {

class AutopilotNode {
 public:
  AutopilotNode(const node::CommonOptions& common, const std::string& source_id, const sim::SimConfig& sim_cfg,
                const node::AutopilotServiceParams& svc, node::StampLimits stamp_limits);
  ~AutopilotNode();
  AutopilotNode(const AutopilotNode&) = delete;
  AutopilotNode& operator=(const AutopilotNode&) = delete;
  // Returns once dive-record's readers are matched on the command and status writers
  // (node/recorder_wait.hpp), after `timeout_s` (logged), or on SIGINT/SIGTERM. Called before run(), which
  // answers the first state: a restarted autopilot's writers are new DDS writers, and what each writes
  // before the recorder matches it is missing from the soak's accounting. A restarted autopilot is not in
  // control meanwhile: the watchdog's backup answers the plant.
  void wait_for_recorder(double timeout_s);
  // Runs until SIGINT/SIGTERM.
  void run();

 private:
  static void on_state_available(dds_entity_t reader, void* self);
  void answer_states_on_arrival();
  // Under lanes_mutex_: references, then supervisor events, then states (answered), each dispatched.
  void service_inputs_locked();
  void take_references_locked();
  void take_mode_locked();
  void take_states_locked();
  AutopilotLane* lane_for(const char* vehicle_id, std::size_t capacity);
  void count_take_error(dds_return_t rc, const char* topic);
  void count_write_failure(const dds::WriteStatus& w, const char* topic, const AutopilotLane& lane);

  const node::CommonOptions& common_;
  // Before the DDS entities: the readers (and so the listener) are deleted before the lanes they use.
  std::mutex lanes_mutex_;
  std::vector<AutopilotLane> lanes_;
  std::unordered_map<std::string_view, std::size_t> lane_index_;  // keys view common_.vehicle_ids
  TakeBuffer<dive_VehicleState> states_;
  TakeBuffer<dive_DepthReference> references_;
  TakeBuffer<dive_SupervisorEvent> events_;
  std::uint64_t write_failures_ = 0, take_errors_ = 0, unreadable_vehicle_ids_ = 0;
  // Set when a state was answered with a command; the main thread renews the heartbeat on it, so a
  // frozen or state-blind autopilot goes stale.
  std::atomic<bool> answered_{false};

  node::VehicleDds dds_;
  dds::Reader<dive_SupervisorEvent> mode_reader_;
  dds::Reader<dive_VehicleState> state_reader_;
  dds::Reader<dive_DepthReference> reference_reader_;
  node::WriterPartitions reference_writers_;  // operators limited to some vehicles (node/vehicle_grant.hpp)
  dds::Writer<dive_HydroplaneCommand> command_writer_;
  dds::Writer<dive_AutopilotStatus> status_writer_;
  dds::WaitSet waitset_;
  dds::ReadCondition mode_ready_, reference_ready_;
  dds::ShutdownSignal shutdown_;
  node::Heartbeat heartbeat_;
};

}  // namespace dive::autopilot
