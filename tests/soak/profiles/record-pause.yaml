# Sample accounting under a stalled recorder: the same dive as record-clean.yaml with dive-record stopped
# (SIGSTOP) for 3 s of wall time. In lockstep the vehicle flies on meanwhile (the writers keep the last
# writer_depth samples for it, config/qos.yaml), so the recorder must come back to gaps and the verdict
# must FAIL on lost samples.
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
    - {at_s: 40, action: pause, target: dive-record, for_wall_s: 3}
pass:
  max_lost_samples: 0
  final_mode: NOMINAL
