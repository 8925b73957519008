#pragma once
// Service-level settings (rates, clock mode, operating limits, timeouts) from config/services.yaml.
#include <string>

#include "config/watchdog_config.hpp"
#include "dds/qos.hpp"
#include "model/disturbance.hpp"
#include "node/realtime.hpp"
#include "supervision/supervisor.hpp"

namespace dive::node {

// The ranges services.yaml allows for plant.rate_hz and plant.time_multiplier; a PlantStatus on the wire
// is held to the same ones (node::invalid_reason): a plant cannot be configured outside them.
inline constexpr double kPlantRateMinHz = 1.0, kPlantRateMaxHz = 1000.0;
inline constexpr double kTimeMultiplierMin = 0.01, kTimeMultiplierMax = 1000.0;

struct PlantServiceParams {
  std::string mode = "realtime";     // realtime | lockstep
  double rate_hz = 50.0;             // state publication / plant step rate
  double time_multiplier = 1.0;      // realtime only: simulated seconds per wall second
  double command_timeout_s = 0.5;    // no valid command for this long -> planes to the safe angles
  double safe_bow_deg = 0.0, safe_stern_deg = 0.0;
  double lockstep_resend_s = 0.2;    // lockstep: republish the state if no command arrived (late joiners)
  // Lockstep back-pressure: every this many states the plant waits (at most lockstep_ack_timeout_s of wall
  // time) until every reliable reader acknowledged them, so a reader that lags by less than the state
  // writer's history loses nothing at any speed-up.
  int lockstep_ack_period_steps = 256;
  double lockstep_ack_timeout_s = 0.1;
  double initial_depth_m = 0.0;
  double status_period_s = 1.0;      // PlantStatus every this many wall s (and at once on a source change)
};

struct AutopilotServiceParams {
  // Operating range for references. Not keys of services.yaml: the one max (and min) depth is the
  // watchdog's operating limit (watchdog.yaml operating_limits.[min,max]_depth_m), and the autopilot
  // accepts targets surface_target_margin_m / target_margin_m inside it (load_service_config derives these two).
  double min_depth_m = 0.0;
  double max_depth_m = 299.0;
  // Reference rate limit for requests that carry max_depth_rate_mps = 0 (operator commands), and the
  // largest rate a request may ask for. 0.25 m/s: level-pitch heave with the bow held at its 30 deg
  // limit is 0.28 m/s (steady Z and M balance of the plant), the paper's 30 ft step peaks at 0.205 m/s
  // (unchanged), and the watchdog's operating limit (2 m/s) stays far away.
  double max_depth_rate_mps = 0.25;
  double max_reference_age_s = 10.0; // a reference stamped longer ago than this is stale
  double min_dt_s = 1e-4, max_dt_s = 0.2;  // dt from state sim time, clamped; outside: sample skipped
};

struct CliParams {
  double settle_band = 0.02;         // |h - h*| <= band * h* counts as inside (paper: 2 %)
  double settle_band_min_m = 0.1;    // ... but never narrower than this: 2 % of a surface target (0 m) is 0
  double settle_hold_s = 20.0;       // inside for this long (simulated) = settled
  double discovery_timeout_s = 5.0;
};

// What every receiver holds samples from the wire to (node/wire.hpp, docs/wire-validation.md).
struct WireParams {
  // A stamp may lead the receiver's wall clock by this much before it is refused. NTP keeps hosts on
  // one network within milliseconds of each other; a host that never synchronised is off by seconds
  // or more. 1 s tolerates a poorly synchronised host and still refuses an unsynchronised one, far
  // below the 10 s after which a reference is stale (autopilot.max_reference_age_s).
  double max_clock_skew_s = 1.0;
};

// --wait-for-recorder (node/recorder_wait.hpp): how long a service waits for dive-record's readers on its
// writers before its first write. A restarted service on a loaded host with DDS Security on was matched by
// the running recorder within about a second; 10 s leaves room for that and still bounds how long a lockstep
// plant waits for a restarted watchdog whose recorder never comes.
struct RecorderWaitParams {
  double match_timeout_s = 10.0;
};

// DDS Security defaults for every program (the --keystore / --insecure options and their env vars
// override them, see node/cli_options.hpp).
struct SecurityParams {
  std::string keystore;   // keystore root; relative = against the current directory; empty = none
  bool insecure = false;  // true runs without DDS Security (logged loudly); never in a real vehicle
  double expiry_warning_s = 30.0 * 86400.0;  // an identity this close to its end is reported as a warning
};

// services.yaml 'realtime': what --realtime / DIVE_REALTIME does for each service (node/realtime.hpp).
struct RealtimeServicesParams {
  // Cyclone's threads at 60, below every loop: its recv thread delivers each sample, and left SCHED_OTHER
  // it kept the state->command p99 under load at 4.2 ms against 0.6 ms (docs/realtime.md).
  static constexpr std::int64_t kDdsThreadsPriority = 60;
  RealtimeParams plant{.priority = 80, .dds_threads_priority = kDdsThreadsPriority};     // the vehicle's clock
  RealtimeParams watchdog{.priority = 75, .dds_threads_priority = kDdsThreadsPriority};  // above what it supervises
  RealtimeParams autopilot{.priority = 70, .dds_threads_priority = kDdsThreadsPriority};
};

struct ServiceConfig {
  PlantServiceParams plant;
  AutopilotServiceParams autopilot;
  CliParams cli;
  SecurityParams security;
  RealtimeServicesParams realtime;
  WireParams wire;
  RecorderWaitParams recorder;
};

// Reads <dir>/services.yaml over the defaults; throws config::ConfigError naming the key. Also loads
// plant.yaml, autopilot.yaml, watchdog.yaml and qos.yaml, derives the autopilot's depth range from the
// watchdog's limits and runs the checks across files below: every service calls this at start-up, so a
// bad value in any of them exits 2 there.
ServiceConfig load_service_config(const std::string& config_dir);

// Only the 'security' section of <dir>/services.yaml (validated the same way).
SecurityParams load_security_params(const std::string& config_dir);

// Only 'realtime.<service>' (service: plant | autopilot | watchdog) of <dir>/services.yaml, validated as
// load_service_config validates the whole section.
RealtimeParams load_realtime_params(const std::string& config_dir, const std::string& service);

// Checks across config files. Each throws config::ConfigError "<file>: <key>: <why> (allowed: ...)";
// `dir` is the config directory the files are named in.

// Throws when the autopilot's accepted depth range is not inside the watchdog's depth limits by their
// target margin, or its rate limit not below the watchdog's.
void check_inside_watchdog_limits(const AutopilotServiceParams& autopilot, const supervision::SupervisorParams& watchdog,
                                  const std::string& file);

// qos.yaml: the command writers' ownership strengths are ordered backup < autopilot < override
// (command_backup < command < command_override) and all three profiles are exclusive: the backup takes
// the planes only when the autopilot's writer is gone, the override beats a live autopilot.
void check_command_strengths(const dds::QosProfiles& qos, const std::string& dir);

// services.yaml plant.rate_hz against plant.yaml disturbance.noise_sample_time_s: the plant step
// (1 / rate_hz) is a whole multiple or a whole fraction of the noise hold time, so noise hold
// boundaries fall on plant steps (the regime model::FilteredNoise is tested in: 1, 10, 20, 50 ms steps
// over the 10 ms hold).
void check_plant_step(const PlantServiceParams& plant, const model::DisturbanceParams& disturbance,
                      const std::string& dir);

// watchdog.yaml detectors against qos.yaml: the watchdog's autopilot-status deadline is not shorter than
// the autopilot_status topic's QoS deadline, and its state timeout not shorter than the state topic's
// (a writer only promises one sample per QoS deadline period; a watchdog judging sooner trips on a
// healthy writer). Both QoS deadlines must be finite (> 0) for the watchdog to judge against them.
void check_watchdog_deadlines(const supervision::SupervisorParams& watchdog, const dds::QosProfiles& qos,
                              const std::string& dir);

// services.yaml plant.safe_bow_deg / safe_stern_deg within the one plane limit (plant.yaml
// plant.plane_limit_deg): the safe angles are where the actuator can go.
void check_safe_planes(const PlantServiceParams& plant, double plane_limit_deg, const std::string& dir);

}  // namespace dive::node
