#include "control/l1_autopilot.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "control/lyapunov.hpp"
#include "model/pair_store.hpp"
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
  am_pos_ = Eigen::Array2d(am_(2, 0), am_(3, 1));
  am_rate_ = Eigen::Array2d(am_(2, 2), am_(3, 3));
  for (int j = 0; j < 2; ++j) b0m_col_[j] = nominal_input_deg.col(j).array();
  for (int j = 0; j < 4; ++j) bmt_p_col_[j] = bmt_p_.col(j).array();
  const ProjectionBounds* b[3] = {&p.omega_bounds, &p.mu_bounds, &p.sigma_bounds};
  for (int i = 0; i < 3; ++i) {
    bounds_[i] = {b[i]->lower, b[i]->upper, b[i]->centre(), b[i]->half_width(), b[i]->epsilon};
    lower_[i] = Eigen::Array2d::Constant(b[i]->lower);
    upper_[i] = Eigen::Array2d::Constant(b[i]->upper);
  }
  reset(Vector4::Zero());
}

void L1Autopilot::reset(const Vector4& state) {
  set_origin(params_.depth_origin_span_ft > 0.0 && std::isfinite(state(0)) ? state(0) : 0.0);
  z_.x_hat = state - origin_state_;
  z_.omega = Vector2::Constant(params_.omega_initial);
  z_.mu.setZero();
  z_.sigma.setZero();
  z_.uc.setZero();
  status_ = L1Status{};
  fill_status(z_.x_hat);
}

void L1Autopilot::set_origin(double origin_ft) {
  origin_ft_ = origin_ft;
  origin_state_ = Vector4(origin_ft, 0.0, 0.0, 0.0);
  origin_reference_ = Vector2(origin_ft, 0.0);
}

void L1Autopilot::set_command(const Vector2& command_deg) {
  z_.uc = command_deg;
  status_.command_deg = saturate(command_deg);
  status_.command_unsaturated_deg = command_deg;
  // The saturation and finiteness flags are of uc, which just changed: a status already completed
  // since the last update would otherwise report the old command's.
  status_stale_ = true;
}

void L1Autopilot::move_depth_origin(double origin_ft, const Vector4& state) {
  const double delta_ft = origin_ft - origin_ft_;
  if (!(params_.depth_origin_span_ft > 0.0) || !std::isfinite(delta_ft) || !state.allFinite() || delta_ft == 0.0)
    return;
  const Vector4 x_before = state - origin_state_;
  set_origin(origin_ft);
  const Vector4 x_after = state - origin_state_;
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

namespace {
constexpr int kXHat = 0, kOmega = 4, kMu = 6, kSigma = 8, kUc = 10;  // L1Autopilot::Flat's layout
constexpr int kLawStates = 12;
}  // namespace

// Inlined into substep's four stages (GCC kept one out-of-line copy, reached through memory each stage).
[[gnu::always_inline]] inline void L1Autopilot::derivative(const Flat& s, const Held& held, Flat& d) const {
  // RK4 stages may step past a bound; the law only ever sees estimates inside the set (an Omega_hat
  // stage below zero would turn the low-pass filter unstable).
  // Eqs 16-32 with Am = [0 I; -diag(w^2) -diag(2 zeta w)], Bm = [0; B0m], whose zero terms are skipped.
  // Both channels at once, lane by lane the same arithmetic in the same order as the scalar form (and
  // the Eigen matrix form before it): the result is the same to the last bit. Proj branches per lane.
  using A2 = Eigen::Array2d;
  using Pair = Eigen::Map<const A2>;
  const double lim = params_.plane_limit_deg, gamma = params_.gamma, kf = params_.filter_gain_kf;
  const double xn = held.x_norm;
  const A2 xh_pos = Pair(s.data() + kXHat), xh_rate = Pair(s.data() + kXHat + 2);
  const double xt0 = s[kXHat + 0] - held.x[0], xt1 = s[kXHat + 1] - held.x[1];
  const double xt2 = s[kXHat + 2] - held.x[2], xt3 = s[kXHat + 3] - held.x[3];
  const A2 om = Pair(s.data() + kOmega).max(lower_[0]).min(upper_[0]);
  const A2 mu = Pair(s.data() + kMu).max(lower_[1]).min(upper_[1]);
  const A2 sg = Pair(s.data() + kSigma).max(lower_[2]).min(upper_[2]);
  const A2 uc = Pair(s.data() + kUc);
  const A2 u_predictor = params_.predictor_uses_applied_input ? A2(uc.max(-lim).min(lim)) : uc;
  const A2 mu_x = mu * xn;
  const A2 est = om * u_predictor + mu_x + sg;
  // -Bm^T P x~
  const A2 grad = -(bmt_p_col_[0] * xt0 + bmt_p_col_[1] * xt1 + bmt_p_col_[2] * xt2 + bmt_p_col_[3] * xt3);
  const A2 f_omega = grad * u_predictor, f_mu = grad * xn;
  // Filtered control law (32): uc' = -kf (Omega uc + mu |x| + sigma - Kg yr), on the filter's own state.
  const A2 d_uc = ((om * uc + mu_x + sg) - Pair(held.kg_yr)) * -kf;
  const A2 b_eta = b0m_col_[0] * est(0) + b0m_col_[1] * est(1);
  const A2 d_rate = am_pos_ * xh_pos + am_rate_ * xh_rate + b_eta;
  const Bound &bo = bounds_[0], &bmu = bounds_[1], &bs = bounds_[2];
  Eigen::Map<A2>(d.data() + kXHat) = xh_rate;
  Eigen::Map<A2>(d.data() + kXHat + 2) = d_rate;
  auto proj = [&](const A2& theta, const A2& f, const Bound& b, int i) {
    return gamma * project_within(theta(i), f(i), b.centre, b.half_width, b.epsilon);
  };
  // Stored as pairs (model/pair_store.hpp): the RK4 sums read them back two lanes at a time.
  store_pair(d.data() + kOmega, proj(om, f_omega, bo, 0), proj(om, f_omega, bo, 1));
  store_pair(d.data() + kMu, proj(mu, f_mu, bmu, 0), proj(mu, f_mu, bmu, 1));
  store_pair(d.data() + kSigma, proj(sg, grad, bs, 0), proj(sg, grad, bs, 1));
  Eigen::Map<A2>(d.data() + kUc) = d_uc;
}

void L1Autopilot::substep(Flat& z, const Held& held, double h) const {
  // Classic RK4. The weighted sum k1 + 2 k2 + 2 k3 + k4 is accumulated stage by stage, in the same
  // left-to-right order, so only one slope and one stage are kept.
  Flat k, stage, sum;
  const double half_h = 0.5 * h;
  derivative(z, held, k);
  for (int j = 0; j < kLawStates; ++j) sum[j] = k[j];
  for (int j = 0; j < kLawStates; ++j) stage[j] = z[j] + half_h * k[j];
  derivative(stage, held, k);
  for (int j = 0; j < kLawStates; ++j) sum[j] = sum[j] + 2.0 * k[j];
  for (int j = 0; j < kLawStates; ++j) stage[j] = z[j] + half_h * k[j];
  derivative(stage, held, k);
  for (int j = 0; j < kLawStates; ++j) sum[j] = sum[j] + 2.0 * k[j];
  for (int j = 0; j < kLawStates; ++j) stage[j] = z[j] + h * k[j];
  derivative(stage, held, k);
  const double h6 = h / 6.0;
  for (int j = 0; j < kLawStates; ++j) z[j] += h6 * (sum[j] + k[j]);
  for (int i = 0; i < 2; ++i) {
    z[kOmega + i] = clamp_value(z[kOmega + i], bounds_[0].lower, bounds_[0].upper);
    z[kMu + i] = clamp_value(z[kMu + i], bounds_[1].lower, bounds_[1].upper);
    z[kSigma + i] = clamp_value(z[kSigma + i], bounds_[2].lower, bounds_[2].upper);
  }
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
  const Vector4 state = state_abs - origin_state_;
  const Vector2 reference = reference_abs - origin_reference_;
  const int substeps = std::max(1, static_cast<int>(std::ceil(dt_s / params_.max_substep_s - 1e-9)));
  const double h = dt_s / substeps;
  Held held{};
  for (int k = 0; k < 4; ++k) held.x[k] = state(k);
  held.x_norm = state.norm();
  const Vector2 kg_yr = kg_ * reference;
  held.kg_yr[0] = kg_yr(0);
  held.kg_yr[1] = kg_yr(1);
  Flat z;
  for (int k = 0; k < 4; ++k) z[kXHat + k] = z_.x_hat(k);
  for (int i = 0; i < 2; ++i) {
    z[kOmega + i] = z_.omega(i);
    z[kMu + i] = z_.mu(i);
    z[kSigma + i] = z_.sigma(i);
    z[kUc + i] = z_.uc(i);
  }
  for (int i = 0; i < substeps; ++i) substep(z, held, h);
  for (int k = 0; k < 4; ++k) z_.x_hat(k) = z[kXHat + k];
  for (int i = 0; i < 2; ++i) {
    z_.omega(i) = z[kOmega + i];
    z_.mu(i) = z[kMu + i];
    z_.sigma(i) = z[kSigma + i];
    z_.uc(i) = z[kUc + i];
  }
  fill_status(state);
  status_.last_update_rejected = false;
  return status_.command_deg;
}

void L1Autopilot::fill_status(const Vector4& x) {
  status_.command_unsaturated_deg = z_.uc;
  status_.command_deg = saturate(z_.uc);
  status_x_ = x;
  status_stale_ = true;
}

void L1Autopilot::complete_status() const {
  status_.predicted_state = z_.x_hat;
  status_.prediction_error_norm = (z_.x_hat - status_x_).norm();
  status_.omega_hat = z_.omega;
  status_.mu_hat = z_.mu;
  status_.sigma_hat = z_.sigma;
  for (int i = 0; i < 2; ++i) {
    status_.at_bound[i] = at_bound(z_.omega(i), params_.omega_bounds);
    status_.at_bound[2 + i] = at_bound(z_.mu(i), params_.mu_bounds);
    status_.at_bound[4 + i] = at_bound(z_.sigma(i), params_.sigma_bounds);
  }
  status_.bow_saturated = std::abs(z_.uc(0)) >= params_.plane_limit_deg;
  status_.stern_saturated = std::abs(z_.uc(1)) >= params_.plane_limit_deg;
  status_.finite = z_.x_hat.allFinite() && z_.omega.allFinite() && z_.mu.allFinite() &&
                   z_.sigma.allFinite() && z_.uc.allFinite();
  status_stale_ = false;
}

}  // namespace dive::control
