# Sensor noise and dropouts on a 1x sea: the state the vehicle publishes is a measurement (Gaussian
# noise on depth, pitch, heave velocity and pitch rate, at levels typical of a pressure sensor, an
# AHRS and a DVL), and samples are lost in bursts of up to 5 (0.1 s at 50 Hz). The recording holds
# the measurements, so the settled-error threshold includes the depth noise (4.5 sigma = 0.23 m).
#
# The paper's law (Gamma = 1000) assumes perfect measurements: without the measurement filter this
# profile fails (docs/soak.md: the estimates slam between their bounds, the watchdog takes over for
# tracking error and latches BACKUP). The autopilot's measurement low-pass, set here, is what makes
# the noise livable; the time constants are the middle of the range that passed (docs/soak.md). With
# it alone the planes still chatter full-scale (RMS 92 / 198 deg/s); the law's kf = 1 cuts that 4x.
name: sensor-noise
initial_depth_m: 20.0
disturbance: {scale: 1, seed: 31}
sensor:
  depth_noise_std_m: 0.05
  pitch_noise_std_deg: 0.05
  heave_noise_std_mps: 0.01
  pitch_rate_noise_std_degps: 0.02
  dropout_probability: 0.005    # per delivered sample: about one dropout every 4 s
  dropout_max_samples: 5
  seed: 32
config:
  autopilot.yaml:
    measurement_filter: {depth_tau_s: 4.0, pitch_tau_s: 0.5, depth_rate_tau_s: 4.0, pitch_rate_tau_s: 0.5}
    autopilot: {filter_gain_kf: 1.0}   # the law's low-pass D(s) = kf/s slower than the paper's 5: planes move 4x less
commands:
  period_s: 600
  sequence:
    - {at_s: 0, depth_m: 29.144}
    - {at_s: 300, depth_m: 20.0}
pass:
  max_settled_error_m: 0.35
  max_pitch_deg: 2.0
  final_mode: NOMINAL
  # Restored to the session-2 budget (issue 9). It had been loosened to 10 % because a saturation take-over
  # was handed back only once the noisy command came within 2 deg of the applied planes (up to 180 s of
  # BACKUP an hour). Saturation is now a fault only with a loss of progress, and the hand-back compares
  # the status and the planes of the same step, low-passed (docs/soak.md).
  max_backup_fraction: 0.05
  max_lost_samples: 0
