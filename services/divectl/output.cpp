#include "output.hpp"

#include "model/units.hpp"
#include "node/wire.hpp"
#include "supervision/mode.hpp"

namespace dive::divectl {

using model::kDegPerRad;

nlohmann::json state_json(const dive_VehicleState& s) {
  return {{"vehicle_id", node::sanitized(s.vehicle_id)}, {"step", s.step}, {"sim_time_s", s.sim_time_s},
          {"depth_m", s.depth_m}, {"pitch_deg", s.pitch_rad * kDegPerRad}, {"heave_velocity_mps", s.heave_velocity_mps},
          {"depth_rate_mps", s.depth_rate_mps}, {"pitch_rate_degps", s.pitch_rate_radps * kDegPerRad},
          {"bow_deg", s.bow_applied_rad * kDegPerRad}, {"stern_deg", s.stern_applied_rad * kDegPerRad}};
}

nlohmann::json plant_status_json(const dive_PlantStatus& p, std::int64_t now_ns) {
  return {{"age_s", (now_ns - p.stamp_ns) * 1e-9}, {"stamp_ns", p.stamp_ns}, {"seq", p.seq}, {"step", p.step},
          {"sim_time_s", p.sim_time_s}, {"mode", p.lockstep ? "lockstep" : "realtime"}, {"rate_hz", p.rate_hz},
          {"time_multiplier", p.time_multiplier}, {"overruns", p.overruns}, {"commands_applied", p.commands_applied},
          {"commands_rejected", p.commands_rejected}, {"command_timeouts", p.command_timeouts},
          {"command_timed_out", p.command_timed_out}, {"state_write_timeouts", p.state_write_timeouts},
          {"state_write_errors", p.state_write_errors}, {"states_published", p.states_published},
          {"sensor_dropped", p.sensor_dropped}, {"command_source", node::sanitized(p.command_source)},
          {"previous_command_source", node::sanitized(p.previous_command_source)},
          {"command_source_changes", p.command_source_changes}, {"source_changed_ns", p.source_changed_ns},
          {"source_changed_step", p.source_changed_step}, {"commands_foreign", p.commands_foreign},
          {"foreign_command_writers", p.foreign_command_writers}, {"holding", p.holding},
          {"watchdog_writers", p.watchdog_writers}, {"secured", p.secured},
          {"security_refusals", p.security_refusals}};
}


nlohmann::json autopilot_status_json(const dive_AutopilotStatus& ap, std::int64_t now_ns) {
  return {{"age_s", (now_ns - ap.stamp_ns) * 1e-9}, {"healthy", ap.healthy},
          {"target_depth_m", ap.target_depth_m}, {"reference_depth_m", ap.reference_depth_m},
          {"reference_request_id", ap.reference_request_id}, {"has_mission", ap.has_mission},
          {"time_reset_count", ap.time_reset_count},
          {"tracking_error_m", ap.tracking_error_m},
          {"prediction_error_norm", ap.prediction_error_norm},
          {"omega_hat", {ap.omega_hat[0], ap.omega_hat[1]}}, {"mu_hat", {ap.mu_hat[0], ap.mu_hat[1]}},
          {"sigma_hat", {ap.sigma_hat[0], ap.sigma_hat[1]}}, {"at_projection_bound", ap.at_projection_bound},
          {"bow_saturated", ap.bow_saturated}, {"stern_saturated", ap.stern_saturated},
          {"references_rejected", ap.reference_rejected_count},
          {"last_reject_reason", node::sanitized(ap.last_reject_reason)}, {"secured", ap.secured}};
}

nlohmann::json supervisor_event_json(const dive_SupervisorEvent& ev, std::int64_t now_ns) {
  return {{"mode", supervision::mode_name(ev.mode)}, {"reason", supervision::reason_name(ev.reason)},
          {"since_s_ago", (now_ns - ev.since_ns) * 1e-9},
          {"since_ns", ev.since_ns}, {"detail", node::sanitized(ev.detail)}, {"secured", ev.secured}};
}

}  // namespace dive::divectl
