#pragma once
// Nonlinear dive-plane dynamics, paper eqs (1)-(2) and h' = w cos(theta) - U0 sin(theta).
// Pure: state in, derivative out. Angles in radians, lengths in ft, time in s.
#include <Eigen/Dense>

#include "model/plant_params.hpp"

namespace dive::model {

struct PlantState {
  double heave_ftps = 0.0;      // w, body z velocity
  double pitch_rad = 0.0;       // theta
  double pitch_rate_radps = 0.0;  // Q
  double depth_ft = 0.0;        // h
};

struct PlaneAngles {
  double bow_rad = 0.0;
  double stern_rad = 0.0;
};

// External force/moment disturbance (Zd in slug ft/s^2, Md in slug ft^2/s^2).
struct Disturbance {
  double force_z = 0.0;
  double moment_m = 0.0;
};

struct PlantDerivative {
  double heave_accel = 0.0, pitch_rate = 0.0, pitch_accel = 0.0, depth_rate = 0.0;
};

class DivePlaneModel {
 public:
  explicit DivePlaneModel(const PlantParams& params);

  [[nodiscard]] PlantDerivative derivative(const PlantState& s, const PlaneAngles& planes,
                                           const Disturbance& d) const;

  // One RK4 step of length dt_s with planes and disturbance held over the step.
  [[nodiscard]] PlantState step_rk4(const PlantState& s, const PlaneAngles& planes,
                                    const Disturbance& d, double dt_s) const;

  // Input matrix of (w', Q') w.r.t. (bow, stern), both in rad: the paper's B0 = M^-1 [Z..; M..].
  [[nodiscard]] Eigen::Matrix2d input_matrix_rad() const { return input_matrix_; }
  // Linearisation about rest: d/dt (w, theta, Q) = A (w, theta, Q) (no input); used to check stability.
  [[nodiscard]] Eigen::Matrix3d linearised_free_dynamics() const;

  [[nodiscard]] const PlantParams& params() const { return params_; }

 private:
  // The right-hand-side terms held over an RK4 step (the planes' and the disturbance's), computed once
  // per step instead of once per stage: the same values, added in the same order.
  struct HeldInputs {
    double force_z, moment_m;  // Zd, Md scaled
    double planes_z, planes_m;  // rhs_input_ * (bow, stern)
  };
  [[nodiscard]] HeldInputs held_inputs(const PlaneAngles& planes, const Disturbance& d) const;
  // sin_pitch, cos_pitch: of s.pitch_rad (step_rk4 gets the later stages' by angle addition).
  [[nodiscard]] PlantDerivative derivative(const PlantState& s, const HeldInputs& in, double sin_pitch,
                                           double cos_pitch) const;

  PlantParams params_;
  Eigen::Matrix2d mass_inverse_;  // inverse of the added-mass coupling matrix M
  Eigen::Matrix2d input_matrix_;
  // Right-hand-side coefficients of the w and Q equations (before M^-1).
  double zw_, zq_, mw_, mq_, m_theta_, z_force_scale_, m_moment_scale_;
  Eigen::Matrix2d rhs_input_;
};

}  // namespace dive::model
