// PlantNode: the DDS edge of dive-plant, the vehicle emulator, for every vehicle of --vehicle/--vehicles.
// Each vehicle is a PlantLane (plant_lane.hpp: its model::World, command rules and counters); this class
// owns the DDS entities -- one participant, one state writer, one command reader, one status writer for
// all lanes (each lane writes its own instance, the key is vehicle_id) -- and moves samples:
// - It publishes each lane's state (through the sensor model: a dropped sample is simply not published;
//   in lockstep the lane then advances on the last command, as a vehicle would).
// - It takes the pending hydroplane commands in one batch and dispatches them by vehicle_id (a vehicle
//   it does not serve is ignored silently: other plants' vehicles share the topic). A lane applies only
//   commands from writers offering a configured ownership strength (qos.yaml command* profiles, read from
//   the matched publication's QoS, judged per sample) and only when every field is valid
//   (node/wire.hpp), its stamp not ahead of this host's clock beyond wire.max_clock_skew_s and its seq
//   above its writer's last (node/writer_progress.hpp); others are counted (PlantStatus commands_foreign /
//   commands_rejected) and logged rate-limited. No valid command for command_timeout_s -> safe angles.
// - realtime: one tick on monotonic absolute deadlines steps every lane and publishes every lane's
//   state (overruns counted per tick, never caught up, reported in every lane's status); lockstep: each
//   lane advances one step as soon as the command answering its current step arrived, republishing its
//   state every lockstep_resend_s for late joiners. --max-steps applies per lane; run returns when
//   every lane reached it. Sequenced lockstep (qos.yaml command profiles shared, node::sequenced_lockstep):
//   the planes of each step are picked by writer role (PlantLane::offer_command), not by arrival. Hold
//   points (--hold-at-s, one vehicle, lockstep): the plant stops after the state of that step is answered,
//   says so in its status, republishes the state and waits for SIGUSR1 (hold_points.hpp).
// - Threads in lockstep (issue 12's latency path): a lane advances on Cyclone's receive thread, from the
//   command reader's on_data_available listener, as the autopilot answers its states: the hand-over to
//   the main thread cost ~4.8 futex calls and two context switches per step (strace, 20 000 steps). The
//   main thread keeps the rest (resends for late joiners, hold releases, statuses, the commands a
//   listener cannot see: those already queued when it was set), every lane touch under lanes_mutex_, and
//   waits on the shutdown guard and a guard the listener sets when every lane reached --max-steps.
// - Lockstep back-pressure: every plant.lockstep_ack_period_steps states the lanes stop advancing and the
//   main thread waits (at most lockstep_ack_timeout_s) until every reliable reader acknowledged the
//   states. Lockstep has no clock to hold it back, so without this a reader stalled for a fixed wall time
//   (the recorder) falls behind by more states the faster the machine, and past the writer's history it
//   loses them. Not in the listener: the acknowledgements arrive on Cyclone's threads. A killed process's
//   readers stay matched for the participant lease (10 s) and never acknowledge: waiting for them at every
//   period slowed a faults day from 148x to 52x. So after two waits in a row time out while a matched
//   command writer has lost its liveliness (a dead or stopped autopilot), the next kAckPeriodsSkipped
//   periods go unwaited. Not for a reader that only lags (the recorder after a stall, whose process
//   writes no command): skipping for it too lost 1,802-8,057 samples over a simulated day.
// - PlantStatus (counters, who commands the planes and since when) goes out per lane every
//   status_period_s of wall time and at once on every command-source change. The loop never dies of a
//   DDS error: a failed write is counted, reported in PlantStatus and a rate-limited log line, and the
//   vehicles keep running. The heartbeat (one per process) is renewed after successful state writes.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <mutex>
#include <set>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "config/config_loader.hpp"
#include "config/environment_config.hpp"
#include "dds/dive_topics.hpp"
#include "dds/shutdown.hpp"
#include "dds/waitset.hpp"
#include "model/world.hpp"
#include "node/cli_options.hpp"
#include "node/heartbeat.hpp"
#include "node/plant_link.hpp"
#include "node/plant_protocol.hpp"
#include "node/service_config.hpp"
#include "node/wire.hpp"
#include "node/writer_progress.hpp"
#include "hold_points.hpp"
#include "plant_lane.hpp"

namespace dive::plant {

// The World dive-plant runs for a configuration (also what a batch twin of a DDS run builds).
model::WorldParams world_params(const sim::SimConfig& sim_cfg, const node::PlantServiceParams& svc,
                                const config::EnvironmentConfig& environment);

class PlantNode {
 public:
  // `hold_at_s`: lockstep hold points (simulated s; see HoldPoints), empty for none.
  PlantNode(const node::CommonOptions& common, const sim::SimConfig& sim_cfg, const node::PlantServiceParams& svc,
            const config::EnvironmentConfig& environment, const std::vector<double>& hold_at_s = {},
            const node::WireParams& wire = {});
  // Runs until SIGINT/SIGTERM, or until every lane made max_steps steps (0 = no limit).
  void run(std::uint64_t max_steps);
  // Returns once dive-record's readers are matched on the state and status writers (node/recorder_wait.hpp),
  // after `timeout_s` (logged), or on SIGINT/SIGTERM. Called before run(), so a recording holds every state
  // from the first: the soak's accounting counts a state the recorder missed before its first one as lost.
  void wait_for_recorder(double timeout_s);
  ~PlantNode();
  PlantNode(const PlantNode&) = delete;
  PlantNode& operator=(const PlantNode&) = delete;

 private:
  using Clock = PlantLane::Clock;
  void run_realtime(std::uint64_t max_steps);
  void log_overrun(Clock::time_point woke, Clock::duration late, Clock::duration last_tick,
                   Clock::duration slept) const;
  void run_lockstep(std::uint64_t max_steps);
  // Lockstep, under lanes_mutex_: takes the commands and advances every answered lane not held.
  void advance_answered_locked();
  static void on_command_available(dds_entity_t reader, void* self);
  void set_command_listener(bool on);
  // Hold points: true while `lane` waits at one (its status says so), false once released or none.
  bool held(PlantLane& lane);
  void poll_watchdog(PlantLane& lane);
  void send(PlantLane& lane, const dive_VehicleState& state);
  bool publish(PlantLane& lane);
  void advance_lockstep(PlantLane& lane, std::uint64_t max_steps);
  void pace_lockstep();
  void publish_status(PlantLane& lane);
  void statuses_due();
  void take_commands();  // both readers
  // Which reader a command came from: the autopilot's partition, or the watchdog's.
  enum class Partition { Autopilot, Watchdog };
  void take_commands(dds::Reader<dive_HydroplaneCommand>& reader, Partition from);
  void dispatch(const dds::Sample<dive_HydroplaneCommand>& sample, Partition from);
  [[nodiscard]] PlantLane* lane_for(const dive_HydroplaneCommand& c);
  // A lane made its max_steps (0: no limit); all_done when every lane did.
  [[nodiscard]] static bool lane_done(const PlantLane& lane, std::uint64_t max_steps);
  [[nodiscard]] bool all_done(std::uint64_t max_steps) const;
  [[nodiscard]] double monotonic_s() const;

  // Lockstep: the listener and the main thread both step lanes (see the header comment). Declared first:
  // destroyed last, after the destructor removed the listener.
  std::mutex lanes_mutex_;
  bool listener_set_ = false;
  std::uint64_t max_steps_ = 0;  // run()'s, for the listener
  const node::CommonOptions& common_;
  node::PlantServiceParams svc_;
  bool lockstep_;
  dds::QosProfiles qos_;
  bool sequenced_;
  std::vector<PlantLane> lanes_;
  // (vehicle_id, index in lanes_), sorted by id: a command finds its lane without building a string.
  std::vector<std::pair<std::string, std::size_t>> lane_index_;

  node::PlantLink link_;
  dds::Topic<dive_PlantStatus> status_topic_;
  dds::Writer<dive_PlantStatus> status_writer_;
  node::Heartbeat heartbeat_;
  dds::WaitSet waitset_;
  dds::ReadCondition command_ready_, watchdog_command_ready_;
  dds::ShutdownSignal shutdown_;
  dds::GuardCondition lockstep_done_;  // set by the listener when every lane reached max_steps_
  // Back-pressure (see the header comment), under lanes_mutex_: states written since the last wait, and
  // whether a wait is due (the lanes do not advance until it is done); the guard wakes the main thread.
  std::uint64_t states_since_ack_ = 0;
  bool ack_due_ = false;
  dds::GuardCondition ack_due_guard_;
  std::uint64_t ack_waits_ = 0, ack_timeouts_ = 0;
  static constexpr int kAckTimeoutsBeforeSkipping = 2;
  static constexpr int kAckPeriodsSkipped = 16;
  int ack_timeouts_in_a_row_ = 0, ack_periods_to_skip_ = 0;
  // Defence in depth behind the permissions: only writers offering one of the configured command
  // strengths drive the planes; the strength is read from the matched publication's QoS, never from
  // the sample (source_id is the sender's claim).
  node::CommandWriterGate gate_;           // the autopilot's partition: its profile's strength only
  node::CommandWriterGate watchdog_gate_;  // the watchdog's partition: the standby and override strengths
  node::StampLimits stamp_limits_;
  node::WriterProgress command_progress_;  // seq per (writer, vehicle) of the commands allowed
  Clock::time_point started_ = Clock::now();
  // Writer strength -> role, per partition: a role is the strength AND the partition its grant pins.
  std::map<std::int32_t, PlantLane::Arbiter::Role> autopilot_roles_, watchdog_roles_;
  std::set<std::int32_t> watchdog_strengths_;                // the standby and override profiles' strengths
  HoldPoints holds_;
  ReleaseSignal release_;
  std::uint64_t releases_seen_ = 0;
  bool holding_ = false;

  std::vector<dds::Sample<dive_HydroplaneCommand>> batch_;  // reused: no allocation per take
  static constexpr std::uint64_t kOverrunsLogged = 20;  // each of the first, then every 100th
  std::uint64_t overruns_ = 0, take_errors_ = 0;
};

}  // namespace dive::plant
