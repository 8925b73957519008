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
  # Settled error 200 s after each command, waves included. At the sea this profile names (the DDS plant
  # drew the disturbance 1.41x too strong until issue 9), 0.20-0.23 m over seeds 55-57 with no fallback;
  # 1.0 m is the session-2 threshold, restored (it had been loosened to 1.5 m against the 1.41x sea).
  max_settled_error_m: 1.0
  max_pitch_deg: 5.0
  final_mode: NOMINAL
  max_backup_fraction: 0.2
  max_lost_samples: 0
