# dive-watchdog: detectors (with hysteresis), operating limits, mode logic, backup controller.
# Thresholds were chosen from runs (docs/soak.md, docs/reproduction.md). Tracking envelope, from lockstep
# soaks with the detector off (tools/envelope-margin.py: the largest error held for tracking_hold_s per
# manoeuvre): the paper's controlled 5x sea, 84 manoeuvres over 7 seeds, at most 2.58 m (median 1.2 m);
# its uncontrolled 10x, 24 manoeuvres over 7 seeds, 1.8-9.2 m, 17 of 24 above 3 m (the saturation
# detector catches 10x too). 1.5 m tripped at 5x six times an hour and latched a CI soak.
# Prediction error: below 0.025 at 5x, 0.14 at 10x.
detectors:
  status_deadline_s: 0.25       # no autopilot status this long: frozen or dead (QoS deadline is the same)
  state_timeout_s: 2.0          # no vehicle state this long: SAFE
  saturation_hold_s: 10.0       # a plane at +-30 deg this long
  tracking_envelope_m: 3.0      # |h - h_model| around the reference-model response
  tracking_clear_m: 2.0
  tracking_hold_s: 2.0
  prediction_error_bound: 0.08  # |x_hat - x| in controller units (ft, deg)
  prediction_error_clear: 0.04
  prediction_error_hold_s: 2.0
  pinned_mask: 60               # at-bound bits that count: mu1 mu2 sigma1 sigma2 (omega sits at 1e-4 at rest)
  pinned_hold_s: 10.0
  clear_hold_s: 1.0             # a detector must stay clear this long before it counts as clear
operating_limits:
  max_pitch_deg: 20.0
  min_depth_m: 0.0
  max_depth_m: 300.0
  max_depth_rate_mps: 2.0
  hold_s: 0.5
modes:
  backup_grace_s: 30.0          # limits still exceeded this long under the backup: SAFE
  recovery_s: 10.0              # autopilot healthy this long before NOMINAL again
  bumpless_max_step_deg: 2.0    # largest plane step allowed at hand-back
  require_operator_ack: false   # true: recovery also needs `divectl resume`
  start_in_backup: true         # the autopilot must be healthy for recovery_s before it gets the planes
  max_auto_recoveries: 2        # a third fault within the window latches BACKUP until `divectl resume`
  recovery_window_s: 600.0
backup:                         # discrete LQR from the nominal model, Bryson weights
  max_heave_ftps: 0.5
  max_pitch_deg: 3.0
  max_pitch_rate_degps: 0.6
  max_depth_error_ft: 2.0
  max_plane_deg: 30.0
  design_dt_s: 0.02
  reference_omega_radps: 0.05   # slower than the L1's 0.1
  plane_limit_deg: 30.0
