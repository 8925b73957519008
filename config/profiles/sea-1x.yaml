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
  # Each limit is at most twice the worst measured: 20 seeds of one period (`dive-soak campaign`) and the
  # CI hour, docs/soak.md "Limits against 20 seeds"; a limit further out says its physical reason.
  max_settled_error_m: 0.061   # worst 0.0307 m
  max_pitch_deg: 0.094         # worst 0.0471 deg (the CI hour)
  final_mode: NOMINAL
  max_fallbacks: 0             # no fault: the watchdog never takes over (0 in every run measured)
  max_backup_fraction: 0.0
  max_lost_samples: 0
