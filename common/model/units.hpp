#pragma once
// Unit conversions shared by the core, the config loaders and the service edge: the core works in
// the paper's ft / rad, the wire and the config files in SI (m, m/s; angles in degrees where the key
// says _deg). Every conversion at an adapter goes through one of the named functions below, never a
// hand-converted literal (0.3048, 0.5236, "0.035 // 2 deg").
#include <numbers>

namespace dive::model {

inline constexpr double kMPerFt = 0.3048;  // international foot, exact by definition
inline constexpr double kFtPerM = 1.0 / kMPerFt;
inline constexpr double kRadPerDeg = std::numbers::pi / 180.0;
inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;

// Lengths (and, per second, speeds: the same factor).
[[nodiscard]] constexpr double ft_from_m(double m) { return m * kFtPerM; }
[[nodiscard]] constexpr double m_from_ft(double ft) { return ft * kMPerFt; }
[[nodiscard]] constexpr double ftps_from_mps(double mps) { return mps * kFtPerM; }
[[nodiscard]] constexpr double mps_from_ftps(double ftps) { return ftps * kMPerFt; }
// Angles (and, per second, angular rates).
[[nodiscard]] constexpr double rad_from_deg(double deg) { return deg * kRadPerDeg; }
[[nodiscard]] constexpr double deg_from_rad(double rad) { return rad * kDegPerRad; }

}  // namespace dive::model
