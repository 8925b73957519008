# Sample accounting across restarts (sequenced lockstep: each fault at a plant hold point): the dive of
# record-clean.yaml with the autopilot killed (SIGKILL) and
# restarted, then the watchdog. A restarted service's writers are new DDS writers; each waits for the
# recorder before its first write (--wait-for-recorder), so every writer, the restarted ones included, must
# have recorded = written. The autopilot comes back well before the watchdog is killed, and the watchdog
# hands the planes back within its recovery time, so the run ends NOMINAL.
name: record-restart
initial_depth_m: 20.0
disturbance: {scale: 1, seed: 41}
commands:
  period_s: 120
  sequence:
    - {at_s: 0, depth_m: 25.0}
faults:
  period_s: 120
  events:
    - {at_s: 20, action: kill, target: dive-autopilot, for_s: 10}
    - {at_s: 60, action: kill, target: dive-watchdog, for_s: 10}
pass:
  max_lost_samples: 0
  final_mode: NOMINAL
