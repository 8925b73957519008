#pragma once
// Validates depth references before they reach the law: finite, inside the operating range, fresh.
// Pure: the current wall time is passed in.
#include <cstdint>
#include <optional>
#include <string>

#include "node/service_config.hpp"

namespace dive::autopilot {

struct ReferenceVerdict {
  bool accepted = false;
  std::string reason;  // why it was rejected
};

// max_depth_rate_mps: the request's reference rate limit; 0 = the configured default, above the
// configured p.max_depth_rate_mps it is rejected (the watchdog's operating limit sits above that).
ReferenceVerdict check_reference(double target_depth_m, double command_omega_radps, double max_depth_rate_mps,
                                 std::int64_t stamp_ns, std::int64_t now_ns, const node::AutopilotServiceParams& p);

// The rate limit the command generator flies an accepted request with (m/s): the request's, or the
// configured default when it carries 0.
double effective_max_depth_rate_mps(double requested_mps, const node::AutopilotServiceParams& p);

}  // namespace dive::autopilot
