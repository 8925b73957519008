# Paper Table 5, 10x random disturbance: "not controlled". The run passes when the watchdog takes
# over (fallback engaged) and the vehicle stays within its operating limits, without a crash.
name: sea-10x
initial_depth_m: 20.0
disturbance: {scale: 10, seed: 101}
commands:
  period_s: 600
  sequence:
    - {at_s: 0, depth_m: 29.144}
    - {at_s: 300, depth_m: 20.0}
pass:
  # Not the law's performance (the paper does not control this sea) but the vehicle's safety: the
  # watchdog's operating limits, so these stand far from the measured (pitch at most 1.66 deg, depth
  # 16.9-31.8 m: docs/soak.md "Limits against 20 seeds").
  expect_fallback: true      # at least one BACKUP entry for a non-convergence reason
  max_pitch_deg: 20.0        # watchdog.yaml operating_limits.max_pitch_deg
  min_depth_m: 0.0           # below the surface
  max_depth_m: 300.0         # watchdog.yaml operating_limits.max_depth_m
  max_lost_samples: 0
