# Paper Table 5, 1x random disturbance (controlled).
name: sea-1x
initial_depth_m: 20.0
disturbance: {scale: 1, seed: 11}
commands:
  period_s: 600
  sequence:
    - {at_s: 0, depth_m: 29.144}
    - {at_s: 300, depth_m: 20.0}
pass:
  max_settled_error_m: 0.3
  max_pitch_deg: 2.0
  final_mode: NOMINAL
  max_backup_fraction: 0.05
  max_lost_samples: 0
