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

measurement_filter:           # dive-autopilot: first-order low-pass on each measurement before the law
  depth_tau_s: 0.0            # 0 = off (the paper assumes perfect measurements). With sensor noise the
  pitch_tau_s: 0.0            # paper's Gamma = 1000 adapts on the noise: see config/profiles/sensor-noise.yaml
  depth_rate_tau_s: 0.0       # and docs/soak.md for the measured effect and the settings that cope.
  pitch_rate_tau_s: 0.0
