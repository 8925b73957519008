#pragma once
// Unit conversions shared by the core, the config loaders and the service edge: the core works in
// the paper's ft / rad, the wire and the config files in m / deg.
#include <numbers>

namespace dive::model {

inline constexpr double kMPerFt = 0.3048;
inline constexpr double kFtPerM = 1.0 / kMPerFt;
inline constexpr double kRadPerDeg = std::numbers::pi / 180.0;
inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;

}  // namespace dive::model
