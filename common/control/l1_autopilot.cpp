#include "control/l1_autopilot.hpp"

#include <cmath>
#include <sstream>

#include "control/lyapunov.hpp"
#include "model/units.hpp"

namespace dive::control {
namespace {
bool bounds_ok(const ProjectionBounds& b) {
  return std::isfinite(b.lower) && std::isfinite(b.upper) && b.upper > b.lower && b.epsilon > 0.0 &&
         b.epsilon < 1.0;
}
}  // namespace

std::string L1Params::validate() const {
  std::ostringstream err;
  auto positive = [&](double v, const char* name) {
    if (err.tellp() == 0 && !(std::isfinite(v) && v > 0.0)) err << name << " must be a finite number > 0";
  };
  positive(omega1_radps, "omega1_radps");
  positive(omega2_radps, "omega2_radps");
  positive(zeta1, "zeta1");
  positive(zeta2, "zeta2");
  positive(gamma, "gamma");
  positive(lyapunov_q, "lyapunov_q");
  positive(filter_gain_kf, "filter_gain_kf");
  positive(plane_limit_deg, "plane_limit_deg");
  positive(max_substep_s, "max_substep_s");
  if (err.tellp() == 0 && !bounds_ok(omega_bounds)) err << "omega bounds need lower < upper and 0 < epsilon < 1";
  if (err.tellp() == 0 && !bounds_ok(mu_bounds)) err << "mu bounds need lower < upper and 0 < epsilon < 1";
  if (err.tellp() == 0 && !bounds_ok(sigma_bounds)) err << "sigma bounds need lower < upper and 0 < epsilon < 1";
  if (err.tellp() == 0 && omega_bounds.lower <= 0.0) err << "omega lower bound must be > 0 (Omega is positive)";
  if (err.tellp() == 0 && !(omega_initial >= omega_bounds.lower && omega_initial <= omega_bounds.upper))
    err << "omega_initial must lie within the omega bounds";
  return err.str();
}

Eigen::Matrix2d input_matrix_in_controller_units(const Eigen::Matrix2d& input_matrix_rad) {
  Eigen::Matrix2d b = input_matrix_rad;
  b.row(0) *= model::kRadPerDeg;  // ft/s^2 per rad -> per deg
  // Pitch row: rad/s^2 per rad equals deg/s^2 per deg.
  return b;
}

L1Autopilot::L1Autopilot(const L1Params& p, const Eigen::Matrix2d& nominal_input_deg) : params_(p) {
  am_.setZero();
  am_.block<2, 2>(0, 2).setIdentity();
  am_(2, 0) = -p.omega1_radps * p.omega1_radps;
  am_(3, 1) = -p.omega2_radps * p.omega2_radps;
  am_(2, 2) = -2.0 * p.zeta1 * p.omega1_radps;
  am_(3, 3) = -2.0 * p.zeta2 * p.omega2_radps;
  bm_.setZero();
  bm_.block<2, 2>(2, 0) = nominal_input_deg;
  p_ = solve_lyapunov(am_, p.lyapunov_q * Eigen::Matrix4d::Identity());
  bmt_p_ = bm_.transpose() * p_;
  Eigen::Matrix<double, 2, 4> c0 = Eigen::Matrix<double, 2, 4>::Zero();
  c0.block<2, 2>(0, 0).setIdentity();
  kg_ = -(c0 * am_.inverse() * bm_).inverse();
  reset(Vector4::Zero());
}

void L1Autopilot::reset(const Vector4& state) {
  origin_ft_ = params_.depth_origin_span_ft > 0.0 && std::isfinite(state(0)) ? state(0) : 0.0;
  z_.x_hat = state - Vector4(origin_ft_, 0.0, 0.0, 0.0);
  z_.omega = Vector2::Constant(params_.omega_initial);
  z_.mu.setZero();
  z_.sigma.setZero();
  z_.uc.setZero();
  status_ = L1Status{};
  fill_status(z_.x_hat);
}

void L1Autopilot::set_command(const Vector2& command_deg) {
  z_.uc = command_deg;
  status_.command_deg = saturate(command_deg);
  status_.command_unsaturated_deg = command_deg;
}

void L1Autopilot::move_depth_origin(double origin_ft, const Vector4& state) {
  const double delta_ft = origin_ft - origin_ft_;
  if (!(params_.depth_origin_span_ft > 0.0) || !std::isfinite(delta_ft) || !state.allFinite() || delta_ft == 0.0)
    return;
  const Vector4 x_before = state - Vector4(origin_ft_, 0.0, 0.0, 0.0);
  const Vector4 x_after = state - Vector4(origin_ft, 0.0, 0.0, 0.0);
  origin_ft_ = origin_ft;
  z_.x_hat(0) -= delta_ft;
  // eta = Omega uc + mu |x| + sigma must follow Kg y_r, which moved by -Kg (delta, 0).
  const Vector2 eta_shift = -kg_ * Vector2(delta_ft, 0.0);
  z_.sigma += eta_shift - z_.mu * (x_after.norm() - x_before.norm());
  clamp_estimates(z_);
  fill_status(x_after);
}

Vector2 L1Autopilot::saturate(const Vector2& u) const {
  const double lim = params_.plane_limit_deg;
  return u.cwiseMax(-lim).cwiseMin(lim);
}

L1Autopilot::LawState L1Autopilot::derivative(const LawState& stage, const Vector4& x, double x_norm,
                                              const Vector2& yr) const {
  // RK4 stages may step past a bound; the law only ever sees estimates inside the set (an Omega_hat
  // stage below zero would turn the low-pass filter unstable).
  LawState z = stage;
  clamp_estimates(z);
  const Vector2 u_predictor = params_.predictor_uses_applied_input ? saturate(z.uc) : z.uc;
  const Vector2 estimated_input = z.omega.cwiseProduct(u_predictor) + z.mu * x_norm + z.sigma;
  const Vector4 x_tilde = z.x_hat - x;
  const Vector2 grad = -(bmt_p_ * x_tilde);  // -Bm^T P x~
  LawState d;
  d.x_hat = am_ * z.x_hat + bm_ * estimated_input;
  for (int i = 0; i < 2; ++i) {
    d.omega(i) = params_.gamma * project(z.omega(i), grad(i) * u_predictor(i), params_.omega_bounds);
    d.mu(i) = params_.gamma * project(z.mu(i), grad(i) * x_norm, params_.mu_bounds);
    d.sigma(i) = params_.gamma * project(z.sigma(i), grad(i), params_.sigma_bounds);
  }
  // Filtered control law (32): uc' = -kf (Omega uc + mu |x| + sigma - Kg yr), on the filter's own state.
  const Vector2 law_input = z.omega.cwiseProduct(z.uc) + z.mu * x_norm + z.sigma;
  d.uc = -params_.filter_gain_kf * (law_input - kg_ * yr);
  return d;
}

void L1Autopilot::substep(const Vector4& x, double x_norm, const Vector2& yr, double h) {
  auto axpy = [](const LawState& a, const LawState& k, double s) {
    return LawState{a.x_hat + s * k.x_hat, a.omega + s * k.omega, a.mu + s * k.mu, a.sigma + s * k.sigma,
                    a.uc + s * k.uc};
  };
  const LawState k1 = derivative(z_, x, x_norm, yr);
  const LawState k2 = derivative(axpy(z_, k1, 0.5 * h), x, x_norm, yr);
  const LawState k3 = derivative(axpy(z_, k2, 0.5 * h), x, x_norm, yr);
  const LawState k4 = derivative(axpy(z_, k3, h), x, x_norm, yr);
  const double h6 = h / 6.0;
  z_.x_hat += h6 * (k1.x_hat + 2 * k2.x_hat + 2 * k3.x_hat + k4.x_hat);
  z_.omega += h6 * (k1.omega + 2 * k2.omega + 2 * k3.omega + k4.omega);
  z_.mu += h6 * (k1.mu + 2 * k2.mu + 2 * k3.mu + k4.mu);
  z_.sigma += h6 * (k1.sigma + 2 * k2.sigma + 2 * k3.sigma + k4.sigma);
  z_.uc += h6 * (k1.uc + 2 * k2.uc + 2 * k3.uc + k4.uc);
  clamp_estimates(z_);
}

void L1Autopilot::clamp_estimates(LawState& z) const {
  for (int i = 0; i < 2; ++i) {
    z.omega(i) = clamp_to_bounds(z.omega(i), params_.omega_bounds);
    z.mu(i) = clamp_to_bounds(z.mu(i), params_.mu_bounds);
    z.sigma(i) = clamp_to_bounds(z.sigma(i), params_.sigma_bounds);
  }
}

Vector2 L1Autopilot::update(const Vector4& state_abs, const Vector2& reference_abs, double dt_s) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s) || !state_abs.allFinite() || !reference_abs.allFinite()) {
    status_.last_update_rejected = true;
    return status_.command_deg;
  }
  if (params_.depth_origin_span_ft > 0.0 && std::abs(state_abs(0) - origin_ft_) > params_.depth_origin_span_ft)
    move_depth_origin(state_abs(0), state_abs);
  const Vector4 state = state_abs - Vector4(origin_ft_, 0.0, 0.0, 0.0);
  const Vector2 reference = reference_abs - Vector2(origin_ft_, 0.0);
  const double x_norm = state.norm();
  const int substeps = std::max(1, static_cast<int>(std::ceil(dt_s / params_.max_substep_s - 1e-9)));
  const double h = dt_s / substeps;
  for (int i = 0; i < substeps; ++i) substep(state, x_norm, reference, h);
  fill_status(state);
  status_.last_update_rejected = false;
  return status_.command_deg;
}

void L1Autopilot::fill_status(const Vector4& x) {
  status_.predicted_state = z_.x_hat;
  status_.prediction_error_norm = (z_.x_hat - x).norm();
  status_.omega_hat = z_.omega;
  status_.mu_hat = z_.mu;
  status_.sigma_hat = z_.sigma;
  for (int i = 0; i < 2; ++i) {
    status_.at_bound[i] = at_bound(z_.omega(i), params_.omega_bounds);
    status_.at_bound[2 + i] = at_bound(z_.mu(i), params_.mu_bounds);
    status_.at_bound[4 + i] = at_bound(z_.sigma(i), params_.sigma_bounds);
  }
  status_.command_unsaturated_deg = z_.uc;
  status_.command_deg = saturate(z_.uc);
  status_.bow_saturated = std::abs(z_.uc(0)) >= params_.plane_limit_deg;
  status_.stern_saturated = std::abs(z_.uc(1)) >= params_.plane_limit_deg;
  status_.finite = z_.x_hat.allFinite() && z_.omega.allFinite() && z_.mu.allFinite() &&
                   z_.sigma.allFinite() && z_.uc.allFinite();
}

}  // namespace dive::control
