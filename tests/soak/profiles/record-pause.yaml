# Sample accounting under a stalled recorder: the same dive as record-clean.yaml with dive-record stopped
# (SIGSTOP) for 8 s of wall time. In lockstep the vehicle flies on meanwhile, waiting 0.1 s for the stopped
# reader every 256 states (services.yaml plant.lockstep_ack_*): 20,480 states in the 8 s, past the writers'
# 4096-sample history (config/qos.yaml), so the recorder must come back to gaps and the verdict must FAIL
# on lost samples.
name: record-pause
initial_depth_m: 20.0
disturbance: {scale: 1, seed: 41}
commands:
  period_s: 120
  sequence:
    - {at_s: 0, depth_m: 25.0}
faults:
  period_s: 120
  events:
    - {at_s: 40, action: pause, target: dive-record, for_wall_s: 8}
pass:
  max_lost_samples: 0
  final_mode: NOMINAL
