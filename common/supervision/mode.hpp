#pragma once
// The watchdog's modes and reasons and their one table of names. The enumerators mirror idl/dive.idl
// (Mode, Reason) in order, so a wire value indexes the same table; the supervisor logs with it and
// divectl prints it. A value from the wire may be outside the enum: it is named "UNKNOWN(<value>)"
// instead of indexing past the table.
#include <array>
#include <cstddef>
#include <string>
#include <string_view>

namespace dive::supervision {

enum class Mode { Nominal, Backup, Safe };

enum class Reason {
  None,
  StateDeadline,
  CommandDeadline,
  LivelinessLost,
  Saturation,
  TrackingError,
  PredictionError,
  EstimatePinned,
  NonFinite,
  OperatingLimit,
  OperatorResume,
  Recovered,
  TimeReset
};

// Indexed by the enumerator's value (the IDL's enumerator names without their MODE_ / REASON_ prefix).
inline constexpr std::array<std::string_view, 3> kModeNames{"NOMINAL", "BACKUP", "SAFE"};
inline constexpr std::array<std::string_view, 13> kReasonNames{
    "NONE",           "STATE_DEADLINE",   "COMMAND_DEADLINE", "LIVELINESS_LOST", "SATURATION",
    "TRACKING_ERROR", "PREDICTION_ERROR", "ESTIMATE_PINNED",  "NON_FINITE",      "OPERATING_LIMIT",
    "OPERATOR_RESUME", "RECOVERED",       "TIME_RESET"};
static_assert(kModeNames.size() == static_cast<std::size_t>(Mode::Safe) + 1, "one name per Mode");
static_assert(kReasonNames.size() == static_cast<std::size_t>(Reason::TimeReset) + 1, "one name per Reason");

namespace detail {
template <std::size_t N>
std::string name_in(const std::array<std::string_view, N>& names, long long value) {
  if (value < 0 || static_cast<unsigned long long>(value) >= N) return "UNKNOWN(" + std::to_string(value) + ")";
  return std::string(names[static_cast<std::size_t>(value)]);
}
}  // namespace detail

// The name of a mode or reason given as its integer value (a wire enum's value), any value accepted.
inline std::string mode_name(long long value) { return detail::name_in(kModeNames, value); }
inline std::string reason_name(long long value) { return detail::name_in(kReasonNames, value); }

inline std::string to_string(Mode m) { return mode_name(static_cast<long long>(m)); }
inline std::string to_string(Reason r) { return reason_name(static_cast<long long>(r)); }

}  // namespace dive::supervision
