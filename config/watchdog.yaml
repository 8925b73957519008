# dive-watchdog: detectors (with hysteresis), operating limits, mode logic, backup controller.
# Thresholds were chosen from runs (docs/soak.md, docs/reproduction.md). Tracking envelope, from lockstep
# soaks with the detector off (tools/envelope-margin.py: the largest error held for tracking_hold_s per
# manoeuvre) at the corrected seas (issue 9: the DDS plant's sea had been 1.41x its name): the paper's
# controlled 5x, 39 manoeuvres over seeds 55-57, median 0.57-0.72 m, at most 2.07 m (1.5 m would trip 3 of
# them); its uncontrolled 10x, seeds 101 and 2, up to 4.1-4.6 m, caught first by the prediction error.
# Prediction error: below 0.025 at 5x.
# Calm water (tests/failover/calm_matrix_test.py, docs/soak.md "Detector margins in calm water"): surface 5 m / 1 m /
# 0 m, Table 2 50-90 ft, 0 -> 60 m, 50 m -> 0 m: |h - h_model| at most 1.55 m (surfacing from 50 m at the 0.25 m/s
# reference rate limit), prediction error at most 0.0097, the bow at 30 deg for up to 201 s, mu/sigma at a bound
# for up to 51 s, |depth rate| at most 0.27 m/s. 10x, the same dive over seeds 1-4: |h - h_model| 1.5-3.2 m,
# prediction error 0.09-4.6 (3 of 4 dives fall back: PREDICTION_ERROR, then TRACKING_ERROR).
detectors:
  status_deadline_s: 0.25       # no autopilot status this long: frozen or dead; not below qos.yaml
                                # autopilot_status.deadline_s (checked at load: the autopilot only promises that)
  state_timeout_s: 2.0          # no vehicle state this long: SAFE; not below qos.yaml state.deadline_s (checked)
  saturation_hold_s: 10.0       # a plane at +-30 deg this long AND no progress (below) is a fault
  tracking_envelope_m: 3.0      # |h - h_model| around the reference-model response
  tracking_clear_m: 2.0
  tracking_hold_s: 2.0
  prediction_error_bound: 0.08  # |x_hat - x| in controller units (ft, deg); calm max 0.0097, 10x 0.09-4.6
  prediction_error_clear: 0.04
  prediction_error_hold_s: 2.0
  pinned_mask: 60               # at-bound bits that count: mu1 mu2 sigma1 sigma2 (omega sits at 1e-4 at rest)
  pinned_hold_s: 10.0           # estimates at their bounds this long AND no progress is a fault
  # No progress: |h - target| >= progress_floor_m and not smaller than progress_window_s ago, judged afresh
  # from each new target. Saturation alone is normal (paper Table 2 flies 50-90 ft with the bow at 30 deg)
  # and sigma sits at its bound through a whole 24 h soak, so neither is a fault while the vehicle closes
  # on its target. Measured against the reference model instead, the paper's controlled 5x sea tripped it:
  # with the bow at 30 deg a 9 m ascent fell 1.3 -> 2.0 m behind the model while closing on the target.
  progress_floor_m: 2.0         # a vehicle this close to its target is holding, not stuck (5x holds within 0.3 m)
  progress_window_s: 10.0       # = the holds: "not shrinking" over the time a plane or estimate has been pinned
  clear_hold_s: 1.0             # a detector must stay clear this long before it counts as clear
operating_limits:
  max_pitch_deg: 20.0
  min_depth_m: -0.05            # the hull at the surface, 5 cm of tolerance: a surfacing (target 0 m) lands without
                                # crossing it (calm matrix: surfacings end 0.026-0.032 m below the surface)
  max_depth_m: 300.0            # the one max depth: the autopilot's accepted range derives from it
  max_depth_rate_mps: 2.0       # calm max 0.27 m/s; services.yaml autopilot.max_depth_rate_mps (0.25) must stay below
  hold_s: 0.5
  target_margin_m: 1.0          # the autopilot's deepest target lies this far above max_depth_m: at depth the sea's
                                # tracking error (up to 0.25 m at 1x) must not reach the limit
  surface_target_margin_m: 0.05 # its shallowest this far below min_depth_m, so 0 m (surfacing) is a target. Together
                                # the one depth range [0, 299] m (services.yaml has none of its own)
modes:
  backup_grace_s: 30.0          # limits still exceeded this long under the backup: SAFE
  recovery_s: 10.0              # autopilot healthy this long before NOMINAL again
  bumpless_max_step_deg: 2.0    # largest plane step allowed at hand-back
  bumpless_filter_s: 1.0        # the law-vs-applied gap (same step) is low-passed over this time constant: at 10x
                                # the hand-back came after 10.6-33 s of health (minutes with one raw sample)
  require_operator_ack: false   # true: recovery also needs `divectl resume`
  start_in_backup: true         # the autopilot must be healthy for recovery_s before it gets the planes
  max_auto_recoveries: 2        # a third fault within the window latches BACKUP until `divectl resume`
  recovery_window_s: 600.0
backup:                         # discrete LQR from the nominal model, Bryson weights (the largest acceptable excursion
                                # of each state and plane); SI here, converted to the law's ft/rad at load
  max_heave_mps: 0.1524         # = 0.5 ft/s
  max_pitch_deg: 3.0
  max_pitch_rate_degps: 0.6
  max_depth_error_m: 0.6096     # = 2 ft
  max_plane_deg: 30.0           # a weight, not a limit: the planes saturate at plant.yaml plant.plane_limit_deg
  design_dt_s: 0.02
  reference_omega_radps: 0.05   # slower than the L1's 0.1
