#include "node/wire.hpp"

#include <spdlog/spdlog.h>

#include "dds/error.hpp"
#include "node/service_config.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <type_traits>
#include <vector>

namespace dive::node {

model::PlantState plant_state_from(const dive_VehicleState& s) {
  return {s.heave_velocity_mps * kFtPerM, s.pitch_rad, s.pitch_rate_radps, s.depth_m * kFtPerM};
}

void fill_vehicle_state(dive_VehicleState& out, const model::PlantState& s, const model::PlaneAngles& applied,
                        double speed_ftps) {
  out.depth_m = s.depth_ft * kMPerFt;
  out.pitch_rad = s.pitch_rad;
  out.heave_velocity_mps = s.heave_ftps * kMPerFt;
  out.depth_rate_mps = (s.heave_ftps * std::cos(s.pitch_rad) - speed_ftps * std::sin(s.pitch_rad)) * kMPerFt;
  out.pitch_rate_radps = s.pitch_rate_radps;
  out.bow_applied_rad = applied.bow_rad;
  out.stern_applied_rad = applied.stern_rad;
}

bool finite(const dive_HydroplaneCommand& c) { return std::isfinite(c.bow_rad) && std::isfinite(c.stern_rad); }

bool finite(const dive_VehicleState& s) {
  return std::isfinite(s.depth_m) && std::isfinite(s.pitch_rad) && std::isfinite(s.heave_velocity_mps) &&
         std::isfinite(s.depth_rate_mps) && std::isfinite(s.pitch_rate_radps);
}

bool valid_utf8(std::string_view text) {
  std::size_t i = 0;
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  while (i < text.size()) {
    const unsigned char b = byte(i);
    std::size_t len;
    std::uint32_t cp;
    if (b < 0x80) {
      ++i;
      continue;
    } else if ((b & 0xE0) == 0xC0) {
      len = 2, cp = b & 0x1F;
    } else if ((b & 0xF0) == 0xE0) {
      len = 3, cp = b & 0x0F;
    } else if ((b & 0xF8) == 0xF0) {
      len = 4, cp = b & 0x07;
    } else {
      return false;
    }
    if (i + len > text.size()) return false;
    for (std::size_t k = 1; k < len; ++k) {
      if ((byte(i + k) & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (byte(i + k) & 0x3F);
    }
    constexpr std::uint32_t kMinForLength[] = {0, 0, 0x80, 0x800, 0x10000};
    if (cp < kMinForLength[len] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    i += len;
  }
  return true;
}

std::string sanitized_utf8(std::string_view text) {
  std::string out;
  std::size_t i = 0;
  while (i < text.size()) {
    // The longest valid prefix of 1..4 bytes starting here, else one '?' for this byte.
    std::size_t len = 0;
    for (std::size_t n = 1; n <= 4 && i + n <= text.size(); ++n)
      if (valid_utf8(text.substr(i, n))) {
        len = n;
        break;
      }
    if (len == 0) {
      out += '?';
      ++i;
    } else {
      out.append(text.substr(i, len));
      i += len;
    }
  }
  return out;
}

namespace {
// Each check returns "" or "<field> <why>".
std::string finite_in(const char* field, double v, double lo, double hi) {
  if (!std::isfinite(v)) return std::string(field) + " is not finite";
  if (v < lo || v > hi) return fmt::format("{} {} outside [{}, {}]", field, v, lo, hi);
  return {};
}
template <std::size_t N>
std::string string_ok(const char* field, const char (&chars)[N]) {
  return valid_string(chars) ? std::string{} : std::string(field) + " is not NUL-terminated UTF-8";
}
std::string first(std::initializer_list<std::string> reasons) {
  for (const auto& r : reasons)
    if (!r.empty()) return r;
  return {};
}
}  // namespace

std::string invalid_reason(const dive_VehicleState& s, const WireLimits& limits) {
  const double a = limits.plane_angle_max_rad * (1.0 + 1e-9);  // saturated exactly at the limit
  return first({string_ok("vehicle_id", s.vehicle_id), finite_in("sim_time_s", s.sim_time_s, 0.0, kSimTimeMaxS),
                finite_in("depth_m", s.depth_m, -kDepthMaxAbsM, kDepthMaxAbsM),
                finite_in("pitch_rad", s.pitch_rad, -kPitchMaxRad, kPitchMaxRad),
                finite_in("heave_velocity_mps", s.heave_velocity_mps, -kSpeedMaxMps, kSpeedMaxMps),
                finite_in("depth_rate_mps", s.depth_rate_mps, -kSpeedMaxMps, kSpeedMaxMps),
                finite_in("pitch_rate_radps", s.pitch_rate_radps, -kAngularRateMaxRadps, kAngularRateMaxRadps),
                finite_in("bow_applied_rad", s.bow_applied_rad, -a, a),
                finite_in("stern_applied_rad", s.stern_applied_rad, -a, a)});
}

std::string invalid_reason(const dive_HydroplaneCommand& c) {
  return first({string_ok("vehicle_id", c.vehicle_id), string_ok("source_id", c.source_id),
                finite_in("bow_rad", c.bow_rad, -kCommandAngleMaxRad, kCommandAngleMaxRad),
                finite_in("stern_rad", c.stern_rad, -kCommandAngleMaxRad, kCommandAngleMaxRad)});
}

std::string invalid_reason(const dive_DepthReference& r) {
  // The operating depth range is the autopilot's to judge (reference_gate names the range); here
  // only what no request can be: non-finite or negative values.
  return first({string_ok("vehicle_id", r.vehicle_id),
                finite_in("target_depth_m", r.target_depth_m, -kDepthMaxAbsM, kDepthMaxAbsM),
                finite_in("command_omega_radps", r.command_omega_radps, 0.0, kAngularRateMaxRadps),
                finite_in("max_depth_rate_mps", r.max_depth_rate_mps, 0.0, kSpeedMaxMps)});
}

std::string invalid_reason(const dive_AutopilotStatus& s) {
  std::string r = first({string_ok("vehicle_id", s.vehicle_id), string_ok("last_reject_reason", s.last_reject_reason),
                         finite_in("target_depth_m", s.target_depth_m, -kDepthMaxAbsM, kDepthMaxAbsM),
                         finite_in("reference_depth_m", s.reference_depth_m, -kDepthMaxAbsM, kDepthMaxAbsM),
                         finite_in("bow_command_rad", s.bow_command_rad, -kCommandAngleMaxRad, kCommandAngleMaxRad),
                         finite_in("stern_command_rad", s.stern_command_rad, -kCommandAngleMaxRad, kCommandAngleMaxRad)});
  // Estimates and errors are the watchdog's evidence of a diverging law: a non-finite one is a
  // fault to detect (REASON_NON_FINITE), not a sample to drop, so they are not range-checked here.
  constexpr std::uint8_t kAllBounds = dive_BOUND_OMEGA_0 | dive_BOUND_OMEGA_1 | dive_BOUND_MU_0 | dive_BOUND_MU_1 |
                                      dive_BOUND_SIGMA_0 | dive_BOUND_SIGMA_1;
  if (r.empty() && (s.at_projection_bound & ~kAllBounds) != 0) r = "at_projection_bound has unknown bits";
  return r;
}

// An enum field from the wire may hold any 32-bit value; loading it as the enum type when it is not one
// of the enumerators is undefined (UBSan: "not a valid value for type 'dive_Reason'"), so read its bytes.
template <typename E>
long long raw_enum(const E& field) {
  std::underlying_type_t<E> raw;
  std::memcpy(&raw, &field, sizeof raw);
  return static_cast<long long>(raw);
}

std::string invalid_reason(const dive_SupervisorEvent& e) {
  std::string r = first({string_ok("vehicle_id", e.vehicle_id), string_ok("detail", e.detail)});
  if (r.empty() && (raw_enum(e.mode) < dive_MODE_NOMINAL || raw_enum(e.mode) > dive_MODE_SAFE))
    r = fmt::format("mode {} is not a Mode", raw_enum(e.mode));
  if (r.empty() && (raw_enum(e.reason) < dive_REASON_NONE || raw_enum(e.reason) > dive_REASON_TIME_RESET))
    r = fmt::format("reason {} is not a Reason", raw_enum(e.reason));
  return r;
}

std::string invalid_reason(const dive_OperatorRequest& q) {
  std::string r = string_ok("vehicle_id", q.vehicle_id);
  if (r.empty() && raw_enum(q.kind) != dive_OPERATOR_RESUME)
    r = fmt::format("kind {} is not an OperatorRequestKind", raw_enum(q.kind));
  return r;
}

namespace {
// The plant's own rules for its counters (PlantLane, PlantNode); "" when all hold.
std::string plant_counters_reason(const dive_PlantStatus& p) {
  const auto u = [](std::uint64_t v) { return static_cast<unsigned long long>(v); };
  // sim_time_s is step * (1 / rate_hz) in the plant: equal to rounding, far below a step.
  const double expected_s = static_cast<double>(p.step) / p.rate_hz;
  if (std::abs(p.sim_time_s - expected_s) > kSimTimePerStepTolerance * std::max(1.0, expected_s))
    return fmt::format("sim_time_s {} is not step {} / rate_hz {} ({} s)", p.sim_time_s, u(p.step), p.rate_hz, expected_s);
  // One overrun at most per realtime tick, and each tick steps the vehicle once.
  if (p.overruns > p.step) return fmt::format("overruns {} beyond step {}", u(p.overruns), u(p.step));
  if (p.lockstep && p.overruns != 0) return fmt::format("overruns {} in lockstep (it has no deadline)", u(p.overruns));
  if (p.source_changed_step > p.step)
    return fmt::format("source_changed_step {} beyond step {}", u(p.source_changed_step), u(p.step));
  // One measurement at start and one after each step: no more can have been dropped.
  if (p.sensor_dropped > p.step + 1)
    return fmt::format("sensor_dropped {} beyond the step + 1 = {} measurements", u(p.sensor_dropped), u(p.step + 1));
  if ((p.command_source_changes == 0) != (p.source_changed_ns == 0))
    return fmt::format("command_source_changes {} with source_changed_ns {} (0 exactly when it never changed)",
                       u(p.command_source_changes), p.source_changed_ns);
  if (p.foreign_command_writers > 0 && p.commands_foreign == 0)
    return fmt::format("foreign_command_writers {} without a foreign command", u(p.foreign_command_writers));
  if (!p.lockstep && p.holding) return "holding in realtime (hold points are lockstep only)";
  if (!p.lockstep && p.watchdog_writers > 0)
    return fmt::format("watchdog_writers {} in realtime (counted in sequenced lockstep only)", p.watchdog_writers);
  return {};
}
}  // namespace

std::string invalid_reason(const dive_PlantStatus& p) {
  const std::string r = first({string_ok("vehicle_id", p.vehicle_id), string_ok("command_source", p.command_source),
                               string_ok("previous_command_source", p.previous_command_source),
                               finite_in("sim_time_s", p.sim_time_s, 0.0, kSimTimeMaxS),
                               finite_in("rate_hz", p.rate_hz, kPlantRateMinHz, kPlantRateMaxHz),
                               finite_in("time_multiplier", p.time_multiplier, kTimeMultiplierMin, kTimeMultiplierMax)});
  // The counters are judged by step and rate_hz: only once those are sound.
  return r.empty() ? plant_counters_reason(p) : r;
}

StampLimits stamp_limits(double max_clock_skew_s) {
  return {static_cast<std::int64_t>(std::llround(max_clock_skew_s * 1e9))};
}

std::string stamp_reason(const char* field, std::int64_t stamp_ns, std::int64_t now_ns, const StampLimits& limits) {
  if (stamp_ns < 0) return fmt::format("{} {} ns is before the Unix epoch", field, stamp_ns);
  // In int64 ns the epoch spans +-292 years: now + skew cannot overflow for any real clock.
  if (stamp_ns > now_ns + limits.max_clock_skew_ns)
    return fmt::format("{} is {:.3f} s ahead of the receiver's clock (beyond the {:.3f} s skew allowed: are the "
                       "hosts' clocks synchronised?)",
                       field, static_cast<double>(stamp_ns - now_ns) * 1e-9,
                       static_cast<double>(limits.max_clock_skew_ns) * 1e-9);
  return {};
}

namespace {
template <typename T>
std::string stamp_only(const T& s, std::int64_t now_ns, const StampLimits& limits) {
  return stamp_reason("stamp_ns", s.stamp_ns, now_ns, limits);
}
}  // namespace

std::string stamp_reason(const dive_VehicleState& s, std::int64_t now_ns, const StampLimits& l) { return stamp_only(s, now_ns, l); }
std::string stamp_reason(const dive_HydroplaneCommand& c, std::int64_t now_ns, const StampLimits& l) { return stamp_only(c, now_ns, l); }
std::string stamp_reason(const dive_DepthReference& r, std::int64_t now_ns, const StampLimits& l) { return stamp_only(r, now_ns, l); }
std::string stamp_reason(const dive_AutopilotStatus& s, std::int64_t now_ns, const StampLimits& l) { return stamp_only(s, now_ns, l); }
std::string stamp_reason(const dive_OperatorRequest& r, std::int64_t now_ns, const StampLimits& l) { return stamp_only(r, now_ns, l); }

std::string stamp_reason(const dive_SupervisorEvent& e, std::int64_t now_ns, const StampLimits& l) {
  return first({stamp_only(e, now_ns, l), stamp_reason("since_ns", e.since_ns, now_ns, l)});
}

std::string stamp_reason(const dive_PlantStatus& p, std::int64_t now_ns, const StampLimits& l) {
  return first({stamp_only(p, now_ns, l), stamp_reason("source_changed_ns", p.source_changed_ns, now_ns, l)});
}

std::set<std::int32_t> command_writer_strengths(const dds::QosProfiles& profiles) {
  std::set<std::int32_t> out;
  for (const auto& [name, p] : profiles)
    if (name == "command" || name.rfind("command_", 0) == 0) out.insert(p.ownership_strength);
  return out;
}

bool sequenced_lockstep(const dds::QosProfiles& profiles) {
  const auto it = profiles.find("command");
  return it != profiles.end() && it->second.ownership == dds::Ownership::Shared;
}

CommandWriterGate::CommandWriterGate(dds_entity_t reader, std::set<std::int32_t> allowed)
    : reader_(reader), allowed_(std::move(allowed)) {
  listener_ = dds_create_listener(this);
  if (listener_ == nullptr) throw dds::DdsError("dds_create_listener", "command writer gate", DDS_RETCODE_OUT_OF_RESOURCES);
  dds_lset_subscription_matched(listener_, &CommandWriterGate::on_subscription_matched);
  if (const dds_return_t rc = dds_set_listener(reader_, listener_); rc != DDS_RETCODE_OK) {
    dds_delete_listener(listener_);
    throw dds::DdsError("dds_set_listener", "command writer gate", rc);
  }
  // Writers matched before the listener was set.
  std::vector<dds_instance_handle_t> handles(64);
  dds_return_t n = dds_get_matched_publications(reader_, handles.data(), handles.size());
  if (n > static_cast<dds_return_t>(handles.size())) {
    handles.resize(static_cast<std::size_t>(n));
    n = dds_get_matched_publications(reader_, handles.data(), handles.size());
  }
  dds::check(n, "dds_get_matched_publications", "command writer gate");
  handles.resize(std::min(handles.size(), static_cast<std::size_t>(n)));
  const std::lock_guard lock(mutex_);
  for (const auto handle : handles) remember(handle);
}

CommandWriterGate::~CommandWriterGate() {
  (void)dds_set_listener(reader_, nullptr);  // a reader already deleted has no listener left to run
  dds_delete_listener(listener_);
}

void CommandWriterGate::on_subscription_matched(dds_entity_t, dds_subscription_matched_status_t status, void* self) {
  auto* gate = static_cast<CommandWriterGate*>(self);
  if (status.current_count_change <= 0) return;  // an unmatch: the cached strength stays for its queued samples
  const std::lock_guard lock(gate->mutex_);
  gate->remember(status.last_publication_handle);
}

std::optional<std::int32_t> CommandWriterGate::read_strength(std::uint64_t publication_handle) const {
  // The writer's QoS as discovered (its offered ownership strength): nothing a sample can claim.
  std::optional<std::int32_t> strength;
  if (dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader_, publication_handle)) {
    std::int32_t v = 0;
    if (ep->qos != nullptr && dds_qget_ownership_strength(ep->qos, &v)) strength = v;
    dds_builtintopic_free_endpoint(ep);
  }
  return strength;
}

void CommandWriterGate::remember(std::uint64_t publication_handle) {
  if (strengths_.count(publication_handle) != 0) return;
  if (const auto strength = read_strength(publication_handle)) {
    if (strengths_.size() >= kMaxCachedWriters) prune();
    strengths_.emplace(publication_handle, *strength);
  }
}

void CommandWriterGate::prune() {
  std::vector<dds_instance_handle_t> handles(strengths_.size() + 16);
  const dds_return_t n = dds_get_matched_publications(reader_, handles.data(), handles.size());
  if (n < 0) return;
  handles.resize(std::min(handles.size(), static_cast<std::size_t>(n)));
  const std::set<std::uint64_t> matched(handles.begin(), handles.end());
  for (auto it = strengths_.begin(); it != strengths_.end();) {
    if (matched.count(it->first) == 0) {
      judged_.erase(it->first);
      it = strengths_.erase(it);
    } else {
      ++it;
    }
  }
}

CommandWriterGate::Verdict CommandWriterGate::judge(std::uint64_t publication_handle) {
  const std::lock_guard lock(mutex_);
  remember(publication_handle);  // not matched through the listener (a race at construction): ask now
  const auto it = strengths_.find(publication_handle);
  // Not cached when unreadable (a writer gone before it could be asked): refused now, asked again next time.
  if (it == strengths_.end()) return {false, true, std::nullopt};
  const bool allowed = allowed_.count(it->second) != 0;
  const bool first = judged_.insert(publication_handle).second;
  if (first && !allowed) ++refused_writers_;
  return {allowed, first, it->second};
}

std::size_t CommandWriterGate::matched_with(const std::set<std::int32_t>& strengths) {
  std::vector<dds_instance_handle_t> handles(64);
  dds_return_t n = dds_get_matched_publications(reader_, handles.data(), handles.size());
  if (n > static_cast<dds_return_t>(handles.size())) {
    handles.resize(static_cast<std::size_t>(n));
    n = dds_get_matched_publications(reader_, handles.data(), handles.size());
  }
  if (n < 0) return 0;
  handles.resize(std::min(handles.size(), static_cast<std::size_t>(n)));
  const std::lock_guard lock(mutex_);
  std::size_t count = 0;
  for (const auto handle : handles) {
    remember(handle);
    const auto it = strengths_.find(handle);
    if (it != strengths_.end() && strengths.count(it->second) != 0) ++count;
  }
  return count;
}

std::uint64_t CommandWriterGate::refused_writers() const {
  const std::lock_guard lock(mutex_);
  return refused_writers_;
}

}  // namespace dive::node
