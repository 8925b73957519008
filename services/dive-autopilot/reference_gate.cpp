#include "reference_gate.hpp"

#include <cmath>
#include <cstdio>

namespace dive::autopilot {

ReferenceVerdict check_reference(double depth_m, double omega, double max_rate_mps, std::int64_t stamp_ns,
                                 std::int64_t now_ns, const node::AutopilotServiceParams& p) {
  char buf[96];
  if (!std::isfinite(depth_m)) return {false, "target depth is not finite"};
  if (!std::isfinite(omega) || omega < 0.0) return {false, "command omega is not finite or negative"};
  if (!std::isfinite(max_rate_mps) || max_rate_mps < 0.0) return {false, "max depth rate is not finite or negative"};
  if (max_rate_mps > p.max_depth_rate_mps) {
    std::snprintf(buf, sizeof buf, "max depth rate %.3f m/s above the autopilot's %.3f m/s", max_rate_mps,
                  p.max_depth_rate_mps);
    return {false, buf};
  }
  if (depth_m < p.min_depth_m || depth_m > p.max_depth_m) {
    std::snprintf(buf, sizeof buf, "depth %.2f m outside [%.1f, %.1f] m", depth_m, p.min_depth_m, p.max_depth_m);
    return {false, buf};
  }
  const double age_s = static_cast<double>(now_ns - stamp_ns) * 1e-9;
  if (age_s > p.max_reference_age_s) {
    std::snprintf(buf, sizeof buf, "stale reference: %.1f s old", age_s);
    return {false, buf};
  }
  return {true, {}};
}

double effective_max_depth_rate_mps(double requested_mps, const node::AutopilotServiceParams& p) {
  return requested_mps > 0.0 ? requested_mps : p.max_depth_rate_mps;
}

}  // namespace dive::autopilot
