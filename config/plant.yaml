# Plant emulator: Lee & Singh (2014) eqs (1)-(2), Appendix 1. SI units, the unit in each key's name;
# the model keeps the paper's imperial units and the loader converts at load (common/model/units.hpp:
# 1 ft = 0.3048 m, 1 slug = 14.593902937206364 kg, 1 slug ft/s^2 = 1 lbf = 4.4482216152605 N). Each
# value below is the double nearest the paper's figure (commented) that converts back to exactly that
# figure, so the model and every paper table are bit for bit what they were in ft: where the plain
# decimal (87.1728 m) lands one ulp off (285.99999999999994 ft), the next double is written instead.
# Every key is optional (the value here is the built-in default); unknown keys are rejected.
plant:
  length_m: 87.17280000000001           # L = 286 ft (87.1728 m)
  speed_mps: 2.569464                   # U0 = 8.43 ft/s, constant forward speed
  mass_kg: 2218273.246455367            # m = 1.52e5 slug
  density_kgpm3: 1030.7576367863921     # rho = 2.0 slug/ft^3 (1030.757636786392 kg/m^3), sea water
  gravity_mps2: 9.814560000000002       # g = 32.2 ft/s^2 (9.81456 m/s^2; the paper's, not the standard 9.80665)
  zg_minus_zb_m: -0.45720000000000005   # zG - zB = -1.5 ft (-0.4572 m): a restoring (stable) pitch
                                        # moment with the paper's sign convention
  iy_nd: 5.6867e-4            # I'y, non-dimensional
  plane_limit_deg: 30.0       # hydroplane saturation, both planes
  plane_rate_limit_degps: 0.0 # 0 = none (the paper has none)
  # Transport delays, 0 = none (the paper has none). Rounded up to whole plant steps (1.5 steps acts as 2;
  # common/model/transport_delay.hpp). Before the first delayed value arrives the planes hold their
  # initial angle and the sensors report the initial state (the vehicle at rest before t = 0).
  actuator_delay_s: 0.0       # a plane command reaches the actuator this much later
  sensor_delay_s: 0.0         # the state the vehicle reports is this old
  coefficients:               # non-dimensional hydrodynamic derivatives
    z_w: -0.0110
    z_wdot: -0.0075
    z_qdot: -0.0045
    z_q: -0.0002
    z_bow: -0.0025
    z_stern: -0.0050
    m_w: 0.0030
    m_wdot: -0.0002
    m_qdot: -0.0025
    m_q: -0.0004
    m_bow: 0.0005
    m_stern: -0.0025
  nonlinear:                  # Case 3 unmodeled cross-flow drag Zn, Mn: the paper's figures as printed.
    # Not SI: the paper gives them no unit, and their dimension depends on the reading as_force picks
    # (a force in slug ft/s^2 per (ft/s)^2, or an acceleration); the model applies them in the paper's
    # ft, s, rad (docs/configuration.md, "Units").
    enabled: false
    as_force: true            # true: a force/moment scaled like Zd, Md; false: added straight to w', Q'
    zn_ww: -1.2e4
    zn_qq: -1.6e4
    mn_ww: -2.0e4
    mn_qq: -3.0e4

disturbance:                  # Zd, Md: band-limited white noise through 1/(s + 5)
  scale: 0.0                  # 0 off; 1, 5, 10 = paper Table 5
  force_std_per_scale_n: 13344.664845781499  # 3000 slug ft/s^2 = 3000 lbf (13344.6648457815 N): stationary
                                              # std at scale 1 (peaks ~1e4 lbf as in Fig 4)
  moment_std_per_scale_nm: 4067.453844994201  # 3000 slug ft^2/s^2 = 3000 lbf ft
  filter_pole_radps: 5.0
  noise_sample_time_s: 0.01   # hold time of each noise sample
  seed: 1
