#pragma once
// divectl's subcommands, one function each: the arguments of its subcommand in, an exit code out.
#include <string>
#include <vector>

#include "node/cli_options.hpp"

namespace dive::divectl {

// Exit codes: 0 ok/settled, 1 timed out, 2 usage or bad value, 3 no autopilot (or watchdog) discovered,
// 4 measurement incomplete (depth --wait lost states or statuses it needs: no figures are given).
inline constexpr int kOk = 0, kTimedOut = 1, kUsage = 2, kNoAutopilot = 3, kIncomplete = 4;

struct DepthArgs {
  double value = 0.0;      // in `unit`
  std::string unit = "m";  // m | ft
  bool wait = false;       // until settled (services.yaml cli: band and hold)
  double timeout_s = 300.0;
  bool json = false;
};
struct WatchArgs {
  bool once = false;
  bool json = false;
  double rate_hz = 2.0;
  // --fleet: every vehicle (fleet_watch.cpp), or only `only_vehicles` when --vehicles was given.
  bool fleet = false;
  std::vector<std::string> only_vehicles;
  double duration_s = 0.0;  // > 0: exit after this many wall seconds (--json: one final object)
  // --autopilot: also the autopilot's step, mission and control (--json), for a runner at a hold point.
  // Off by default: one more reader of every status sample costs the autopilot a send per step.
  bool autopilot = false;
};

// Publishes a depth reference, waits for the autopilot's acknowledgement and, with `wait`, until settled.
int depth_command(const node::CommonOptions& o, const DepthArgs& a);
// Prints the vehicle state (with the watchdog's mode and the plant's command source) at a rate.
int watch_command(const node::CommonOptions& o, const WatchArgs& a);
// One row per vehicle: mode, depth, target, command source, state rate, lost samples, plant counters.
// Exit 0, or 3 when a watched vehicle (any, without --vehicles) never sent a state.
int fleet_watch_command(const node::CommonOptions& o, const WatchArgs& a);
// One snapshot of the plant, autopilot, watchdog and plant status (JSON).
int status_command(const node::CommonOptions& o, bool json);
// The operator's acknowledgement that lets the watchdog leave BACKUP/SAFE.
int resume_command(const node::CommonOptions& o);

}  // namespace dive::divectl
