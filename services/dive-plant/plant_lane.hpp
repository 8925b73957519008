// PlantLane: one vehicle of dive-plant, exactly the per-vehicle state and rules a single-vehicle plant
// had: its model::World, the command gate rules (node/plant_protocol.hpp: lockstep gate, command
// timeout, source tracker), its VehicleState and PlantStatus samples and its counters. It owns no DDS
// entity and reads no clock: PlantNode (one participant, one reader/writer per topic for every lane)
// passes the time in, writes the samples the lane prepares and tells the lane how each write went.
//
// Log lines are those of the single-vehicle plant, prefixed "[<vehicle>] " when the process serves
// more than one vehicle (log_prefix, empty otherwise).
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "dds/dive_topics.hpp"
#include "dds/writer.hpp"
#include "model/world.hpp"
#include "node/plant_protocol.hpp"
#include "node/service_config.hpp"

namespace dive::plant {

// The disturbance and sensor seed of lane `lane_index` (its position in the vehicle list), so that a
// fleet is not many copies of one sea: lane 0 keeps the configured seed (one vehicle is bit-identical
// to a single-vehicle plant), lane k adds k times an odd 64-bit constant (the golden-ratio increment
// of splitmix64), wrapping: distinct for every lane of a list and far apart for neighbouring seeds.
[[nodiscard]] constexpr std::uint64_t lane_seed(std::uint64_t configured_seed, std::size_t lane_index) noexcept {
  constexpr std::uint64_t kGoldenRatioIncrement = 0x9E3779B97F4A7C15ULL;
  return configured_seed + static_cast<std::uint64_t>(lane_index) * kGoldenRatioIncrement;
}

// The World of lane `lane_index`: `fleet_world` with both seeds derived by lane_seed.
[[nodiscard]] model::WorldParams lane_world(model::WorldParams fleet_world, std::size_t lane_index);

class PlantLane {
 public:
  using Clock = std::chrono::steady_clock;

  using Arbiter = node::StepArbiter<model::PlaneAngles>;

  // `sequenced`: lockstep with the command writers matched in shared ownership (node::sequenced_lockstep):
  // the planes of a step are chosen by offer_command's roles, not by apply_command's arrival order.
  // `command_lease_s`: the command writers' liveliness lease (qos.yaml command.lease_s), how long a
  // silent writer keeps its rank (node::CommandRanking).
  PlantLane(std::string vehicle_id, std::string log_prefix, const model::WorldParams& world,
            const node::PlantServiceParams& svc, double speed_ftps, double command_lease_s, bool sequenced = false);

  [[nodiscard]] const std::string& vehicle_id() const { return vehicle_id_; }
  [[nodiscard]] std::uint64_t steps() const { return world_.steps(); }
  [[nodiscard]] bool lockstep_answered() const { return lockstep_gate_.answered(); }

  // Advances the vehicle one step on the current command.
  void step() { world_.step(command_, dt_s_); }
  // Measures the state into the state sample (nullptr when the sensor model dropped it). The caller
  // writes it and reports with state_written; the lockstep gate then awaits an answer to this step.
  [[nodiscard]] const dive_VehicleState* measured_state(std::int64_t stamp_ns, Clock::time_point now);
  // The last state sample again with a fresh sequence number and stamp (lockstep resend).
  [[nodiscard]] const dive_VehicleState& resent_state(std::int64_t stamp_ns, Clock::time_point now);
  // The outcome of writing the state sample. Returns true when it was written.
  bool state_written(const dds::WriteStatus& written, const std::string& topic_name);
  // Wall time the state was last (re)sent: the lockstep resend is due lockstep_resend_s after it.
  [[nodiscard]] Clock::time_point last_sent() const { return last_sent_; }

  // Commands, already dispatched to this vehicle by vehicle_id. Refused by the writer gate:
  void command_foreign(const dive_HydroplaneCommand& c, std::uint64_t writer_handle,
                       const std::optional<std::int32_t>& strength, const char* partition, bool first_sample,
                       std::uint64_t refused_writers);
  // Not finite or not valid: counted and logged (rate-limited), never applied.
  void command_nonfinite(const dive_HydroplaneCommand& c);
  void command_invalid(const dive_HydroplaneCommand& c, const std::string& why);
  // A valid command from an allowed writer: it drives the planes (in lockstep only the first answer to
  // the awaited step does; the others are counted, not applied). Returns true when the source changed
  // (the caller then publishes the status at once: take-over latency is measured from its stamp).
  // A command outranked by another role's (node::CommandRanking) is counted, not applied.
  bool apply_command(const dive_HydroplaneCommand& c, Arbiter::Role role, double monotonic_s, std::int64_t stamp_ns);
  // Sequenced lockstep: an answer from a writer of `role`; the step's planes once the arbiter decided
  // (node::StepArbiter). Returns true when the source changed, as apply_command.
  bool offer_command(const dive_HydroplaneCommand& c, Arbiter::Role role, double monotonic_s, std::int64_t stamp_ns);
  [[nodiscard]] bool sequenced() const { return sequenced_; }
  // A hold point: reported in the status (PlantStatus.holding).
  void set_holding(bool holding) { status_.holding = holding; }
  // Sequenced lockstep: how many watchdog command writers are matched (0: the autopilot's answer alone
  // decides). Returns true when that changed whether a watchdog is there (the caller publishes the status).
  bool set_watchdog_writers(std::uint32_t writers, double monotonic_s, std::int64_t stamp_ns);
  // Realtime: no valid command for command_timeout_s -> safe angles.
  void apply_timeout(double monotonic_s);

  // The status sample with every counter; `overruns` are the process's (one tick steps every lane).
  [[nodiscard]] const dive_PlantStatus& status(std::int64_t stamp_ns, std::uint64_t overruns, Clock::time_point now);
  // The process's DDS Security state for the status: secured or not, and the remote peers it refused.
  void set_security(bool secured, std::uint64_t refusals) noexcept {
    status_.secured = secured;
    status_.security_refusals = refusals;
  }
  [[nodiscard]] bool status_due(Clock::time_point now) const { return now >= next_status_; }
  void status_written(const dds::WriteStatus& written, const std::string& topic_name);

  // The "stopped after ..." line of a single-vehicle plant, for this lane.
  void log_summary(std::uint64_t overruns, std::uint64_t refused_writers) const;

 private:
  [[nodiscard]] double sim_time_s() const { return static_cast<double>(world_.steps()) * dt_s_; }
  bool track_source(std::string_view source, std::int64_t stamp_ns);
  bool apply_decision(double monotonic_s, std::int64_t stamp_ns);  // sequenced: the arbiter's choice, once made

  std::string vehicle_id_, log_prefix_;
  double dt_s_;
  double speed_ftps_;
  model::World world_;
  model::PlaneAngles safe_, command_;
  bool lockstep_, sequenced_;
  Arbiter arbiter_;
  node::CommandRanking ranking_;
  bool seen_watchdog_ = false;
  node::LockstepGate lockstep_gate_;
  node::CommandTimeout timeout_;
  node::CommandSourceTracker source_;
  Clock::duration status_period_;
  Clock::time_point next_status_{};  // the first status is due at once
  Clock::time_point last_sent_{};

  dive_VehicleState out_{};
  dive_PlantStatus status_{};
  std::uint64_t write_timeouts_ = 0, write_errors_ = 0, states_published_ = 0;
  std::uint64_t rejected_ = 0, applied_ = 0, foreign_ = 0;
  std::uint64_t outranked_ = 0;    // valid commands another role's outranked (a standby behind a live autopilot)
  std::uint64_t not_awaited_ = 0;  // lockstep: valid commands for another step, or a second answer (not applied)
  std::uint64_t statuses_published_ = 0, status_write_failures_ = 0;
};

}  // namespace dive::plant
