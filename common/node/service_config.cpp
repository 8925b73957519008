#include "node/service_config.hpp"

#include "config/param_reader.hpp"

namespace dive::node {

ServiceConfig load_service_config(const std::string& dir) {
  using config::ParamReader;
  ServiceConfig c;
  const std::string file = dir + "/services.yaml";
  ParamReader root(config::load_yaml_file(file, true), file, "");
  auto p = root.child("plant");
  p.text("mode", c.plant.mode, {"realtime", "lockstep"});
  p.number("rate_hz", c.plant.rate_hz, 1.0, 1000.0, "Hz");
  p.number("time_multiplier", c.plant.time_multiplier, 0.01, 1000.0, "1");
  p.number("command_timeout_s", c.plant.command_timeout_s, 0.001, 60.0, "s");
  p.number("safe_bow_deg", c.plant.safe_bow_deg, -30.0, 30.0, "deg");
  p.number("safe_stern_deg", c.plant.safe_stern_deg, -30.0, 30.0, "deg");
  p.number("lockstep_resend_s", c.plant.lockstep_resend_s, 0.001, 10.0, "s");
  p.number("initial_depth_m", c.plant.initial_depth_m, 0.0, 1000.0, "m");
  p.reject_unknown();
  auto a = root.child("autopilot");
  a.number("min_depth_m", c.autopilot.min_depth_m, 0.0, 1000.0, "m");
  a.number("max_depth_m", c.autopilot.max_depth_m, 0.0, 1000.0, "m");
  a.number("max_reference_age_s", c.autopilot.max_reference_age_s, 0.001, 86400.0, "s");
  a.number("min_dt_s", c.autopilot.min_dt_s, 1e-6, 1.0, "s");
  a.number("max_dt_s", c.autopilot.max_dt_s, 1e-4, 10.0, "s");
  a.reject_unknown();
  auto cli = root.child("cli");
  cli.number("settle_band", c.cli.settle_band, 1e-4, 0.5, "1");
  cli.number("settle_hold_s", c.cli.settle_hold_s, 0.0, 3600.0, "s");
  cli.number("discovery_timeout_s", c.cli.discovery_timeout_s, 0.1, 600.0, "s");
  cli.reject_unknown();
  root.reject_unknown();
  if (c.autopilot.min_depth_m >= c.autopilot.max_depth_m)
    throw config::ConfigError(file + ": 'autopilot.min_depth_m' must be below 'autopilot.max_depth_m'");
  if (c.autopilot.min_dt_s >= c.autopilot.max_dt_s)
    throw config::ConfigError(file + ": 'autopilot.min_dt_s' must be below 'autopilot.max_dt_s'");
  return c;
}

}  // namespace dive::node
