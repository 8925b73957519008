#include "fleet_tally.hpp"

#include "node/fleet.hpp"
#include "node/wire.hpp"

namespace dive::divectl {

std::optional<double> VehicleTally::state_rate_hz() const {
  if (valid_states < 2 || last_state_stamp_ns <= first_state_stamp_ns) return std::nullopt;
  return static_cast<double>(valid_states - 1) / ((last_state_stamp_ns - first_state_stamp_ns) * 1e-9);
}

FleetTally::FleetTally(const std::vector<std::string>& only, std::int64_t watch_start_ns)
    : filtered_(!only.empty()), watch_start_ns_(watch_start_ns) {
  for (const auto& id : only) vehicles_.try_emplace(id);
}

template <std::size_t N>
VehicleTally* FleetTally::vehicle(const char (&id)[N]) {
  std::size_t n = 0;
  while (n < N && id[n] != '\0') ++n;
  const std::string_view key(id, n);
  if (n == N || !node::valid_vehicle_id(key)) {  // no NUL, empty, too long or not printable ASCII
    ++bad_id_;
    return nullptr;
  }
  if (const auto it = vehicles_.find(key); it != vehicles_.end()) return &it->second;
  if (filtered_) {
    ++ignored_;
    return nullptr;
  }
  return &vehicles_.try_emplace(std::string(key)).first->second;
}

void FleetTally::on_state(const dive_VehicleState& s, std::uint64_t writer) {
  VehicleTally* v = vehicle(s.vehicle_id);
  if (!v) return;
  v->states.observe(writer, s.seq);
  if (!node::finite(s)) {
    ++v->invalid_samples;
    return;
  }
  v->depth_m = s.depth_m;
  if (v->valid_states++ == 0) v->first_state_stamp_ns = s.stamp_ns;
  v->last_state_stamp_ns = s.stamp_ns;
  ++v->window_states;
}

void FleetTally::on_command(const dive_HydroplaneCommand& c, std::uint64_t writer) {
  VehicleTally* v = vehicle(c.vehicle_id);
  if (!v) return;
  if (writer != v->command_writer) {
    if (v->command_writer != 0) ++v->command_owner_changes;
    v->commands.restart(writer);  // a no-op for a writer not seen before
    v->command_writer = writer;
  }
  v->commands.observe(writer, c.seq);
  if (!node::invalid_reason(c).empty()) ++v->invalid_samples;
}

void FleetTally::on_status(const dive_AutopilotStatus& s, std::uint64_t writer) {
  VehicleTally* v = vehicle(s.vehicle_id);
  if (!v) return;
  v->statuses.observe(writer, s.seq);
  if (!node::invalid_reason(s).empty()) {
    ++v->invalid_samples;
    return;
  }
  v->autopilot_healthy = s.healthy;
  if (s.has_mission) v->target_m = s.target_depth_m;
}

void FleetTally::on_event(const dive_SupervisorEvent& e, std::uint64_t writer) {
  VehicleTally* v = vehicle(e.vehicle_id);
  if (!v) return;
  v->events.observe(writer, e.seq);
  if (!node::invalid_reason(e).empty()) {
    ++v->invalid_samples;
    return;
  }
  const ModeChange change{e.mode, e.reason, e.stamp_ns, e.since_ns, e.stamp_ns < watch_start_ns_};
  if (v->mode_changes.size() < kMaxModeChangesKept) v->mode_changes.push_back(change);
  else ++v->mode_changes_not_kept;
  // By stamp, not arrival: a late joiner's history may come in more than one burst.
  if (!v->mode || change.stamp_ns >= v->mode->stamp_ns) v->mode = change;
}

void FleetTally::on_plant_status(const dive_PlantStatus& p, std::uint64_t writer) {
  VehicleTally* v = vehicle(p.vehicle_id);
  if (!v) return;
  v->plant_statuses.observe(writer, p.seq);
  if (!node::invalid_reason(p).empty()) {
    ++v->invalid_samples;
    return;
  }
  v->plant_status_seen = true;
  std::size_t n = 0;
  while (n < sizeof p.command_source && p.command_source[n] != '\0') ++n;
  if (const std::string_view source(p.command_source, n); source != v->command_source) v->command_source = source;
  v->plant_overruns = p.overruns;
  v->plant_command_timeouts = p.command_timeouts;
  v->plant_command_timed_out = p.command_timed_out;
}

void FleetTally::reset_windows() {
  for (auto& [id, v] : vehicles_) v.window_states = 0;
}

}  // namespace dive::divectl
