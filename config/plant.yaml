# Plant emulator: Lee & Singh (2014) eqs (1)-(2), Appendix 1. Imperial units as in the paper.
# Every key is optional (the value here is the built-in default); unknown keys are rejected.
plant:
  length_ft: 286.0            # L
  speed_ftps: 8.43            # U0, constant forward speed
  mass_slug: 1.52e5           # m
  rho_slugpft3: 2.0           # sea-water density
  gravity_ftps2: 32.2
  zg_minus_zb_ft: -1.5        # gives a restoring (stable) pitch moment with the paper's sign convention
  iy_nd: 5.6867e-4            # I'y, non-dimensional
  plane_limit_deg: 30.0       # hydroplane saturation, both planes
  plane_rate_limit_degps: 0.0 # 0 = none (the paper has none)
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
  nonlinear:                  # Case 3 unmodeled cross-flow drag Zn, Mn
    enabled: false
    as_force: true            # true: a force/moment scaled like Zd, Md; false: added straight to w', Q'
    zn_ww: -1.2e4
    zn_qq: -1.6e4
    mn_ww: -2.0e4
    mn_qq: -3.0e4

disturbance:                  # Zd, Md: band-limited white noise through 1/(s + 5)
  scale: 0.0                  # 0 off; 1, 5, 10 = paper Table 5
  force_std_per_scale: 3000.0   # slug ft/s^2, stationary std at scale 1 (peaks ~1e4 as in Fig 4)
  moment_std_per_scale: 3000.0  # slug ft^2/s^2
  filter_pole_radps: 5.0
  noise_sample_time_s: 0.01   # hold time of each noise sample
  seed: 1
