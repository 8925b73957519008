// PlantNode: the DDS edge of dive-plant, the vehicle emulator. The vehicle is model::World (pure, the
// object dive-sim steps); the command rules are node/plant_protocol.hpp. This class moves samples:
// - It publishes the state (through the sensor model: a dropped sample is simply not published; in
//   lockstep the plant then advances on the last command, as a vehicle would).
// - It applies received hydroplane commands: only from writers offering a configured ownership
//   strength (qos.yaml command* profiles, read from the matched publication's QoS) and only when every
//   field is valid (node/wire.hpp); others are counted (PlantStatus commands_foreign /
//   commands_rejected) and logged rate-limited. No valid command for command_timeout_s -> safe angles.
// - realtime: steps on monotonic absolute deadlines (overruns counted, never caught up); lockstep:
//   advances one step only when the command answering the current step arrived, republishing the
//   state every lockstep_resend_s for late joiners.
// - PlantStatus (counters, who commands the planes and since when) goes out every status_period_s of
//   wall time and at once on every command-source change. The loop never dies of a DDS error: a failed
//   write is counted, reported in PlantStatus and a rate-limited log line, and the vehicle keeps running.
//   The heartbeat is renewed after successful state writes.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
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

namespace dive::plant {

// The World dive-plant runs for a configuration (also what a batch twin of a DDS run builds).
model::WorldParams world_params(const sim::SimConfig& sim_cfg, const node::PlantServiceParams& svc,
                                const config::EnvironmentConfig& environment);

class PlantNode {
 public:
  PlantNode(const node::CommonOptions& common, const sim::SimConfig& sim_cfg, const node::PlantServiceParams& svc,
            const config::EnvironmentConfig& environment);
  // Runs until SIGINT/SIGTERM, or until max_steps steps (0 = no limit).
  void run(std::uint64_t max_steps);

 private:
  using Clock = std::chrono::steady_clock;
  void send();
  bool publish();
  void publish_status();
  void status_due();
  void take_commands();
  void apply_command(const dive_HydroplaneCommand& c);
  void apply_timeout();
  bool wait_for_answer();
  [[nodiscard]] double sim_time_s() const { return static_cast<double>(world_.steps()) * dt_s_; }
  [[nodiscard]] double monotonic_s() const;

  const node::CommonOptions& common_;
  node::PlantServiceParams svc_;
  bool lockstep_;
  double dt_s_;
  double speed_ftps_;
  model::World world_;
  model::PlaneAngles safe_, command_;

  dds::QosProfiles qos_;
  node::PlantLink link_;
  dds::Topic<dive_PlantStatus> status_topic_;
  dds::Writer<dive_PlantStatus> status_writer_;
  node::Heartbeat heartbeat_;
  dds::WaitSet waitset_;
  dds::ReadCondition command_ready_;
  dds::ShutdownSignal shutdown_;
  // Defence in depth behind the permissions: only writers offering one of the configured command
  // strengths drive the planes; the strength is read from the matched publication's QoS, never from
  // the sample (source_id is the sender's claim).
  node::CommandWriterGate gate_;

  node::LockstepGate lockstep_gate_;
  node::CommandTimeout timeout_;
  node::CommandSourceTracker source_;
  Clock::time_point started_ = Clock::now();
  Clock::duration status_period_;
  Clock::time_point next_status_ = Clock::now();

  dive_VehicleState out_{};
  dive_PlantStatus status_{};
  std::vector<dds::Sample<dive_HydroplaneCommand>> batch_;
  std::uint64_t seq_ = 0, write_timeouts_ = 0, write_errors_ = 0, states_published_ = 0;
  std::uint64_t rejected_ = 0, overruns_ = 0, applied_ = 0, foreign_ = 0, take_errors_ = 0;
  std::uint64_t status_seq_ = 0, status_write_failures_ = 0;
};

}  // namespace dive::plant
