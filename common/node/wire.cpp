#include "node/wire.hpp"

#include <cmath>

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

}  // namespace dive::node
