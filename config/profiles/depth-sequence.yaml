# A sequence of depth commands, up and down (steps up to 9 m, under the 30-degree plane limit), no disturbance.
name: depth-sequence
initial_depth_m: 10.0
disturbance: {scale: 0, seed: 3}
commands:
  period_s: 1800
  sequence:
    - {at_s: 0, depth_m: 15.0}
    - {at_s: 400, depth_m: 24.0}
    - {at_s: 800, depth_m: 17.0}
    - {at_s: 1200, depth_m: 10.0}
pass:
  max_settled_error_m: 0.1
  max_pitch_deg: 1.0
  final_mode: NOMINAL
  max_backup_fraction: 0.05
  max_lost_samples: 0
