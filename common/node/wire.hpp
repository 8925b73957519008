#pragma once
// The one adapter between IDL samples (SI units) and the core's types (ft, rad / controller deg).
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

}  // namespace dive::node
