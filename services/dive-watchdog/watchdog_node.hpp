// WatchdogNode: the DDS edge of the watchdog for every vehicle this process serves
// (CommonOptions::vehicle_ids). One participant, one reader per topic (vehicle state, autopilot status,
// operator requests), one standby and one override command writer, the reference and event writers,
// one waitset and one thread; every sample is dispatched by its vehicle_id to that vehicle's
// WatchdogLane (watchdog_lane.hpp), which holds the per-vehicle safety chain. A sample for a vehicle
// not served here is ignored silently: other watchdogs' vehicles share the topics.
// - A lane runs its cycle (supervisor update) when a sample of its vehicle arrived, when the wait timed
//   out, or at the latest one wait slice after its last cycle, so a fleet's traffic costs O(samples)
//   and a quiet vehicle is still judged every slice.
// - Autopilot liveliness is judged per status writer (several autopilot processes may serve this
//   watchdog's vehicles): a lane's autopilot is alive while the writer of its latest status is.
// - The heartbeat is per process: it beats while any lane answers states.
#pragma once

#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "config/config_loader.hpp"
#include "config/watchdog_config.hpp"
#include "control/awake_clock.hpp"
#include "dds/dive_topics.hpp"
#include "node/vehicle_grant.hpp"
#include "dds/reader.hpp"
#include "dds/shutdown.hpp"
#include "dds/waitset.hpp"
#include "dds/writer.hpp"
#include "node/cli_options.hpp"
#include "node/service_config.hpp"
#include "node/vehicle_dds.hpp"
#include "node/wire.hpp"
#include "node/writer_progress.hpp"
#include "watchdog_lane.hpp"

namespace dive::watchdog {

class WatchdogNode {
 public:
  WatchdogNode(const node::CommonOptions& common, const sim::SimConfig& sim_cfg, const node::ServiceConfig& svc,
               const config::WatchdogConfig& wd);
  // Returns once dive-record's readers are matched on every writer of this watchdog (node/recorder_wait.hpp),
  // after `timeout_s` (logged), or on SIGINT/SIGTERM. Called before run(), whose first write is the initial
  // mode: a restarted watchdog's writers are new DDS writers, and what each writes before the recorder
  // matches it is missing from the soak's accounting. Meanwhile the watchdog answers nothing (in NOMINAL the
  // autopilot drives; a sequenced lockstep plant waits for it at most this long).
  void wait_for_recorder(double timeout_s);
  // Runs until SIGINT/SIGTERM.
  void run();

 private:
  using Clock = std::chrono::steady_clock;

  // The lane serving `vehicle_id`, or nullptr (not this process's vehicle).
  [[nodiscard]] WatchdogLane* lane_for(std::string_view vehicle_id);
  template <std::size_t N>
  [[nodiscard]] WatchdogLane* lane_for(const char (&vehicle_id)[N]);
  void take_operator_requests();
  void take_statuses();
  void take_states();
  double awake_now_s();
  void poll_status_liveliness();
  void mark_status_writer(std::uint64_t publication_handle, bool alive);
  [[nodiscard]] bool status_writer_alive(std::uint64_t publication_handle) const;

  node::VehicleDds dds_;
  dds::Topic<dive_OperatorRequest> request_topic_;  // the watchdog's alone: operator resume requests
  dds::Reader<dive_VehicleState> state_reader_;
  dds::Reader<dive_AutopilotStatus> status_reader_;
  dds::Reader<dive_OperatorRequest> request_reader_;
  node::WriterPartitions request_writers_;  // operators limited to some vehicles (node/vehicle_grant.hpp)
  dds::Writer<dive_HydroplaneCommand> standby_writer_;
  dds::Writer<dive_HydroplaneCommand> override_writer_;
  dds::Writer<dive_DepthReference> reference_writer_;
  dds::Writer<dive_SupervisorEvent> event_writer_;
  dds::WaitSet waitset_;
  dds::ReadCondition state_ready_, status_ready_, request_ready_;
  dds::ShutdownSignal shutdown_;
  LaneWriters writers_;
  bool sequenced_;  // node::sequenced_lockstep: verdicts per state (WatchdogLane::process_ready)

  template <typename T>
  [[nodiscard]] std::string moves_forward(const dds::Sample<T>& sample, node::WriterProgress& progress,
                                          std::optional<std::uint64_t> step) const;

  model::DivePlaneModel nominal_model_;
  InvalidSamples invalid_;
  // Received samples past the field checks: stamp not ahead of this host's clock beyond the skew bound,
  // seq (and a state's step) moving forward per writer and vehicle (docs/wire-validation.md).
  node::StampLimits stamp_limits_;
  node::WireLimits state_limits_;
  node::WriterProgress state_progress_, status_progress_, request_progress_;
  std::vector<WatchdogLane> lanes_;                        // in --vehicles order
  std::map<std::string, std::size_t, std::less<>> lane_index_;  // vehicle id -> lanes_ index
  std::vector<bool> lane_touched_;                         // a sample of that lane this cycle
  // A cycle's samples and the batch they are taken in, reused from cycle to cycle (their capacity stays).
  std::vector<dds::Sample<dive_VehicleState>> states_, state_batch_;
  std::vector<dds::Sample<dive_AutopilotStatus>> statuses_, status_batch_;
  std::vector<dds::Sample<dive_OperatorRequest>> requests_, request_batch_;

  Clock::time_point started_at_ = Clock::now();
  control::AwakeClock awake_;  // ages are judged on the time this watchdog ran
  node::Heartbeat heartbeat_;  // renewed on every state answered: a frozen or state-blind watchdog goes stale
  std::uint64_t take_errors_ = 0;
  // Autopilot liveliness by status writer (poll_status_liveliness): the writers seen losing it, a few.
  std::vector<std::uint64_t> dead_status_writers_;
  bool any_status_writer_alive_ = false;
};

}  // namespace dive::watchdog
