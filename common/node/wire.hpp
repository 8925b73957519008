#pragma once
// The one adapter between IDL samples (SI units) and the core's types (ft, rad / controller deg),
// and the validation every received sample passes before a service acts on it: whoever sent it,
// a field that is not finite, out of its physical range, an enum out of range or a string that is
// not NUL-terminated UTF-8 makes the whole sample invalid (never partly applied).
#include <cstdint>
#include <map>
#include <mutex>
#include <numbers>
#include <optional>
#include <set>
#include <string>
#include <string_view>

#include <dds/dds.h>
#include "dds/qos.hpp"
#include "dive.h"
#include "model/dive_plane_model.hpp"
#include "model/units.hpp"

namespace dive::node {

using model::kFtPerM;
using model::kMPerFt;

model::PlantState plant_state_from(const dive_VehicleState& s);
void fill_vehicle_state(dive_VehicleState& out, const model::PlantState& s, const model::PlaneAngles& applied,
                        double speed_ftps);
bool finite(const dive_HydroplaneCommand& c);
bool finite(const dive_VehicleState& s);

// Physical bounds a received sample must respect. Plane angles: the actuators' travel (the plant
// saturates at plane_limit_deg, 30 deg in sim.yaml); a command is checked against the same limit
// with a margin because controllers may ask beyond saturation (the plant clips, and that is
// legitimate), but never by more than kCommandAngleMaxRad.
struct WireLimits {
  double plane_angle_max_rad;   // |applied angle| in VehicleState (plant.yaml plant.plane_limit_deg)
};

// Commands may exceed the applied limit (the plant saturates them) but a controller never asks for
// more than a quarter turn: beyond that a value is garbage, not an aggressive command.
inline constexpr double kCommandAngleMaxRad = std::numbers::pi / 2.0;
// Largest |pitch| a state may report (a vehicle standing on its tail) and largest |rate| (a rate
// beyond 100 m/s or 10 rad/s is not a submarine).
inline constexpr double kPitchMaxRad = std::numbers::pi / 2.0;
inline constexpr double kSpeedMaxMps = 100.0;
inline constexpr double kAngularRateMaxRadps = 10.0;
// |depth| beyond the deepest ocean (about 11 km) is not a measurement.
inline constexpr double kDepthMaxAbsM = 11000.0;
// sim_time_s beyond ~300 years of simulated time is garbage (and would lose dt resolution).
inline constexpr double kSimTimeMaxS = 1e10;
// PlantStatus.sim_time_s is step * (1 / rate_hz) in the plant: it may differ from step / rate_hz by
// double rounding (~1e-16 relative), never by this much (a part in a billion, a microsecond a day).
inline constexpr double kSimTimePerStepTolerance = 1e-9;

// True when `chars` (a fixed-size IDL string<N> buffer) holds a NUL within its size and the text
// before it is valid UTF-8 (no overlong forms, no surrogates, nothing above U+10FFFF).
bool valid_utf8(std::string_view text);
template <std::size_t N>
bool valid_string(const char (&chars)[N]) {
  for (std::size_t i = 0; i < N; ++i)
    if (chars[i] == '\0') return valid_utf8(std::string_view(chars, i));
  return false;
}
// `text` with every invalid UTF-8 byte replaced by '?': for printing a rejected field.
std::string sanitized_utf8(std::string_view text);
template <std::size_t N>
std::string sanitized(const char (&chars)[N]) {
  std::size_t n = 0;
  while (n < N && chars[n] != '\0') ++n;
  return sanitized_utf8(std::string_view(chars, n));
}

// Each returns "" for a valid sample, else the first offending field and why (for the log).
std::string invalid_reason(const dive_VehicleState& s, const WireLimits& limits);
std::string invalid_reason(const dive_HydroplaneCommand& c);
std::string invalid_reason(const dive_DepthReference& r);
std::string invalid_reason(const dive_AutopilotStatus& s);
std::string invalid_reason(const dive_SupervisorEvent& e);
std::string invalid_reason(const dive_OperatorRequest& r);
// PlantStatus is also checked against the plant's own rules: rate_hz and time_multiplier inside the
// ranges services.yaml allows (node/service_config.hpp), sim_time_s = step / rate_hz, and counters that
// the plant's definitions bound (overruns and source_changed_step not beyond step, sensor_dropped not
// beyond the step + 1 measurements taken, a source change counted exactly when its stamp is set, holding
// and watchdog_writers only in lockstep, no overrun there). command_timed_out is not tied to
// command_timeouts: a plant that never had a command is timed out with none counted.
std::string invalid_reason(const dive_PlantStatus& p);

// Stamps. Every time on the wire -- stamp_ns of every topic, SupervisorEvent.since_ns and
// PlantStatus.source_changed_ns -- is the writer's wall clock (ns since the Unix epoch) when it wrote,
// in lockstep too: simulated time, which lockstep runs many times faster than wall time, travels only in
// sim_time_s and step and is never compared with a clock. So a stamp later than the receiver's own wall
// clock `now_ns` by more than max_clock_skew (services.yaml wire.max_clock_skew_s) was not taken on a
// clock synchronised with the receiver's, and one before the epoch is garbage: both are refused. A
// stamp in the past is never refused here (its age is the consumer's to judge, e.g. a stale reference).
struct StampLimits {
  std::int64_t max_clock_skew_ns;
};
[[nodiscard]] StampLimits stamp_limits(double max_clock_skew_s);
// "" or "<field> ... ahead of the receiver's clock ..." for one stamp (0 is a valid "never").
std::string stamp_reason(const char* field, std::int64_t stamp_ns, std::int64_t now_ns, const StampLimits& limits);
std::string stamp_reason(const dive_VehicleState& s, std::int64_t now_ns, const StampLimits& limits);
std::string stamp_reason(const dive_HydroplaneCommand& c, std::int64_t now_ns, const StampLimits& limits);
std::string stamp_reason(const dive_DepthReference& r, std::int64_t now_ns, const StampLimits& limits);
std::string stamp_reason(const dive_AutopilotStatus& s, std::int64_t now_ns, const StampLimits& limits);
std::string stamp_reason(const dive_SupervisorEvent& e, std::int64_t now_ns, const StampLimits& limits);
std::string stamp_reason(const dive_OperatorRequest& r, std::int64_t now_ns, const StampLimits& limits);
std::string stamp_reason(const dive_PlantStatus& p, std::int64_t now_ns, const StampLimits& limits);

// The ownership strengths of the command-topic writer profiles in qos.yaml: "command" and every
// profile named "command_*" (today 20, 10, 30). The plant obeys only writers offering one of them.
std::set<std::int32_t> command_writer_strengths(const dds::QosProfiles& profiles);
// Sequenced lockstep (docs/determinism.md) is configured by matching the command writers in shared
// ownership: the plant then sees every writer's answer and picks by role. True when the "command"
// profile is shared; load_service_config checks that every command* profile agrees.
bool sequenced_lockstep(const dds::QosProfiles& profiles);

// Which command writers the plant obeys: those whose offered ownership strength (read from the
// matched publication's QoS, cached per publication handle) is one of `allowed`. Anything else --
// a foreign writer, a writer with no strength, one whose QoS could never be read -- is refused.
//
// The strength is read when the writer matches (a subscription-matched listener on `reader`), not
// only when its first sample is judged: a short-lived writer (divectl's raw publisher, a tool that
// writes and exits) is often gone before the plant's next step takes its samples, and a gone
// writer's QoS can no longer be asked for. Writers matched before the gate existed are read at
// construction. The listener runs on a Cyclone thread, hence the mutex. It takes the reader's
// subscription-matched status: a waitset on that status no longer wakes (poll the count instead).
class CommandWriterGate {
 public:
  CommandWriterGate(dds_entity_t reader, std::set<std::int32_t> allowed);
  ~CommandWriterGate();  // removes the listener (waits for a running callback) before the state goes
  CommandWriterGate(const CommandWriterGate&) = delete;
  CommandWriterGate& operator=(const CommandWriterGate&) = delete;

  struct Verdict {
    bool allowed;
    bool first_sample;                    // the first sample seen from this writer (log it once)
    std::optional<std::int32_t> strength; // as offered; nullopt if it could not be read
  };
  Verdict judge(std::uint64_t publication_handle);
  // Writers matched now whose offered strength is one of `strengths` (a participant killed stays
  // matched until its lease ends).
  [[nodiscard]] std::size_t matched_with(const std::set<std::int32_t>& strengths);
  [[nodiscard]] std::uint64_t refused_writers() const;

 private:
  // Bounds the cache against a churn of short-lived writers: past this many entries, those of
  // writers no longer matched are dropped (their samples were taken steps ago).
  static constexpr std::size_t kMaxCachedWriters = 1024;
  static void on_subscription_matched(dds_entity_t reader, dds_subscription_matched_status_t status, void* self);
  std::optional<std::int32_t> read_strength(std::uint64_t publication_handle) const;
  void remember(std::uint64_t publication_handle);  // mutex_ held
  void prune();                                     // mutex_ held

  dds_entity_t reader_;
  std::set<std::int32_t> allowed_;
  mutable std::mutex mutex_;
  std::map<std::uint64_t, std::int32_t> strengths_;  // per publication handle, once read
  std::set<std::uint64_t> judged_;                   // handles whose first sample was judged
  std::uint64_t refused_writers_ = 0;
  dds_listener_t* listener_ = nullptr;
};

}  // namespace dive::node
