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
  max_settled_error_m: 0.1   # |h - target| once 200 s have passed since the last command
  max_pitch_deg: 1.0
  final_mode: NOMINAL
  max_backup_fraction: 0.05  # share of the run outside NOMINAL (start-up takes ~10 s)
  max_lost_samples: 0
