#include "node/service_config.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "config/config_loader.hpp"
#include "config/param_reader.hpp"
#include "config/watchdog_config.hpp"
#include "dds/qos_config.hpp"

namespace dive::node {
namespace {

using config::ConfigError;

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// "<file>: <key>: <why> (allowed: <allowed>)", the ParamReader format, for a check across files.
[[noreturn]] void fail(const std::string& file, const std::string& key, const std::string& why,
                       const std::string& allowed) {
  throw ConfigError(file + ": " + key + ": " + why + " (allowed: " + allowed + ")");
}

const dds::QosProfile& profile(const dds::QosProfiles& qos, const std::string& name, const std::string& file) {
  if (auto it = qos.find(name); it != qos.end()) return it->second;
  fail(file, "profiles." + name, "missing: the services need this profile", "a profile named '" + name + "'");
}

}  // namespace

// Every target the autopilot accepts must be flyable without the watchdog calling it an operating-limit
// violation: the accepted range lies inside the watchdog's depth limits, by target_margin_m at the deep end
// (room for the sea's tracking error at the edge) and by surface_target_margin_m at the surface (a surfacing
// lands on 0 m without crossing it), and the rate the autopilot may ask for is below the watchdog's.
void check_inside_watchdog_limits(const AutopilotServiceParams& a, const supervision::SupervisorParams& w,
                                  const std::string& file) {
  const std::string surface_margin = "watchdog.yaml operating_limits.surface_target_margin_m (" +
                                     num(w.surface_target_margin_m) + " m)";
  const std::string margin = "watchdog.yaml operating_limits.target_margin_m (" + num(w.target_margin_m) + " m)";
  // The range is derived from these very values (load_service_config): a nanometre allows its rounding
  // (-0.05 m + 1.05 m is 0.9999999999999999 m).
  constexpr double kRoundingM = 1e-9;
  if (a.min_depth_m - w.surface_target_margin_m < w.min_depth_m - kRoundingM)
    fail(file, "autopilot.min_depth_m", num(a.min_depth_m) + " m is too shallow",
         ">= watchdog.yaml operating_limits.min_depth_m (" + num(w.min_depth_m) + " m) plus " + surface_margin);
  if (a.max_depth_m + w.target_margin_m > w.max_depth_m + kRoundingM)
    fail(file, "autopilot.max_depth_m", num(a.max_depth_m) + " m is too deep",
         "<= watchdog.yaml operating_limits.max_depth_m (" + num(w.max_depth_m) + " m) minus " + margin);
  if (!(a.max_depth_rate_mps < w.max_depth_rate_mps))
    fail(file, "autopilot.max_depth_rate_mps", num(a.max_depth_rate_mps) + " m/s is not below the watchdog's limit",
         "< watchdog.yaml operating_limits.max_depth_rate_mps (" + num(w.max_depth_rate_mps) + " m/s)");
}

void check_command_strengths(const dds::QosProfiles& qos, const std::string& dir) {
  const std::string file = dir + "/qos.yaml";
  const auto& backup = profile(qos, "command_backup", file);
  const auto& autopilot = profile(qos, "command", file);
  const auto& override_ = profile(qos, "command_override", file);
  // Exclusive: the plant follows the strongest live writer. Shared, for all three: sequenced lockstep, where
  // the plant sees every answer and picks by the writer's strength per step (node::sequenced_lockstep).
  for (const auto& [name, p] : {std::pair{"command_backup", &backup}, {"command", &autopilot}, {"command_override", &override_}})
    if (p->ownership != autopilot.ownership)
      fail(file, std::string("profiles.") + name + ".ownership",
           "the command writers arbitrate by strength, all exclusive or (sequenced lockstep) all shared",
           std::string("as profiles.command.ownership (") +
               (autopilot.ownership == dds::Ownership::Exclusive ? "exclusive" : "shared") + ")");
  if (!(backup.ownership_strength < autopilot.ownership_strength))
    fail(file, "profiles.command_backup.strength",
         std::to_string(backup.ownership_strength) + " does not leave the planes to the autopilot",
         "< profiles.command.strength (" + std::to_string(autopilot.ownership_strength) + ")");
  if (!(autopilot.ownership_strength < override_.ownership_strength))
    fail(file, "profiles.command_override.strength",
         std::to_string(override_.ownership_strength) + " cannot take the planes from a live autopilot",
         "> profiles.command.strength (" + std::to_string(autopilot.ownership_strength) + ")");
}

void check_plant_step(const PlantServiceParams& plant, const model::DisturbanceParams& d, const std::string& dir) {
  const double step_s = 1.0 / plant.rate_hz;
  const double ratio = step_s / d.noise_sample_time_s;  // > 1: several holds per step; < 1: several steps per hold
  const double whole = ratio >= 1.0 ? ratio : 1.0 / ratio;
  constexpr double kRelativeTolerance = 1e-6;  // decimal rates and hold times are not exact in binary
  if (std::abs(whole - std::round(whole)) > kRelativeTolerance * whole)
    fail(dir + "/services.yaml", "plant.rate_hz",
         num(plant.rate_hz) + " Hz steps the plant every " + num(step_s) +
             " s, not a whole multiple or fraction of the noise hold time",
         "a rate whose step is n or 1/n times plant.yaml disturbance.noise_sample_time_s (" +
             num(d.noise_sample_time_s) + " s), e.g. " + num(1.0 / d.noise_sample_time_s) + " or " +
             num(0.5 / d.noise_sample_time_s) + " Hz");
}

void check_watchdog_deadlines(const supervision::SupervisorParams& w, const dds::QosProfiles& qos,
                              const std::string& dir) {
  const std::string qos_file = dir + "/qos.yaml", wd_file = dir + "/watchdog.yaml";
  for (const auto& [topic, key, deadline_s] :
       {std::tuple{"autopilot_status", "detectors.status_deadline_s", w.status_deadline_s},
        {"state", "detectors.state_timeout_s", w.state_timeout_s}}) {
    const double qos_deadline_s = profile(qos, topic, qos_file).deadline_s;
    if (!(qos_deadline_s > 0.0))
      fail(qos_file, std::string("profiles.") + topic + ".deadline_s",
           "0 (infinite): the watchdog judges this topic's writer by its deadline (watchdog.yaml " + std::string(key) + ")",
           "a finite deadline in (0, " + num(deadline_s) + "] s");
    if (deadline_s < qos_deadline_s)
      fail(wd_file, key,
           num(deadline_s) + " s is shorter than the " + topic + " topic's QoS deadline: a healthy writer may be that late",
           ">= qos.yaml profiles." + std::string(topic) + ".deadline_s (" + num(qos_deadline_s) + " s)");
  }
}

// The lockstep back-pressure bounds what a reader may lag only if its period fits in the state writer's
// history, and it must never hold the autopilot's next state back so long that the watchdog calls the
// autopilot late (its status deadline is wall time).
void check_lockstep_pacing(const PlantServiceParams& plant, const supervision::SupervisorParams& w,
                           const dds::QosProfiles& qos, const std::string& dir) {
  const int history = profile(qos, "state", dir + "/qos.yaml").writer_history_depth;
  if (plant.lockstep_ack_period_steps >= history)
    fail(dir + "/services.yaml", "plant.lockstep_ack_period_steps",
         std::to_string(plant.lockstep_ack_period_steps) + " steps do not fit in the state writer's history",
         "< qos.yaml profiles.state.writer_depth (" + std::to_string(history) + ")");
  if (!(plant.lockstep_ack_timeout_s < w.status_deadline_s / 2.0))
    fail(dir + "/services.yaml", "plant.lockstep_ack_timeout_s",
         num(plant.lockstep_ack_timeout_s) + " s could hold a state back past the autopilot's status deadline",
         "< half of watchdog.yaml detectors.status_deadline_s (" + num(w.status_deadline_s / 2.0) + " s)");
}

void check_safe_planes(const PlantServiceParams& plant, double plane_limit_deg, const std::string& dir) {
  for (const auto& [key, angle_deg] : {std::pair{"plant.safe_bow_deg", plant.safe_bow_deg},
                                       {"plant.safe_stern_deg", plant.safe_stern_deg}})
    if (std::abs(angle_deg) > plane_limit_deg)
      fail(dir + "/services.yaml", key, num(angle_deg) + " deg is beyond the planes' travel",
           "[-" + num(plane_limit_deg) + ", " + num(plane_limit_deg) + "] deg, plant.yaml plant.plane_limit_deg");
}

namespace {
void read_security(config::ParamReader& root, SecurityParams& s) {
  auto sec = root.child("security");
  sec.text("keystore", s.keystore);
  sec.boolean("insecure", s.insecure);
  sec.number("expiry_warning_s", s.expiry_warning_s, 0.0, 10.0 * 365.0 * 86400.0, "s");
  sec.reject_unknown();
}

// Priorities 1..99: the SCHED_FIFO range on Linux (sched_get_priority_min/max).
constexpr std::int64_t kFifoPriorityMin = 1, kFifoPriorityMax = 99;
constexpr std::uint64_t kPrefaultStackMaxBytes = 64ull << 20;  // the stack ulimit is 8 MiB by default

void read_realtime_service(config::ParamReader& section, const std::string& service, RealtimeParams& r) {
  auto s = section.child(service);
  s.integer("priority", r.priority, kFifoPriorityMin, kFifoPriorityMax);
  s.integer("dds_threads_priority", r.dds_threads_priority, 0, kFifoPriorityMax);  // 0: leave SCHED_OTHER
  s.boolean("lock_memory", r.lock_memory);
  s.unsigned_integer("prefault_stack_bytes", r.prefault_stack_bytes);
  if (r.prefault_stack_bytes > kPrefaultStackMaxBytes)
    s.fail("prefault_stack_bytes", std::to_string(r.prefault_stack_bytes) + " bytes is beyond any stack ulimit",
           "0 .. " + std::to_string(kPrefaultStackMaxBytes));
  s.reject_unknown();
}

// A bound below a millisecond would refuse the stamps of hosts NTP keeps in step; beyond a minute it
// would refuse nothing a clock can be wrong by and still be called synchronised.
constexpr double kMaxClockSkewMinS = 0.001, kMaxClockSkewMaxS = 60.0;
// Below a tenth of a second no discovery with DDS Security completes, so the wait would only delay and log;
// beyond ten minutes a service would sit out most of a soak's fault schedule without writing.
constexpr double kRecorderMatchMinS = 0.1, kRecorderMatchMaxS = 600.0;

void read_realtime(config::ParamReader& root, RealtimeServicesParams& r) {
  auto section = root.child("realtime");
  read_realtime_service(section, "plant", r.plant);
  read_realtime_service(section, "watchdog", r.watchdog);
  read_realtime_service(section, "autopilot", r.autopilot);
  section.reject_unknown();
}
}  // namespace

RealtimeParams load_realtime_params(const std::string& dir, const std::string& service) {
  RealtimeServicesParams r;
  const std::string file = dir + "/services.yaml";
  config::ParamReader root(config::load_yaml_file(file, true), file, "");
  read_realtime(root, r);
  if (service == "plant") return r.plant;
  if (service == "watchdog") return r.watchdog;
  if (service == "autopilot") return r.autopilot;
  throw std::invalid_argument("load_realtime_params: no realtime section for service '" + service + "'");
}

SecurityParams load_security_params(const std::string& dir) {
  SecurityParams s;
  const std::string file = dir + "/services.yaml";
  config::ParamReader root(config::load_yaml_file(file, true), file, "");
  read_security(root, s);
  return s;
}

ServiceConfig load_service_config(const std::string& dir) {
  using config::ParamReader;
  ServiceConfig c;
  const std::string file = dir + "/services.yaml";
  ParamReader root(config::load_yaml_file(file, true), file, "");
  auto p = root.child("plant");
  p.text("mode", c.plant.mode, {"realtime", "lockstep"});
  p.number("rate_hz", c.plant.rate_hz, kPlantRateMinHz, kPlantRateMaxHz, "Hz");
  p.number("time_multiplier", c.plant.time_multiplier, kTimeMultiplierMin, kTimeMultiplierMax, "1");
  p.number("command_timeout_s", c.plant.command_timeout_s, 0.001, 60.0, "s");
  // Range-checked against the plane limit below (check_safe_planes), not a literal here.
  p.number("safe_bow_deg", c.plant.safe_bow_deg, -90.0, 90.0, "deg");
  p.number("safe_stern_deg", c.plant.safe_stern_deg, -90.0, 90.0, "deg");
  p.number("lockstep_resend_s", c.plant.lockstep_resend_s, 0.001, 10.0, "s");
  std::int64_t ack_period = c.plant.lockstep_ack_period_steps;
  p.integer("lockstep_ack_period_steps", ack_period, 1, 100000);
  c.plant.lockstep_ack_period_steps = static_cast<int>(ack_period);
  p.number("lockstep_ack_timeout_s", c.plant.lockstep_ack_timeout_s, 0.001, 10.0, "s");
  p.number("initial_depth_m", c.plant.initial_depth_m, 0.0, 1000.0, "m");
  p.number("status_period_s", c.plant.status_period_s, 0.01, 3600.0, "s");
  p.reject_unknown();
  auto a = root.child("autopilot");
  const std::string one_depth = "the one depth range is watchdog.yaml operating_limits.[min,max]_depth_m; the autopilot "
                                "accepts targets operating_limits.surface_target_margin_m and target_margin_m inside it";
  a.retired("min_depth_m", one_depth);
  a.retired("max_depth_m", one_depth);
  a.number("max_depth_rate_mps", c.autopilot.max_depth_rate_mps, 0.001, 100.0, "m/s");
  a.number("max_reference_age_s", c.autopilot.max_reference_age_s, 0.001, 86400.0, "s");
  a.number("min_dt_s", c.autopilot.min_dt_s, 1e-6, 1.0, "s");
  a.number("max_dt_s", c.autopilot.max_dt_s, 1e-4, 10.0, "s");
  a.reject_unknown();
  auto cli = root.child("cli");
  cli.number("settle_band", c.cli.settle_band, 1e-4, 0.5, "1");
  cli.number("settle_band_min_m", c.cli.settle_band_min_m, 0.0, 100.0, "m");
  cli.number("settle_hold_s", c.cli.settle_hold_s, 0.0, 3600.0, "s");
  cli.number("discovery_timeout_s", c.cli.discovery_timeout_s, 0.1, 600.0, "s");
  cli.reject_unknown();
  read_security(root, c.security);
  read_realtime(root, c.realtime);
  auto w = root.child("wire");
  w.number("max_clock_skew_s", c.wire.max_clock_skew_s, kMaxClockSkewMinS, kMaxClockSkewMaxS, "s");
  w.reject_unknown();
  auto rec = root.child("recorder");
  rec.number("match_timeout_s", c.recorder.match_timeout_s, kRecorderMatchMinS, kRecorderMatchMaxS, "s");
  rec.reject_unknown();
  root.reject_unknown();
  if (c.autopilot.min_dt_s >= c.autopilot.max_dt_s)
    fail(file, "autopilot.min_dt_s", num(c.autopilot.min_dt_s) + " s is not below autopilot.max_dt_s",
         "< " + num(c.autopilot.max_dt_s) + " s");

  // The other files, and the checks across them (each file also validates itself as it loads).
  const sim::SimConfig sim = config::load_sim_config(dir);
  const config::WatchdogConfig wd = config::load_watchdog_config(dir);
  const dds::QosProfiles qos = dds::load_qos_profiles(dir + "/qos.yaml");
  const auto& limits = wd.supervisor;
  c.autopilot.min_depth_m = limits.min_depth_m + limits.surface_target_margin_m;
  c.autopilot.max_depth_m = limits.max_depth_m - limits.target_margin_m;
  if (!(c.autopilot.min_depth_m < c.autopilot.max_depth_m))
    fail(dir + "/watchdog.yaml", "operating_limits.target_margin_m",
         num(limits.target_margin_m) + " m leaves the autopilot no depth range inside the operating limits",
         "< max_depth_m - min_depth_m - surface_target_margin_m (" +
             num(limits.max_depth_m - limits.min_depth_m - limits.surface_target_margin_m) + " m)");
  check_inside_watchdog_limits(c.autopilot, limits, file);
  check_safe_planes(c.plant, sim.plant.plane_limit_deg, dir);
  check_plant_step(c.plant, sim.disturbance, dir);
  check_watchdog_deadlines(limits, qos, dir);
  check_lockstep_pacing(c.plant, limits, qos, dir);
  check_command_strengths(qos, dir);
  return c;
}

}  // namespace dive::node
