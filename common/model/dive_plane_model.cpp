#include "model/dive_plane_model.hpp"

#include <cmath>
#include <cstddef>
#include <sstream>
#include <utility>

#include "model/pair_store.hpp"
#include "model/sin_cos.hpp"

namespace dive::model {

std::string PlantParams::validate() const {
  std::ostringstream err;
  auto positive = [&](double v, const char* name) {
    if (!(std::isfinite(v) && v > 0.0) && err.tellp() == 0) err << name << " must be a finite number > 0";
  };
  positive(length_ft, "length_ft");
  positive(speed_ftps, "speed_ftps");
  positive(mass_slug, "mass_slug");
  positive(rho_slugpft3, "rho_slugpft3");
  positive(gravity_ftps2, "gravity_ftps2");
  positive(iy_nd, "iy_nd");
  positive(plane_limit_deg, "plane_limit_deg");
  if (err.tellp() == 0 && plane_limit_deg > 90.0) err << "plane_limit_deg must be <= 90";
  if (err.tellp() == 0 && !(plane_rate_limit_degps >= 0.0 && std::isfinite(plane_rate_limit_degps)))
    err << "plane_rate_limit_degps must be >= 0 (0 disables the rate limit)";
  for (auto [v, name] : {std::pair{actuator_delay_s, "actuator_delay_s"}, {sensor_delay_s, "sensor_delay_s"}})
    if (err.tellp() == 0 && !(std::isfinite(v) && v >= 0.0)) err << name << " must be a finite number >= 0 (0 = none)";
  return err.str();
}

DivePlaneModel::DivePlaneModel(const PlantParams& p) : params_(p) {
  const auto& c = p.coeff;
  const double L = p.length_ft, U = p.speed_ftps;
  const double m_nd = 2.0 * p.mass_slug / (p.rho_slugpft3 * L * L * L);  // m'
  const double m3 = m_nd - c.z_wdot;                                        // m'3
  const double i2 = p.iy_nd - c.m_qdot;                                     // I'2

  // Eq (1): w' - (Z'qdot L / m'3) Q' = ...;  eq (2): Q' - (M'wdot / (L I'2)) w' = ...
  Eigen::Matrix2d mass;
  mass << 1.0, -c.z_qdot * L / m3, -c.m_wdot / (L * i2), 1.0;
  mass_inverse_ = mass.inverse();

  zw_ = c.z_w * U / (L * m3);
  zq_ = (c.z_q + m_nd) * U / m3;
  mw_ = c.m_w * U / (L * L * i2);
  mq_ = c.m_q * U / (L * i2);
  // Hydrostatic restoring moment; with zG - zB = -1.5 ft this is negative, i.e. a stable pendulum.
  m_theta_ = 2.0 * p.mass_slug * p.gravity_ftps2 * p.zg_minus_zb_ft / (p.rho_slugpft3 * std::pow(L, 5) * i2);
  z_force_scale_ = 1.0 / (0.5 * p.rho_slugpft3 * L * L * L * m3);
  m_moment_scale_ = 1.0 / (0.5 * p.rho_slugpft3 * std::pow(L, 5) * i2);

  rhs_input_ << c.z_bow * U * U / (L * m3), c.z_stern * U * U / (L * m3),
      c.m_bow * U * U / (L * L * i2), c.m_stern * U * U / (L * L * i2);
  input_matrix_ = mass_inverse_ * rhs_input_;
}

DivePlaneModel::HeldInputs DivePlaneModel::held_inputs(const PlaneAngles& planes, const Disturbance& d) const {
  return {d.force_z * z_force_scale_, d.moment_m * m_moment_scale_,
          rhs_input_(0, 0) * planes.bow_rad + rhs_input_(0, 1) * planes.stern_rad,
          rhs_input_(1, 0) * planes.bow_rad + rhs_input_(1, 1) * planes.stern_rad};
}

// Inlined into step_rk4's four stages (GCC kept one out-of-line copy): the stage state stays in registers.
[[gnu::always_inline]] inline PlantDerivative DivePlaneModel::derivative(const PlantState& s, const HeldInputs& in,
                                                                         double sin_pitch, double cos_pitch) const {
  const double w = s.heave_ftps, q = s.pitch_rate_radps;
  double zn = 0.0, mn = 0.0;
  const auto& nl = params_.nonlinear;
  if (nl.enabled) {
    zn = nl.zn_ww * w * std::abs(w) + nl.zn_qq * q * std::abs(q);
    mn = nl.mn_ww * w * std::abs(w) + nl.mn_qq * q * std::abs(q);
    if (nl.as_force) {
      zn *= z_force_scale_;
      mn *= m_moment_scale_;
    }
  }
  // Eqs (1)-(2): rhs = (linear terms + disturbance + Zn/Mn) + B (planes), then M^-1 rhs.
  const double rhs_z = zw_ * w + zq_ * q + in.force_z + zn + in.planes_z;
  const double rhs_m = mw_ * w + mq_ * q + m_theta_ * s.pitch_rad + in.moment_m + mn + in.planes_m;
  const double heave_accel = mass_inverse_(0, 0) * rhs_z + mass_inverse_(0, 1) * rhs_m;
  const double pitch_accel = mass_inverse_(1, 0) * rhs_z + mass_inverse_(1, 1) * rhs_m;
  const double depth_rate = w * cos_pitch - params_.speed_ftps * sin_pitch;
  return {heave_accel, q, pitch_accel, depth_rate};
}

PlantDerivative DivePlaneModel::derivative(const PlantState& s, const PlaneAngles& planes,
                                           const Disturbance& d) const {
  return derivative(s, held_inputs(planes, d), std::sin(s.pitch_rad), std::cos(s.pitch_rad));
}

PlantState DivePlaneModel::step_rk4(const PlantState& s, const PlaneAngles& planes, const Disturbance& d,
                                    double dt_s) const {
  auto add = [](const PlantState& x, const PlantDerivative& k, double h) {
    return PlantState{x.heave_ftps + h * k.heave_accel, x.pitch_rad + h * k.pitch_rate,
                      x.pitch_rate_radps + h * k.pitch_accel, x.depth_ft + h * k.depth_rate};
  };
  const HeldInputs in = held_inputs(planes, d);
  // sin and cos of each stage's own pitch, from the library (sin/cos by angle addition from the first
  // stage saves 3 of the 4 calls but moves the last digits, and Table 2's h* = 90 ft stern with them:
  // 7.505 -> 7.380 deg).
  auto stage = [&](const PlantState& x) { return derivative(x, in, std::sin(x.pitch_rad), std::cos(x.pitch_rad)); };
  const SinCos first = sin_cos(s.pitch_rad);  // usually the measurement's pitch, already computed
  const PlantDerivative k1 = derivative(s, in, first.sin, first.cos);
  const PlantDerivative k2 = stage(add(s, k1, 0.5 * dt_s));
  const PlantDerivative k3 = stage(add(s, k2, 0.5 * dt_s));
  const PlantDerivative k4 = stage(add(s, k3, dt_s));
  const double h6 = dt_s / 6.0;
  // Written as two pairs (model/pair_store.hpp): the caller copies the returned state as pairs.
  static_assert(offsetof(PlantState, pitch_rad) == offsetof(PlantState, heave_ftps) + sizeof(double) &&
                offsetof(PlantState, depth_ft) == offsetof(PlantState, pitch_rate_radps) + sizeof(double));
  PlantState next;
  auto* bytes = reinterpret_cast<unsigned char*>(&next);
  store_pair(bytes + offsetof(PlantState, heave_ftps),
             s.heave_ftps + h6 * (k1.heave_accel + 2 * k2.heave_accel + 2 * k3.heave_accel + k4.heave_accel),
             s.pitch_rad + h6 * (k1.pitch_rate + 2 * k2.pitch_rate + 2 * k3.pitch_rate + k4.pitch_rate));
  store_pair(bytes + offsetof(PlantState, pitch_rate_radps),
             s.pitch_rate_radps + h6 * (k1.pitch_accel + 2 * k2.pitch_accel + 2 * k3.pitch_accel + k4.pitch_accel),
             s.depth_ft + h6 * (k1.depth_rate + 2 * k2.depth_rate + 2 * k3.depth_rate + k4.depth_rate));
  return next;
}

Eigen::Matrix3d DivePlaneModel::linearised_free_dynamics() const {
  // Rows: w', theta', Q' as linear functions of (w, theta, Q); M^-1 applied to the coupled rows.
  Eigen::Matrix<double, 2, 3> rhs;
  rhs << zw_, 0.0, zq_, mw_, m_theta_, mq_;
  const Eigen::Matrix<double, 2, 3> acc = mass_inverse_ * rhs;
  Eigen::Matrix3d a;
  a.row(0) = acc.row(0);
  a.row(1) << 0.0, 0.0, 1.0;
  a.row(2) = acc.row(1);
  return a;
}

}  // namespace dive::model
