#include "plant_lane.hpp"

#include <spdlog/spdlog.h>

#include <cstring>
#include <string_view>

#include "dds/strings.hpp"
#include "model/units.hpp"
#include "node/wire.hpp"

namespace dive::plant {

using model::kRadPerDeg;

// One vehicle flies exactly the sea of a single-vehicle plant; its neighbours do not.
static_assert(lane_seed(1, 0) == 1 && lane_seed(1, 1) != lane_seed(2, 0) && lane_seed(1, 2) != lane_seed(1, 1));

model::WorldParams lane_world(model::WorldParams fleet_world, std::size_t lane_index) {
  fleet_world.disturbance.seed = lane_seed(fleet_world.disturbance.seed, lane_index);
  fleet_world.sensor.seed = lane_seed(fleet_world.sensor.seed, lane_index);
  return fleet_world;
}

PlantLane::PlantLane(std::string vehicle_id, std::string log_prefix, const model::WorldParams& world,
                     const node::PlantServiceParams& svc, double speed_ftps, double command_lease_s, bool sequenced)
    : vehicle_id_(std::move(vehicle_id)),
      log_prefix_(std::move(log_prefix)),
      dt_s_(1.0 / svc.rate_hz),
      speed_ftps_(speed_ftps),
      world_(world),
      safe_{svc.safe_bow_deg * kRadPerDeg, svc.safe_stern_deg * kRadPerDeg},
      command_(safe_),
      lockstep_(svc.mode == "lockstep"),
      sequenced_(lockstep_ && sequenced),
      ranking_(command_lease_s),
      timeout_(svc.command_timeout_s),
      status_period_(std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(svc.status_period_s))) {
  dds::set_string(out_.vehicle_id, vehicle_id_);
  dds::set_string(status_.vehicle_id, vehicle_id_);
  status_.lockstep = svc.mode == "lockstep";
  status_.rate_hz = svc.rate_hz;
  status_.time_multiplier = status_.lockstep ? 1.0 : svc.time_multiplier;
}

const dive_VehicleState* PlantLane::measured_state(std::int64_t stamp_ns, Clock::time_point now) {
  const auto measured = world_.measure();
  if (!measured) return nullptr;
  node::fill_vehicle_state(out_, *measured, world_.applied(), speed_ftps_);
  out_.step = world_.steps();
  out_.sim_time_s = sim_time_s();
  lockstep_gate_.published(out_.step);
  arbiter_.published(out_.step);
  return &resent_state(stamp_ns, now);
}

const dive_VehicleState& PlantLane::resent_state(std::int64_t stamp_ns, Clock::time_point now) {
  out_.seq = states_published_ + 1;  // the samples written, this one included: a failed write numbers none
  out_.stamp_ns = stamp_ns;
  last_sent_ = now;
  return out_;
}

// A reader that stops acknowledging (a SIGSTOPped or half-dead peer) can make a reliable write time
// out; the vehicle keeps running and the missed sample shows as a sequence gap downstream. Any other
// write error is counted the same way: a plant that stops is worse than a gap.
bool PlantLane::state_written(const dds::WriteStatus& written, const std::string& topic_name) {
  if (written) {
    ++states_published_;
    return true;
  }
  if (written.timed_out()) {
    if (++write_timeouts_ == 1 || write_timeouts_ % 100 == 0)
      spdlog::warn("{}state write timed out at step {} (a reader is not acknowledging), {} so far", log_prefix_,
                   world_.steps(), write_timeouts_);
  } else if (++write_errors_ == 1 || write_errors_ % 100 == 0) {
    spdlog::error("{}{} at step {}, {} write errors so far", log_prefix_, written.message(topic_name),
                  world_.steps(), write_errors_);
  }
  return false;
}

void PlantLane::command_foreign(const dive_HydroplaneCommand& c, std::uint64_t writer_handle,
                                const std::optional<std::int32_t>& strength, const char* partition,
                                bool first_sample, std::uint64_t refused_writers) {
  ++foreign_;
  status_.commands_foreign = foreign_;
  status_.foreign_command_writers = refused_writers;
  if (first_sample || foreign_ % 1000 == 0)
    spdlog::warn("{}refused command from writer {:#x} in the {} partition with ownership strength {} (not one "
                 "that partition's identity writes with; claims source '{}'), {} refused so far",
                 log_prefix_, writer_handle, partition, strength ? std::to_string(*strength) : "unknown",
                 node::sanitized(c.source_id), foreign_);
}

void PlantLane::command_nonfinite(const dive_HydroplaneCommand& c) {
  ++rejected_;
  spdlog::warn("{}rejected non-finite command from '{}' (seq {}), {} so far", log_prefix_,
               node::sanitized(c.source_id), c.seq, rejected_);
}

void PlantLane::command_invalid(const dive_HydroplaneCommand& c, const std::string& why) {
  ++rejected_;
  if (rejected_ == 1 || rejected_ % 100 == 0)
    spdlog::warn("{}rejected command (seq {}): {}, {} so far", log_prefix_, c.seq, why, rejected_);
}

bool PlantLane::apply_command(const dive_HydroplaneCommand& c, Arbiter::Role role, double monotonic_s,
                              std::int64_t stamp_ns) {
  // Lockstep: the planes of a step are the first answer to that step's state. A late answer to an older
  // state, a second answer to this one (two writers around a take-over) or a writer's held rewrite
  // would otherwise set the planes the awaited step is integrated with, depending on which sample
  // happened to arrive last (docs/determinism.md, mechanism 6).
  if (lockstep_ && (c.step != lockstep_gate_.awaited_step() || lockstep_gate_.answered())) {
    if (role == Arbiter::Role::Autopilot) (void)ranking_.offer(role, monotonic_s);  // still alive and answering
    ++not_awaited_;
    return false;
  }
  if (!ranking_.offer(role, monotonic_s)) {
    ++outranked_;
    return false;
  }
  command_ = {c.bow_rad, c.stern_rad};
  ++applied_;
  const bool changed = track_source(std::string_view(c.source_id, strnlen(c.source_id, sizeof c.source_id)), stamp_ns);
  if (timeout_.on_command(monotonic_s)) spdlog::info("{}commands from '{}' resumed", log_prefix_, source_.source());
  lockstep_gate_.on_command(c.step);
  return changed;
}

bool PlantLane::offer_command(const dive_HydroplaneCommand& c, Arbiter::Role role, double monotonic_s,
                              std::int64_t stamp_ns) {
  if (!arbiter_.offer(role, c.step, {c.bow_rad, c.stern_rad},
                      std::string(c.source_id, strnlen(c.source_id, sizeof c.source_id)))) {
    ++not_awaited_;
    return false;
  }
  return apply_decision(monotonic_s, stamp_ns);
}

bool PlantLane::apply_decision(double monotonic_s, std::int64_t stamp_ns) {
  const auto* decided = arbiter_.decided();
  if (decided == nullptr) return false;
  command_ = decided->planes;
  if (!lockstep_gate_.answered()) ++applied_;  // once per step; a held step may be decided again
  const bool changed = track_source(decided->source, stamp_ns);
  if (timeout_.on_command(monotonic_s)) spdlog::info("{}commands from '{}' resumed", log_prefix_, decided->source);
  lockstep_gate_.on_command(arbiter_.step());
  return changed;
}

bool PlantLane::set_watchdog_writers(std::uint32_t writers, double monotonic_s, std::int64_t stamp_ns) {
  const bool changed_count = status_.watchdog_writers != writers;
  status_.watchdog_writers = writers;
  // Before the first watchdog is matched the plant waits for it (a run starts with one); only one that
  // was there and is gone leaves the planes to the autopilot.
  seen_watchdog_ = seen_watchdog_ || writers > 0;
  const bool present = writers > 0 || !seen_watchdog_;
  if (present == arbiter_.watchdog_present()) return changed_count;
  arbiter_.set_watchdog_present(present);
  spdlog::warn("{}{} at step {}", log_prefix_,
               present ? "a watchdog is matched again: its verdict sets the planes"
                       : "no watchdog command writer matched: the autopilot's answers alone set the planes",
               world_.steps());
  apply_decision(monotonic_s, stamp_ns);
  return true;
}

// Compared in place: no string is built for the steady state (the same source every step).
bool PlantLane::track_source(std::string_view src, std::int64_t stamp_ns) {
  if (src == source_.source()) return false;
  const auto change = source_.observe(std::string(src));
  if (!change) return false;
  spdlog::info("{}command source '{}' -> '{}' at step {} (wall {} ns)", log_prefix_, change->previous,
               change->current, world_.steps(), stamp_ns);
  dds::set_string_truncated(status_.previous_command_source, change->previous);
  dds::set_string_truncated(status_.command_source, change->current);
  status_.command_source_changes = source_.changes();
  status_.source_changed_ns = stamp_ns;
  status_.source_changed_step = world_.steps();
  return true;
}

void PlantLane::apply_timeout(double monotonic_s) {
  if (timeout_.check(monotonic_s))
    spdlog::warn("{}no valid command for {:.3f} s: planes to safe angles", log_prefix_, timeout_.age_s(monotonic_s));
  if (timeout_.timed_out()) command_ = safe_;
}

const dive_PlantStatus& PlantLane::status(std::int64_t stamp_ns, std::uint64_t overruns, Clock::time_point now) {
  status_.seq = statuses_published_ + 1;  // as the states: only written statuses are numbered
  status_.stamp_ns = stamp_ns;
  status_.step = world_.steps();
  status_.sim_time_s = sim_time_s();
  status_.overruns = overruns;
  status_.commands_applied = applied_;
  status_.commands_rejected = rejected_;
  status_.command_timeouts = timeout_.timeouts();
  status_.command_timed_out = timeout_.timed_out();
  status_.state_write_timeouts = write_timeouts_;
  status_.state_write_errors = write_errors_;
  status_.states_published = states_published_;
  status_.sensor_dropped = world_.sensor_dropped();
  next_status_ = now + status_period_;
  return status_;
}

void PlantLane::status_written(const dds::WriteStatus& written, const std::string& topic_name) {
  if (written) ++statuses_published_;
  if (!written && (++status_write_failures_ == 1 || status_write_failures_ % 100 == 0))
    spdlog::warn("{}{}: {} plant status writes failed so far", log_prefix_, written.message(topic_name),
                 status_write_failures_);
}

void PlantLane::log_summary(std::uint64_t overruns, std::uint64_t refused_writers) const {
  spdlog::info("{}dive-plant: stopped after {} steps ({:.1f} s simulated), {} overruns, {} rejected commands, "
               "{} command timeouts, {} state write timeouts, {} state write errors, {} samples dropped by the sensor "
               "model, {} commands applied, {} command source changes, {} commands refused from {} foreign writers, "
               "{} lockstep commands not answering the awaited step",
               log_prefix_, world_.steps(), sim_time_s(), overruns, rejected_, timeout_.timeouts(), write_timeouts_,
               write_errors_, world_.sensor_dropped(), applied_, source_.changes(), foreign_, refused_writers,
               not_awaited_);
}

}  // namespace dive::plant
