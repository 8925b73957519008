# Gust steps on a 1x sea: a heave force and a pitch moment switched on and held (a wave slam, a
# density front), once at each held depth. The adaptive law must absorb them without the watchdog.
# force_z_n 35.6 kN (8000 slug ft/s^2 = 8000 lbf) is about a third of what both planes at 30 deg can
# push; moment_m_nm 271 kN m (2e5 slug ft^2/s^2 = 2e5 lbf ft) about what the stern plane gives at 3 deg.
# Gust times count from the plant's start.
name: gusts
initial_depth_m: 20.0
disturbance: {scale: 1, seed: 21}
commands:
  period_s: 600
  sequence:
    - {at_s: 0, depth_m: 29.144}
    - {at_s: 300, depth_m: 20.0}
gusts:
  period_s: 600
  steps:
    - {at_s: 150, duration_s: 60, force_z_n: 35585.772922084, moment_m_nm: 271163.5896662801}
    - {at_s: 450, duration_s: 60, force_z_n: -35585.772922084, moment_m_nm: -271163.5896662801}
pass:
  # Each limit is at most twice the worst measured: 20 seeds of one period (`dive-soak campaign`) and the
  # CI hour, docs/soak.md "Limits against 20 seeds"; a limit further out says its physical reason.
  max_settled_error_m: 0.05    # worst 0.025 m
  max_pitch_deg: 0.088         # worst 0.0444 deg
  final_mode: NOMINAL
  max_fallbacks: 0             # no fault: the watchdog never takes over (0 in every run measured)
  max_backup_fraction: 0.0
  max_lost_samples: 0
