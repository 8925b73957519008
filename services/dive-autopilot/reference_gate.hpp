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

ReferenceVerdict check_reference(double target_depth_m, double command_omega_radps, std::int64_t stamp_ns,
                                 std::int64_t now_ns, const node::AutopilotServiceParams& p);

}  // namespace dive::autopilot
