#include "fleet_report.hpp"

#include <string>

#include "supervision/mode.hpp"

namespace dive::divectl {
namespace {

nlohmann::json optional_json(const std::optional<double>& x) { return x ? nlohmann::json(*x) : nlohmann::json(nullptr); }

nlohmann::json vehicle_json(const VehicleTally& v, double window_s) {
  nlohmann::json changes = nlohmann::json::array();
  for (const auto& c : v.mode_changes)
    changes.push_back({{"mode", supervision::mode_name(c.mode)}, {"reason", supervision::reason_name(c.reason)},
                       {"stamp_ns", c.stamp_ns}, {"since_ns", c.since_ns}, {"before_watch", c.before_watch}});
  nlohmann::json j{
      {"mode", v.mode ? nlohmann::json(supervision::mode_name(v.mode->mode)) : nlohmann::json(nullptr)},
      {"reason", v.mode ? nlohmann::json(supervision::reason_name(v.mode->reason)) : nlohmann::json(nullptr)},
      {"mode_changes", changes},
      {"mode_changes_not_kept", v.mode_changes_not_kept},
      {"depth_m", optional_json(v.depth_m)},
      {"target_m", optional_json(v.target_m)},
      {"autopilot_healthy", v.autopilot_healthy},
      {"command_source", v.plant_status_seen ? nlohmann::json(v.command_source) : nlohmann::json(nullptr)},
      {"states", v.states.counts().samples},
      {"state_rate_hz", optional_json(v.state_rate_hz())},
      {"state_seq_gaps", v.states.counts().gaps},
      {"state_duplicates", v.states.counts().duplicates},
      {"state_writers", v.states.counts().writers},
      {"commands", v.commands.counts().samples},
      {"command_seq_gaps", v.commands.counts().gaps},
      {"command_duplicates", v.commands.counts().duplicates},
      {"command_writers", v.commands.counts().writers},
      {"command_owner_changes", v.command_owner_changes},
      {"autopilot_statuses", v.statuses.counts().samples},
      {"status_seq_gaps", v.statuses.counts().gaps},
      {"events", v.events.counts().samples},
      {"event_seq_gaps", v.events.counts().gaps},
      {"plant_statuses", v.plant_statuses.counts().samples},
      {"plant_status_seq_gaps", v.plant_statuses.counts().gaps},
      {"plant_overruns", v.plant_status_seen ? nlohmann::json(v.plant_overruns) : nlohmann::json(nullptr)},
      {"plant_command_timeouts",
       v.plant_status_seen ? nlohmann::json(v.plant_command_timeouts) : nlohmann::json(nullptr)},
      {"plant_command_timed_out", v.plant_command_timed_out},
      {"invalid_samples", v.invalid_samples}};
  if (window_s > 0) j["window_state_rate_hz"] = static_cast<double>(v.window_states) / window_s;
  return j;
}

}  // namespace

nlohmann::json fleet_json(const FleetTally& tally, double window_s) {
  nlohmann::json vehicles = nlohmann::json::object();
  std::uint64_t states = 0, state_gaps = 0, command_gaps = 0, status_gaps = 0, event_gaps = 0, plant_status_gaps = 0,
                duplicates = 0, overruns = 0, timeouts = 0, invalid = 0, silent = 0;
  nlohmann::json modes = nlohmann::json::object();
  for (const auto& [id, v] : tally.vehicles()) {
    vehicles[id] = vehicle_json(v, window_s);
    states += v.states.counts().samples;
    state_gaps += v.states.counts().gaps;
    command_gaps += v.commands.counts().gaps;
    status_gaps += v.statuses.counts().gaps;
    event_gaps += v.events.counts().gaps;
    plant_status_gaps += v.plant_statuses.counts().gaps;
    duplicates += v.states.counts().duplicates + v.commands.counts().duplicates + v.statuses.counts().duplicates +
                  v.events.counts().duplicates + v.plant_statuses.counts().duplicates;
    overruns += v.plant_overruns;
    timeouts += v.plant_command_timeouts;
    invalid += v.invalid_samples;
    if (v.valid_states == 0) ++silent;
    const std::string mode = v.mode ? supervision::mode_name(v.mode->mode) : "none";
    modes[mode] = modes.value(mode, 0) + 1;
  }
  return {{"vehicles", vehicles},
          {"totals",
           {{"vehicles", tally.vehicles().size()}, {"modes", modes}, {"vehicles_without_state", silent},
            {"states", states}, {"state_seq_gaps", state_gaps}, {"command_seq_gaps", command_gaps},
            {"status_seq_gaps", status_gaps}, {"event_seq_gaps", event_gaps},
            {"plant_status_seq_gaps", plant_status_gaps}, {"duplicates", duplicates}, {"plant_overruns", overruns},
            {"plant_command_timeouts", timeouts}, {"invalid_samples", invalid},
            {"ignored_samples", tally.ignored_samples()}, {"bad_vehicle_id_samples", tally.bad_vehicle_id_samples()}}}};
}

void print_fleet_table(std::FILE* out, const FleetTally& tally, double window_s) {
  std::fprintf(out, "%-12s %-26s %9s %9s %-10s %8s %8s %8s %8s %8s\n", "vehicle", "mode (reason)", "depth_m",
               "target_m", "source", "state_hz", "st_gaps", "cmd_gaps", "overruns", "cmd_tmo");
  for (const auto& [id, v] : tally.vehicles()) {
    const std::string mode =
        v.mode ? supervision::mode_name(v.mode->mode) + " (" + supervision::reason_name(v.mode->reason) + ")" : "-";
    char depth[32] = "-", target[32] = "-";
    if (v.depth_m) std::snprintf(depth, sizeof depth, "%.3f", *v.depth_m);
    if (v.target_m) std::snprintf(target, sizeof target, "%.3f", *v.target_m);
    const double rate = window_s > 0 ? static_cast<double>(v.window_states) / window_s : v.state_rate_hz().value_or(0.0);
    std::fprintf(out, "%-12s %-26s %9s %9s %-10s %8.1f %8llu %8llu %8llu %8llu\n", id.c_str(), mode.c_str(), depth,
                 target, v.plant_status_seen ? v.command_source.c_str() : "-", rate,
                 static_cast<unsigned long long>(v.states.counts().gaps),
                 static_cast<unsigned long long>(v.commands.counts().gaps),
                 static_cast<unsigned long long>(v.plant_overruns),
                 static_cast<unsigned long long>(v.plant_command_timeouts));
  }
  std::fflush(out);
}

}  // namespace dive::divectl
