# Paper Table 5, 5x random disturbance (controlled in the paper, with the stern plane working hard).
name: sea-5x
initial_depth_m: 20.0
disturbance: {scale: 5, seed: 55}
commands:
  period_s: 600
  sequence:
    - {at_s: 0, depth_m: 29.144}
    - {at_s: 300, depth_m: 20.0}
pass:
  # Each limit is at most twice the worst measured: 20 seeds of one period (`dive-soak campaign`) and the
  # CI hour, docs/soak.md "Limits against 20 seeds"; a limit further out says its physical reason.
  max_settled_error_m: 0.58    # 200 s after each command, waves included; worst 0.2907 m (the CI hour)
  max_pitch_deg: 2.0           # worst 1.0415 deg (the CI hour)
  final_mode: NOMINAL
  # The paper controls this sea: no take-over.
  max_fallbacks: 0
  max_backup_fraction: 0.0
  max_lost_samples: 0
