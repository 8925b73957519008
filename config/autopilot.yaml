# L1 adaptive autopilot: Lee & Singh (2014) eqs (16)-(33), paper's values.
# Controller units: x = (h ft, theta deg, h' ft/s, Q deg/s), planes in degrees (docs/reproduction.md).
autopilot:
  uncertainty_au: 1.6         # design matrix B0m = au * B0
  reference_model:            # Am = [0 I; -diag(w^2) -diag(2 zeta w)]
    omega1_radps: 0.1
    zeta1: 1.0
    omega2_radps: 0.1
    zeta2: 1.0
  gamma: 1000.0               # adaptation gain
  lyapunov_q: 500.0           # Q = q I4 in P Am + Am^T P = -Q
  filter_gain_kf: 5.0         # low-pass D(s) = kf / s
  omega_initial: 1.0e-4       # Omega_hat(0) = 1e-4 I
  # (The law saturates at the one plane limit, plant.yaml plant.plane_limit_deg.)
  max_substep_s: 0.001        # RK4 sub-step of the law between samples
  predictor_uses_applied_input: true
  # The law's depth origin follows the vehicle: moved (bumplessly) to its depth when it is farther than
  # this from it. 0 = the paper's fixed origin at the surface, under which the law degrades with depth
  # (L1Autopilot::move_depth_origin; docs/reproduction.md, "Depth origin").
  depth_origin_span_m: 30.0
  projection:
    epsilon: 1.0e-4
    omega: {lower: 1.0e-4, upper: 20.0}
    mu: {lower: -20.0, upper: 20.0}
    sigma: {lower: -20.0, upper: 20.0}

command_generator:            # eq (33): (s^2 + 2 zeta1 w1 s + w1^2)(s^2 + 2 zeta2 w2 s + w2^2)
  omega1_radps: 0.1
  zeta1: 1.0
  omega2_radps: 0.1
  zeta2: 1.0
  handback_landing_s: 2.0     # after a hand-back, the reference moves to a course that lands on the target
                              # over this long (a few degrees of braking plane, far below 2 deg per step)
  landing_tolerance_m: 0.03   # a restarted or handed-back course may run this far past the target unbraked:
                              # braking one that crosses by centimetres stopped the vehicle short, creeping
                              # in (1.23 m short at 0.066 m/s: within 0.6 m after 33 s at 0, 14 s at 3 cm)

estimator:                    # what the law sees of the vehicle (issue 13; docs/soak.md, "Sensor noise")
  kind: none                  # none: the measurement itself (the paper assumes perfect measurements);
                              # kalman: a Kalman filter on the nominal model (plant.yaml's plant linearised
                              # about rest, predicting with the planes the vehicle reports as applied);
                              # low_pass: the older first-order low-pass per channel (below)
  low_pass:                   # kind low_pass only: time constant per controller channel, 0 = that channel raw
    depth_tau_s: 0.0
    pitch_tau_s: 0.0
    depth_rate_tau_s: 0.0
    pitch_rate_tau_s: 0.0
  kalman:                     # kind kalman only
    # What the nominal model leaves out, as white accelerations on heave and pitch: here the paper's 1x
    # sea (plant.yaml disturbance, scale 1) through the nominal model, the values the sensor-noise profile
    # derives (its comment; tests/unit/estimator_config_test.cpp checks the derivation). Scale them with
    # the sea's variance. 35x less on heave made the filter trust its model over the sea and trip the
    # watchdog's prediction-error detector in a soak (docs/soak.md, "The Kalman estimator").
    heave_accel_density_m2ps3: 3.25e-6          # (m/s^2)^2/Hz = 3.50e-5 ft^2/s^3
    pitch_accel_density_rad2ps3: 1.93e-12       # (rad/s^2)^2/Hz
    sensor:                   # the sensors' standard deviations (a pressure gauge, an AHRS, a DVL). The
                              # plant's emulated sensors are the soak profile's `sensor:` section, which the
                              # autopilot does not read: a profile shares them with a YAML anchor.
      depth_noise_std_m: 0.05
      pitch_noise_std_deg: 0.05
      heave_noise_std_mps: 0.01
      pitch_rate_noise_std_degps: 0.02
