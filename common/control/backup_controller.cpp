#include "control/backup_controller.hpp"

#include <unsupported/Eigen/MatrixFunctions>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace dive::control {

std::string BackupParams::validate() const {
  std::ostringstream err;
  for (auto [v, name] : {std::pair{max_heave_ftps, "max_heave_ftps"}, {max_pitch_rad, "max_pitch_rad"},
                         {max_pitch_rate_radps, "max_pitch_rate_radps"}, {max_depth_error_ft, "max_depth_error_ft"},
                         {max_plane_rad, "max_plane_rad"}, {design_dt_s, "design_dt_s"}, {plane_limit_rad, "plane_limit_rad"}})
    if (!(std::isfinite(v) && v > 0.0)) {
      err << name << " must be > 0";
      return err.str();
    }
  if (auto e = reference.validate(); !e.empty()) return "reference: " + e;
  return {};
}

BackupController::BackupController(const BackupParams& p, const model::DivePlaneModel& nominal)
    : p_(p), reference_(p.reference),
      landing_(reference_.matrix(), Eigen::RowVector4d(1, 0, 0, 0)) {
  // Continuous model in (w, theta, Q, h): the plant's linearisation plus h' = w - U0 theta.
  Eigen::Matrix4d a = Eigen::Matrix4d::Zero();
  const Eigen::Matrix3d free = nominal.linearised_free_dynamics();
  a.block<3, 3>(0, 0) = free;
  a(3, 0) = 1.0;
  a(3, 1) = -nominal.params().speed_ftps;
  Eigen::Matrix<double, 4, 2> b = Eigen::Matrix<double, 4, 2>::Zero();
  const Eigen::Matrix2d b0 = nominal.input_matrix_rad();
  b.row(0) = b0.row(0);
  b.row(2) = b0.row(1);
  // Zero-order-hold discretisation via the exponential of the augmented matrix.
  Eigen::Matrix<double, 6, 6> aug = Eigen::Matrix<double, 6, 6>::Zero();
  aug.block<4, 4>(0, 0) = a * p.design_dt_s;
  aug.block<4, 2>(0, 4) = b * p.design_dt_s;
  const Eigen::Matrix<double, 6, 6> e = aug.exp();
  const Eigen::Matrix4d ad = e.block<4, 4>(0, 0);
  const Eigen::Matrix<double, 4, 2> bd = e.block<4, 2>(0, 4);
  const Eigen::Vector4d q_diag(1 / (p.max_heave_ftps * p.max_heave_ftps), 1 / (p.max_pitch_rad * p.max_pitch_rad),
                               1 / (p.max_pitch_rate_radps * p.max_pitch_rate_radps),
                               1 / (p.max_depth_error_ft * p.max_depth_error_ft));
  const Eigen::Matrix4d q = q_diag.asDiagonal();
  const Eigen::Matrix2d r = Eigen::Matrix2d::Identity() / (p.max_plane_rad * p.max_plane_rad);
  // Discrete Riccati recursion to its fixed point (the slow pitch mode needs many iterations).
  Eigen::Matrix4d pm = q;
  for (int i = 0; i < 200000; ++i) {
    const Eigen::Matrix2d s = r + bd.transpose() * pm * bd;
    const Eigen::Matrix4d next = q + ad.transpose() * pm * ad -
                                 ad.transpose() * pm * bd * s.ldlt().solve(bd.transpose() * pm * ad);
    const double change = (next - pm).norm();
    pm = next;
    if (change < 1e-10 * pm.norm()) break;
  }
  k_ = (r + bd.transpose() * pm * bd).ldlt().solve(bd.transpose() * pm * ad);
}

void BackupController::track_from(const model::PlantState& s, double depth_rate_ftps, double target_ft) {
  if (!(std::isfinite(s.depth_ft) && std::isfinite(depth_rate_ftps) && std::isfinite(target_ft))) {
    reference_.reset(s.depth_ft, depth_rate_ftps);
    return;
  }
  constexpr Eigen::Index kAcceleration = 2;
  const double braking =
      landing_.solve(Eigen::Vector4d(s.depth_ft - target_ft, depth_rate_ftps, 0.0, 0.0), kAcceleration, 0.0);
  reference_.reset(s.depth_ft, depth_rate_ftps, braking);
}

model::PlaneAngles BackupController::update(const model::PlantState& s, double target_ft, double dt_s) {
  if (dt_s > 0.0 && std::isfinite(dt_s) && std::isfinite(target_ft)) reference_.step(target_ft, dt_s);
  // Heave is regulated about the reference's depth rate (the pitch stays ~0), so a moving reference
  // is followed without a standing lag.
  const Eigen::Vector4d err(s.heave_ftps - reference_.reference_rate(), s.pitch_rad, s.pitch_rate_radps,
                            s.depth_ft - reference_.reference());
  Eigen::Vector2d u = -k_ * err;
  if (!u.allFinite()) u.setZero();  // non-finite measurement: neutral planes rather than NaN
  u = u.cwiseMax(-p_.plane_limit_rad).cwiseMin(p_.plane_limit_rad);
  return {u(0), u(1)};
}

}  // namespace dive::control
