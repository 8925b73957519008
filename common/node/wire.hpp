#pragma once
// The one adapter between IDL samples (SI units) and the core's types (ft, rad / controller deg).
#include "dive.h"
#include "model/dive_plane_model.hpp"

namespace dive::node {

inline constexpr double kFtPerM = 1.0 / 0.3048;
inline constexpr double kMPerFt = 0.3048;

model::PlantState plant_state_from(const dive_VehicleState& s);
void fill_vehicle_state(dive_VehicleState& out, const model::PlantState& s, const model::PlaneAngles& applied,
                        double speed_ftps);
bool finite(const dive_HydroplaneCommand& c);
bool finite(const dive_VehicleState& s);

}  // namespace dive::node
