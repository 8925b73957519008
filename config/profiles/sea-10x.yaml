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
  expect_fallback: true      # at least one BACKUP entry for a non-convergence reason
  max_pitch_deg: 20.0        # the operating limit
  min_depth_m: 0.0
  max_depth_m: 300.0
  max_lost_samples: 0
