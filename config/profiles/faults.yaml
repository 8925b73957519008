# Fault injection on a 1x sea: the soak itself kills the autopilot mid-dive (SIGKILL, restarted 20 s later)
# and freezes it during a hold (SIGSTOP, SIGCONT 15 s later), and kills the watchdog once (restarted 10 s later:
# it comes back in BACKUP and hands the planes back after its recovery time). It also freezes the plant for
# 3 s of wall time (no state beyond the watchdog's 2 s state timeout: SAFE with the safe command held, then
# the backup once states are back, then the autopilot after its recovery time) and the recorder for 0.1 s
# (less than the plant's writer history holds in lockstep: nothing may be lost). Every autopilot fault
# must send the watchdog to BACKUP within max_detection_s of simulated time; faults are 600 s apart
# so the watchdog's latch (max_auto_recoveries in its window) never engages. Times in simulated s,
# applied at the first progress sample at or after them (about 5 s late in lockstep).
name: faults
initial_depth_m: 20.0
disturbance: {scale: 1, seed: 41}
commands:
  period_s: 600
  sequence:
    - {at_s: 0, depth_m: 29.144}
    - {at_s: 300, depth_m: 20.0}
faults:
  period_s: 1800
  events:
    - {at_s: 100, action: kill, target: dive-autopilot, for_s: 20}
    - {at_s: 750, action: pause, target: dive-autopilot, for_s: 15}
    - {at_s: 1350, action: kill, target: dive-watchdog, for_s: 10}
    - {at_s: 1050, action: pause, target: dive-plant, for_wall_s: 3}
    - {at_s: 1650, action: pause, target: dive-record, for_wall_s: 0.1}
pass:
  # Each limit is at most twice the worst measured (20 seeds x 1800 s of `dive-soak campaign`, the CI hour,
  # docs/soak.md "Limits against 20 seeds") or says its physical reason.
  max_detection_s: 0.27       # the realtime failover budget (the 0.25 s status deadline and one 50 Hz step):
                              # lockstep must not take longer in vehicle time; worst 0.06 s
  max_settled_error_m: 0.37   # |h - target| from 200 s after each operator command, restarts included; worst 0.188 m
  max_beyond_target_m: 0.3    # the peak past the target, whenever it comes (a restart, a hand-back); worst 0.188 m
  max_pitch_deg: 0.37         # worst 0.189 deg
  final_mode: NOMINAL
  max_backup_fraction: 0.15   # the faults' own backup time; worst 0.078 (a restarted autopilot matches in wall
                              # time, so the faster the lockstep the longer the backup flies in vehicle time)
  max_lost_samples: 0
