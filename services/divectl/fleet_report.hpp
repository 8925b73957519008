#pragma once
// `divectl watch --fleet` output: the tally as JSON (scripts and tests parse it: keys are stable) and
// as a table of one row per vehicle.
#include <cstdio>
#include <nlohmann/json.hpp>

#include "fleet_tally.hpp"

namespace dive::divectl {

// {"vehicles": {id: {...}}, "totals": {...}}; a vehicle never heard of has null mode, depth, target.
// `window_s` > 0 adds each vehicle's "window_state_rate_hz" (states since the last reset_windows()).
nlohmann::json fleet_json(const FleetTally& tally, double window_s);
// Header plus one row per vehicle: id, mode (reason), depth, target, command source, state rate over
// the window, state and command sequence gaps, plant overruns and command timeouts.
void print_fleet_table(std::FILE* out, const FleetTally& tally, double window_s);

}  // namespace dive::divectl
