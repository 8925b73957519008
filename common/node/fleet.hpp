#pragma once
// The vehicles one service process serves. Every topic is keyed by vehicle_id, so one process (one
// participant, one reader and writer per topic) can serve many vehicles, each its own DDS instance with
// its own state and safety chain; which vehicles share a process is a deployment choice (docs/fleet.md).
//
//   --vehicle sub1                  one vehicle (the default, as before)
//   --vehicles sub1..sub50          a range: same prefix, numbers inclusive, the first's zero padding kept
//   --vehicles sub1,sub7,v03..v05   a list of ids and ranges
//
// parse_vehicle_list is pure (unit-tested); a bad list throws std::invalid_argument saying why.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace dive::node {

// IDL `string<32> vehicle_id`.
inline constexpr std::size_t kMaxVehicleIdLength = 32;
// A sanity bound on one process's list, not a tuning knob: ten times the 50-vehicle fleet target
// (issue 12), so a typo such as sub1..sub50000 is refused instead of allocating lanes for it.
inline constexpr std::size_t kMaxVehiclesPerProcess = 500;

// Ids in the order given; throws std::invalid_argument on an empty item, a bad range, an id longer than
// kMaxVehicleIdLength, a duplicate, or more than kMaxVehiclesPerProcess ids.
[[nodiscard]] std::vector<std::string> parse_vehicle_list(std::string_view list);
// A valid vehicle id: 1..kMaxVehicleIdLength printable ASCII characters other than ',' and space.
[[nodiscard]] bool valid_vehicle_id(std::string_view id) noexcept;

}  // namespace dive::node
