#pragma once
// Unit conversions shared by the core, the config loaders and the service edge: the core works in
// the paper's ft / slug / rad, the wire and the config files in SI (m, m/s, kg, N; angles in degrees
// where the key says _deg). Every conversion at an adapter goes through one of the named functions
// below, never a hand-converted literal (0.3048, 0.5236, "0.035 // 2 deg").
#include <numbers>

namespace dive::model {

inline constexpr double kMPerFt = 0.3048;  // international foot, exact by definition
inline constexpr double kFtPerM = 1.0 / kMPerFt;
// The slug is the mass 1 lbf accelerates at 1 ft/s^2, so 1 slug ft/s^2 = 1 lbf (the paper's Zd, Md
// and the gust forces are in slug ft/s^2 and slug ft^2/s^2, i.e. lbf and lbf ft).
inline constexpr double kNPerLbf = 4.4482216152605;       // avoirdupois pound-force, exact by definition
inline constexpr double kKgPerSlug = 14.593902937206364;  // = kNPerLbf / kMPerFt (lbf s^2/ft)
// kNPerLbf / kMPerFt rounds to one ulp below: the two agree to the precision of a double.
static_assert(kKgPerSlug - kNPerLbf / kMPerFt < 1e-15 * kKgPerSlug &&
                  kNPerLbf / kMPerFt - kKgPerSlug < 1e-15 * kKgPerSlug,
              "1 slug = 1 lbf s^2/ft");
inline constexpr double kKgpm3PerSlugpft3 = kKgPerSlug / (kMPerFt * kMPerFt * kMPerFt);
inline constexpr double kNmPerLbfFt = kNPerLbf * kMPerFt;
inline constexpr double kRadPerDeg = std::numbers::pi / 180.0;
inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;

// Lengths (and, per second, speeds: the same factor).
[[nodiscard]] constexpr double ft_from_m(double m) { return m * kFtPerM; }
[[nodiscard]] constexpr double m_from_ft(double ft) { return ft * kMPerFt; }
[[nodiscard]] constexpr double ftps_from_mps(double mps) { return mps * kFtPerM; }
[[nodiscard]] constexpr double mps_from_ftps(double ftps) { return ftps * kMPerFt; }
// Accelerations (gravity): the length factor again.
[[nodiscard]] constexpr double ftps2_from_mps2(double mps2) { return mps2 * kFtPerM; }
[[nodiscard]] constexpr double mps2_from_ftps2(double ftps2) { return ftps2 * kMPerFt; }
// Mass, density, force (slug ft/s^2 = lbf) and moment (slug ft^2/s^2 = lbf ft).
[[nodiscard]] constexpr double slug_from_kg(double kg) { return kg / kKgPerSlug; }
[[nodiscard]] constexpr double kg_from_slug(double slug) { return slug * kKgPerSlug; }
[[nodiscard]] constexpr double slugpft3_from_kgpm3(double kgpm3) { return kgpm3 / kKgpm3PerSlugpft3; }
[[nodiscard]] constexpr double kgpm3_from_slugpft3(double slugpft3) { return slugpft3 * kKgpm3PerSlugpft3; }
[[nodiscard]] constexpr double lbf_from_n(double n) { return n / kNPerLbf; }
[[nodiscard]] constexpr double n_from_lbf(double lbf) { return lbf * kNPerLbf; }
[[nodiscard]] constexpr double lbfft_from_nm(double nm) { return nm / kNmPerLbfFt; }
[[nodiscard]] constexpr double nm_from_lbfft(double lbfft) { return lbfft * kNmPerLbfFt; }
// Angles (and, per second, angular rates).
[[nodiscard]] constexpr double rad_from_deg(double deg) { return deg * kRadPerDeg; }
[[nodiscard]] constexpr double deg_from_rad(double rad) { return rad * kDegPerRad; }

}  // namespace dive::model
