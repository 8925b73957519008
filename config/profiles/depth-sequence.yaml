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
  # Each limit is at most twice the worst measured: 20 seeds of one period (`dive-soak campaign`) and the
  # CI hour, docs/soak.md "Limits against 20 seeds"; a limit further out says its physical reason.
  max_settled_error_m: 0.086   # worst 0.043 m
  max_pitch_deg: 0.0058        # worst 0.0029 deg (every run)
  final_mode: NOMINAL
  max_fallbacks: 0             # no fault: the watchdog never takes over (0 in every run measured)
  max_backup_fraction: 0.0
  max_lost_samples: 0
