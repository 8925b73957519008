#pragma once
// Service-level settings (rates, clock mode, operating limits, timeouts) from config/services.yaml.
#include <string>

namespace dive::node {

struct PlantServiceParams {
  std::string mode = "realtime";     // realtime | lockstep
  double rate_hz = 50.0;             // state publication / plant step rate
  double time_multiplier = 1.0;      // realtime only: simulated seconds per wall second
  double command_timeout_s = 0.5;    // no valid command for this long -> planes to the safe angles
  double safe_bow_deg = 0.0, safe_stern_deg = 0.0;
  double lockstep_resend_s = 0.2;    // lockstep: republish the state if no command arrived (late joiners)
  double initial_depth_m = 0.0;
};

struct AutopilotServiceParams {
  double min_depth_m = 0.0;          // operating range for references
  double max_depth_m = 300.0;
  double max_reference_age_s = 10.0; // a reference stamped longer ago than this is stale
  double min_dt_s = 1e-4, max_dt_s = 0.2;  // dt from state sim time, clamped; outside: sample skipped
};

struct CliParams {
  double settle_band = 0.02;         // |h - h*| <= band * h* counts as inside (paper: 2 %)
  double settle_hold_s = 20.0;       // inside for this long (simulated) = settled
  double discovery_timeout_s = 5.0;
};

struct ServiceConfig {
  PlantServiceParams plant;
  AutopilotServiceParams autopilot;
  CliParams cli;
};

// Reads <dir>/services.yaml over the defaults; throws config::ConfigError naming the key.
ServiceConfig load_service_config(const std::string& config_dir);

}  // namespace dive::node
