#pragma once
// L1 adaptive dive-plane autopilot, paper eqs (16)-(32).
// Controller units (see docs/reproduction.md, "Units"): x = (h ft, theta deg, h' ft/s, Q deg/s),
// plane commands uc = (bow, stern) in degrees. Pure: measurement and dt in, command out.
#include <Eigen/Dense>
#include <array>
#include <string>

#include "control/projection.hpp"

namespace dive::control {

using Vector4 = Eigen::Vector4d;
using Vector2 = Eigen::Vector2d;

struct L1Params {
  double omega1_radps = 0.1, zeta1 = 1.0;  // reference model Am, depth channel
  double omega2_radps = 0.1, zeta2 = 1.0;  // reference model Am, pitch channel
  double gamma = 1000.0;                   // adaptation gain
  double lyapunov_q = 500.0;               // Q = q I4
  double filter_gain_kf = 5.0;             // D(s) = 1/s, Kf = kf I
  ProjectionBounds omega_bounds{1e-4, 20.0, 1e-4};
  ProjectionBounds mu_bounds{-20.0, 20.0, 1e-4};
  ProjectionBounds sigma_bounds{-20.0, 20.0, 1e-4};
  double omega_initial = 1e-4;
  double plane_limit_deg = 30.0;
  double max_substep_s = 0.001;       // the law is integrated with RK4 sub-steps no longer than this
  bool predictor_uses_applied_input = true;  // feed the predictor the saturated (applied) planes
  // The law's depth coordinate counts from an origin that is moved to the vehicle's depth whenever the
  // vehicle is farther than this from it (and by move_depth_origin). 0 = the paper's fixed origin at
  // the surface. Why: see move_depth_origin. In ft, like the law's state (config: depth_origin_span_m).
  double depth_origin_span_ft = 0.0;

  [[nodiscard]] std::string validate() const;
};

// Everything the watchdog and operators need to judge the law (PX4 getRateControlStatus style).
struct L1Status {
  Vector4 predicted_state = Vector4::Zero();
  double prediction_error_norm = 0.0;
  Vector2 omega_hat = Vector2::Zero();
  Vector2 mu_hat = Vector2::Zero();
  Vector2 sigma_hat = Vector2::Zero();
  std::array<bool, 6> at_bound{};  // omega1, omega2, mu1, mu2, sigma1, sigma2
  Vector2 command_unsaturated_deg = Vector2::Zero();
  Vector2 command_deg = Vector2::Zero();
  bool bow_saturated = false, stern_saturated = false;
  bool finite = true;
  bool last_update_rejected = false;  // dt <= 0 or non-finite input: command held
};

class L1Autopilot {
 public:
  // nominal_input_deg: B0m, the design input matrix of (h'', Q') [ft/s^2, deg/s^2] w.r.t. planes [deg].
  L1Autopilot(const L1Params& params, const Eigen::Matrix2d& nominal_input_deg);

  // Initialises the predictor to the measured state (paper: x_hat(0) = x(0)); estimates to initial values.
  void reset(const Vector4& state);
  // Advances the law by dt_s with measurement x and reference y_r = (h_r ft, theta_r deg) held.
  // Returns the saturated plane command in degrees. dt <= 0 or non-finite input leaves everything
  // unchanged and returns the previous command (status().last_update_rejected).
  Vector2 update(const Vector4& state, const Vector2& reference, double dt_s);

  // Bumpless transfer: start from the plane angles another controller was applying.
  void set_command(const Vector2& command_deg);

  // Moves the depth origin of the law's coordinates to origin_ft (absolute depth, ft); `state` is the
  // current measurement (absolute). No-op when depth_origin_span_ft is 0 (the paper's fixed origin).
  // Why: the paper flies from x(0) = 0 at the surface, and the law is not depth-invariant although the
  // vehicle is (depth is a pure integrator in the plant): the reference model's -w^2 h and the
  // mu_hat |x| term make the estimates carry the absolute depth, so a 10 ft step needed 9.6/1.2 deg of
  // bow/stern from the surface, 24.6/12 deg from 50 m and saturated both planes from 150 m. Flying from an
  // origin near the vehicle gives the paper's figures at any depth. The move is bumpless: x_hat moves
  // with the origin and sigma_hat takes up the change of -Kg y_r and of mu_hat |x|, so neither the
  // predictor's nor the command's derivative jumps (sigma_hat is clamped to its bounds).
  void move_depth_origin(double origin_ft, const Vector4& state);
  [[nodiscard]] double depth_origin_ft() const { return origin_ft_; }

  // The status is completed when asked for (the batch simulator asks only for the command each step:
  // the estimates, bound flags and norms cost 7 % of a closed-loop step). Valid until the next update.
  [[nodiscard]] const L1Status& status() const {
    if (status_stale_) complete_status();
    return status_;
  }
  [[nodiscard]] const Vector2& command_deg() const { return status_.command_deg; }
  [[nodiscard]] const Eigen::Matrix4d& lyapunov_p() const { return p_; }
  [[nodiscard]] const Eigen::Matrix4d& reference_model() const { return am_; }
  [[nodiscard]] const Eigen::Matrix2d& reference_gain() const { return kg_; }

 private:
  struct LawState {  // the law's continuous-time state, integrated together
    Vector4 x_hat;
    Vector2 omega, mu, sigma, uc;
  };
  // The same state as 12 plain doubles for the RK4 loop (no Eigen temporaries or copies in the stages):
  // x_hat 0-3, omega 4-5, mu 6-7, sigma 8-9, uc 10-11.
  using Flat = std::array<double, 12>;
  struct Held {  // what stays fixed over one update: the measurement, its norm and Kg y_r
    double x[4];
    double x_norm;
    double kg_yr[2];
  };
  // A bound's constants, computed once (the same values ProjectionBounds' centre() and half_width() give).
  struct Bound {
    double lower, upper, centre, half_width, epsilon;
  };
  void derivative(const Flat& z, const Held& held, Flat& d) const;
  void substep(Flat& z, const Held& held, double h) const;
  void clamp_estimates(LawState& z) const;
  void set_origin(double origin_ft);
  // Sets the command part of the status now and leaves the rest to complete_status, for measurement x.
  void fill_status(const Vector4& x);
  void complete_status() const;
  [[nodiscard]] Vector2 saturate(const Vector2& u) const;

  L1Params params_;
  Eigen::Matrix4d am_;
  Eigen::Matrix<double, 4, 2> bm_;
  Eigen::Matrix4d p_;
  Eigen::Matrix<double, 2, 4> bmt_p_;  // Bm^T P, precomputed
  Eigen::Matrix2d kg_;
  // derivative()'s constants as channel pairs (lane 0: depth / bow, lane 1: pitch / stern), so both
  // channels go through one SIMD operation each: Am's non-zero entries (Am(2,0), Am(3,1)) and
  // (Am(2,2), Am(3,3)), the columns of B0m and of Bm^T P, and the estimates' clamp bounds.
  Eigen::Array2d am_pos_, am_rate_;
  Eigen::Array2d b0m_col_[2];
  Eigen::Array2d bmt_p_col_[4];
  Eigen::Array2d lower_[3], upper_[3];  // omega, mu, sigma
  Bound bounds_[3];                     // omega, mu, sigma
  LawState z_{};
  mutable L1Status status_{};
  mutable bool status_stale_ = false;
  Vector4 status_x_ = Vector4::Zero();  // the measurement of the last update, for prediction_error_norm
  double origin_ft_ = 0.0;  // the law's coordinates are (h - origin, theta, h', Q)
  // The origin as the offsets update() subtracts, kept with origin_ft_ (set_origin): a vector built from
  // (origin, 0, 0, 0) at each update was stored lane by lane and reloaded as 16-byte pairs, a
  // store-forwarding stall at the head of every update.
  Vector4 origin_state_ = Vector4::Zero();
  Vector2 origin_reference_ = Vector2::Zero();
};

// B0 in controller units from the plant's B0 in rad: heave row per degree, pitch row in deg/s^2 per deg.
Eigen::Matrix2d input_matrix_in_controller_units(const Eigen::Matrix2d& input_matrix_rad);

}  // namespace dive::control
