#pragma once
// Physical constants and hydrodynamic coefficients of the dive-plane model
// (Lee & Singh 2014, Appendix 1; the submarine of Dumlu & Istefanopulos). Imperial units as in the paper.
#include <string>

namespace dive::model {

struct HydroCoefficients {
  double z_w = -0.0110, z_wdot = -0.0075, z_qdot = -0.0045, z_q = -0.0002;
  double z_bow = -0.0025, z_stern = -0.0050;
  double m_w = 0.0030, m_wdot = -0.0002, m_qdot = -0.0025, m_q = -0.0004;
  double m_bow = 0.0005, m_stern = -0.0025;
};

// Unmodeled cross-flow drag of Case 3 (paper: Zn = -1.2e4 w|w| - 1.6e4 Q|Q|, Mn = -2.0e4 w|w| - 3.0e4 Q|Q|).
// The text does not say whether these are accelerations added to the w/Q equations or a force and
// moment scaled like Zd, Md. `as_force` picks the reading (see docs/reproduction.md).
struct NonlinearTerms {
  bool enabled = false;
  bool as_force = true;
  double zn_ww = -1.2e4, zn_qq = -1.6e4;  // slug (force reading) per (ft/s)^2, (rad/s)^2
  double mn_ww = -2.0e4, mn_qq = -3.0e4;
};

struct PlantParams {
  double length_ft = 286.0;
  double speed_ftps = 8.43;
  double mass_slug = 1.52e5;
  double rho_slugpft3 = 2.0;
  double gravity_ftps2 = 32.2;
  double zg_minus_zb_ft = -1.5;
  double iy_nd = 5.6867e-4;  // non-dimensional pitch inertia I'y
  HydroCoefficients coeff;
  NonlinearTerms nonlinear;
  double plane_limit_deg = 30.0;
  double plane_rate_limit_degps = 0.0;  // 0 = no rate limit (the paper has none)
  // Transport delays (model/transport_delay.hpp: rounded up to whole plant steps); 0 = none, the paper's.
  double actuator_delay_s = 0.0;  // a plane command reaches the actuator this much later
  double sensor_delay_s = 0.0;    // a measurement reports the vehicle as it was this much earlier

  // Returns an empty string when valid, else the first problem found.
  [[nodiscard]] std::string validate() const;
};

}  // namespace dive::model
