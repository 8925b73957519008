# Sensor noise and dropouts on a 1x sea: the state the vehicle publishes is a measurement (Gaussian
# noise on depth, pitch, heave velocity and pitch rate, at levels typical of a pressure sensor, an
# AHRS and a DVL), and samples are lost in bursts of up to 5 (0.1 s at 50 Hz). The recording holds
# the measurements, so the settled-error threshold includes the depth noise (4.5 sigma = 0.23 m).
#
# The paper's law (Gamma = 1000) assumes perfect measurements: with the raw measurements this profile
# fails (docs/soak.md: the estimates slam between their bounds, the watchdog takes over for tracking
# error and latches BACKUP). The autopilot's per-channel low-pass (4 / 0.5 / 4 / 0.5 s) makes it
# livable; the profile flies the Kalman estimator (issue 13; autopilot.yaml `estimator:`), told the same
# sensor sigmas as the plant's sensor model below (YAML anchors: typed once) and the 1x sea as its
# process noise.
name: sensor-noise
initial_depth_m: 20.0
disturbance: {scale: 1, seed: 31}
sensor:
  depth_noise_std_m: &depth_noise_std_m 0.05
  pitch_noise_std_deg: &pitch_noise_std_deg 0.05
  heave_noise_std_mps: &heave_noise_std_mps 0.01
  pitch_rate_noise_std_degps: &pitch_rate_noise_std_degps 0.02
  dropout_probability: 0.005    # per delivered sample: about one dropout every 4 s
  dropout_max_samples: 5
  seed: 32
config:
  autopilot.yaml:
    estimator:
      kind: kalman
      low_pass: {depth_tau_s: 4.0, pitch_tau_s: 0.5, depth_rate_tau_s: 4.0, pitch_rate_tau_s: 0.5}  # kind low_pass
      kalman:
        # The process noise is this profile's sea (scale 1): plant.yaml's Zd, Md (std 3000 lbf, 3000 lbf ft
        # through 1/(s + 5)) are, below the pole, white with density 2 std^2 / 5, and reach w' and Q'
        # through the nominal model's inverse mass matrix: 3.25e-6 m^2/s^3 (3.50e-5 ft^2/s^3) on heave,
        # 1.93e-12 rad^2/s^3 on pitch (tests/unit/estimator_config_test.cpp checks the derivation). The
        # autopilot.yaml default heave density, 35x lower, made the filter trust the model over the sea:
        # its depth lagged, the depth gauge pulled it back faster than its own depth rate said, and the
        # L1 predictor's depth error, which the adaptation cannot cancel, tripped PREDICTION_ERROR
        # (docs/soak.md, "The Kalman estimator").
        heave_accel_density_m2ps3: 3.25e-6
        pitch_accel_density_rad2ps3: 1.93e-12
        sensor:
          depth_noise_std_m: *depth_noise_std_m
          pitch_noise_std_deg: *pitch_noise_std_deg
          heave_noise_std_mps: *heave_noise_std_mps
          pitch_rate_noise_std_degps: *pitch_rate_noise_std_degps
    autopilot: {filter_gain_kf: 1.0}   # kf below the paper's 5: planes move 4x less, with either estimator (docs/soak.md)
commands:
  period_s: 600
  sequence:
    - {at_s: 0, depth_m: 29.144}
    - {at_s: 300, depth_m: 20.0}
pass:
  # Each limit is at most twice the worst measured: 20 seeds of one period (`dive-soak campaign`) and the
  # CI hour, docs/soak.md "Limits against 20 seeds"; a limit further out says its physical reason.
  max_settled_error_m: 0.35    # worst 0.218 m (the CI hour): the depth gauge's 0.05 m noise is in it
  max_pitch_deg: 0.56          # worst 0.2844 deg
  final_mode: NOMINAL
  max_fallbacks: 0             # no fault: the watchdog never takes over (0 in every run measured)
  max_backup_fraction: 0.0
  max_lost_samples: 0
