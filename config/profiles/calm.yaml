# No disturbance: a repeating 20 -> 29.14 -> 20 m manoeuvre (30 ft steps, paper Table 3 size).
name: calm
initial_depth_m: 20.0
disturbance: {scale: 0, seed: 1}
commands:
  period_s: 600            # the sequence repeats every period_s simulated seconds
  sequence:
    - {at_s: 0, depth_m: 29.144}
    - {at_s: 300, depth_m: 20.0}
pass:
  # Each limit is at most twice the worst measured: 20 seeds of one period (`dive-soak campaign`) and the
  # CI hour, docs/soak.md "Limits against 20 seeds"; a limit further out says its physical reason.
  max_settled_error_m: 0.055   # |h - target| once 200 s have passed since the last command; worst 0.0277 m
  max_pitch_deg: 0.006         # worst 0.003 deg (every run)
  final_mode: NOMINAL
  max_fallbacks: 0             # no fault: the watchdog never takes over (0 in every run measured)
  max_backup_fraction: 0.0
  max_lost_samples: 0
