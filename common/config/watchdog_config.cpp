#include "config/watchdog_config.hpp"

#include "config/config_loader.hpp"
#include "config/param_reader.hpp"
#include "model/units.hpp"

namespace dive::config {

WatchdogConfig load_watchdog_config(const std::string& dir) {
  using model::deg_from_rad;
  using model::rad_from_deg;
  WatchdogConfig c;
  auto& s = c.supervisor;
  const std::string file = dir + "/watchdog.yaml";
  ParamReader root(load_yaml_file(file, true), file, "");
  auto d = root.child("detectors");
  d.number("status_deadline_s", s.status_deadline_s, 0.001, 60.0, "s");
  d.number("state_timeout_s", s.state_timeout_s, 0.01, 600.0, "s");
  d.number("saturation_hold_s", s.saturation_hold_s, 0.0, 3600.0, "s");
  d.number("tracking_envelope_m", s.tracking_envelope_m, 0.01, 1000.0, "m");
  d.number("tracking_clear_m", s.tracking_clear_m, 0.0, 1000.0, "m");
  d.number("tracking_hold_s", s.tracking_hold_s, 0.0, 3600.0, "s");
  d.number("prediction_error_bound", s.prediction_error_bound, 1e-6, 1e6, "controller units");
  d.number("prediction_error_clear", s.prediction_error_clear, 0.0, 1e6, "controller units");
  d.number("prediction_error_hold_s", s.prediction_error_hold_s, 0.0, 3600.0, "s");
  std::int64_t mask = s.pinned_mask;
  d.integer("pinned_mask", mask, 0, 63);
  s.pinned_mask = static_cast<unsigned>(mask);
  d.number("pinned_hold_s", s.pinned_hold_s, 0.0, 3600.0, "s");
  d.number("progress_floor_m", s.progress_floor_m, 0.01, 1000.0, "m");
  d.number("progress_window_s", s.progress_window_s, 0.1, 3600.0, "s");
  d.number("clear_hold_s", s.clear_hold_s, 0.0, 3600.0, "s");
  d.reject_unknown();
  auto l = root.child("operating_limits");
  double max_pitch_deg = deg_from_rad(s.max_pitch_rad);
  l.number("max_pitch_deg", max_pitch_deg, 0.1, 89.0, "deg");
  s.max_pitch_rad = rad_from_deg(max_pitch_deg);
  l.number("min_depth_m", s.min_depth_m, -100.0, 10000.0, "m");
  l.number("max_depth_m", s.max_depth_m, 0.0, 10000.0, "m");
  l.number("max_depth_rate_mps", s.max_depth_rate_mps, 0.001, 100.0, "m/s");
  l.number("target_margin_m", s.target_margin_m, 0.0, 100.0, "m");
  l.number("surface_target_margin_m", s.surface_target_margin_m, 0.0, 100.0, "m");
  l.number("hold_s", s.limit_hold_s, 0.0, 3600.0, "s");
  l.reject_unknown();
  auto m = root.child("modes");
  m.number("backup_grace_s", s.backup_grace_s, 0.0, 3600.0, "s");
  m.number("recovery_s", s.recovery_s, 0.0, 3600.0, "s");
  double bumpless_deg = deg_from_rad(s.bumpless_max_step_rad);
  m.number("bumpless_max_step_deg", bumpless_deg, 0.01, 60.0, "deg");
  s.bumpless_max_step_rad = rad_from_deg(bumpless_deg);
  m.number("bumpless_filter_s", s.bumpless_filter_s, 0.0, 60.0, "s");
  m.boolean("require_operator_ack", s.require_operator_ack);
  m.boolean("start_in_backup", s.start_in_backup);
  std::int64_t recoveries = s.max_auto_recoveries;
  m.integer("max_auto_recoveries", recoveries, 0, 1000);
  s.max_auto_recoveries = static_cast<int>(recoveries);
  m.number("recovery_window_s", s.recovery_window_s, 0.0, 86400.0, "s");
  m.reject_unknown();
  // The backup's Bryson weights in SI (m, m/s, deg); the controller works in the paper's ft and rad.
  auto b = root.child("backup");
  auto& bp = c.backup;
  double heave_mps = model::mps_from_ftps(bp.max_heave_ftps), depth_error_m = model::m_from_ft(bp.max_depth_error_ft);
  double pitch_deg = deg_from_rad(bp.max_pitch_rad), rate_degps = deg_from_rad(bp.max_pitch_rate_radps);
  double plane_deg = deg_from_rad(bp.max_plane_rad);
  b.number("max_heave_mps", heave_mps, 3e-5, 30.0, "m/s");
  b.number("max_pitch_deg", pitch_deg, 1e-3, 90.0, "deg");
  b.number("max_pitch_rate_degps", rate_degps, 1e-4, 90.0, "deg/s");
  b.number("max_depth_error_m", depth_error_m, 3e-4, 300.0, "m");
  b.number("max_plane_deg", plane_deg, 0.1, 90.0, "deg");
  b.retired("max_heave_ftps", "config files are in SI: use max_heave_mps");
  b.retired("max_depth_error_ft", "config files are in SI: use max_depth_error_m");
  b.retired("plane_limit_deg", "the one plane limit is plant.yaml 'plant.plane_limit_deg'");
  bp.max_heave_ftps = model::ftps_from_mps(heave_mps);
  bp.max_depth_error_ft = model::ft_from_m(depth_error_m);
  bp.max_pitch_rad = rad_from_deg(pitch_deg);
  bp.max_pitch_rate_radps = rad_from_deg(rate_degps);
  bp.max_plane_rad = rad_from_deg(plane_deg);
  b.number("design_dt_s", bp.design_dt_s, 1e-3, 1.0, "s");
  b.number("reference_omega_radps", bp.reference.omega1_radps, 1e-4, 10.0, "rad/s");
  bp.reference.omega2_radps = bp.reference.omega1_radps;
  b.reject_unknown();
  root.reject_unknown();
  // The backup saturates its planes where the actuator does: one plane limit, plant.yaml's.
  bp.plane_limit_rad = rad_from_deg(load_sim_config(dir).plant.plane_limit_deg);
  if (auto e = s.validate(); !e.empty()) throw ConfigError(file + ": " + e);
  if (auto e = bp.validate(); !e.empty()) throw ConfigError(file + ": backup." + e);
  return c;
}

}  // namespace dive::config
