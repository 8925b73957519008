# Sample accounting, clean: a short calm dive with every service running to the end. Judged on the
# sample accounting alone (recorded = written for every writer of every reliable topic) and the final mode.
name: record-clean
initial_depth_m: 20.0
disturbance: {scale: 1, seed: 41}
commands:
  period_s: 120
  sequence:
    - {at_s: 0, depth_m: 25.0}
pass:
  max_lost_samples: 0
  final_mode: NOMINAL
