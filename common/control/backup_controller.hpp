#pragma once
// Fixed-gain backup: a discrete LQR designed at start-up from the nominal linear model (about rest),
// tracking a slower depth reference. Deliberately simple and non-adaptive, so it keeps working when
// the L1 law is dead or diverging. Pure: state and dt in, planes out.
#include <Eigen/Dense>
#include <string>

#include "control/command_generator.hpp"
#include "control/landing_reference.hpp"
#include "model/dive_plane_model.hpp"
#include "model/plant_params.hpp"
#include "model/units.hpp"

namespace dive::control {

struct BackupParams {
  // Bryson's rule: the largest acceptable excursion of each state and plane sets its weight.
  double max_heave_ftps = 0.5, max_pitch_rad = 0.05, max_pitch_rate_radps = 0.01, max_depth_error_ft = 2.0;
  double max_plane_rad = 0.5;
  double design_dt_s = 0.02;       // control period the gain is designed for
  CommandGeneratorParams reference{0.05, 1.0, 0.05, 1.0};  // slower than the L1 reference
  // Where the planes saturate: the one plane limit, plant.yaml plant.plane_limit_deg (the watchdog's
  // config loader sets it from there); by default the plant's default limit.
  double plane_limit_rad = model::rad_from_deg(model::PlantParams{}.plane_limit_deg);

  [[nodiscard]] std::string validate() const;
};

class BackupController {
 public:
  BackupController(const BackupParams& p, const model::DivePlaneModel& nominal);

  // Restarts the reference at the vehicle's depth and depth rate (bumpless take-over), braking as much
  // as it takes to settle on target_ft without crossing it (landing_reference.hpp).
  void track_from(const model::PlantState& s, double depth_rate_ftps, double target_ft);
  // Advances the reference toward target_ft and returns the saturated planes (rad).
  model::PlaneAngles update(const model::PlantState& s, double target_ft, double dt_s);
  [[nodiscard]] double reference_ft() const { return reference_.reference(); }
  [[nodiscard]] const Eigen::Matrix<double, 2, 4>& gain() const { return k_; }

 private:
  BackupParams p_;
  Eigen::Matrix<double, 2, 4> k_;  // u = -K (w, theta, Q, h - h_ref)
  CommandGenerator reference_;
  LandingReference landing_;  // on the reference's filter: its initial acceleration is the free coordinate
};

}  // namespace dive::control
