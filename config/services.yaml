# Service settings: clock mode and rates, timeouts, operating range. All keys optional.
plant:
  mode: realtime              # realtime (monotonic clock, absolute deadlines) | lockstep (advance on command)
  rate_hz: 50.0               # 50 Hz: Table 3 holds over DDS (a 20 ms sample with 1 ms law sub-steps)
  time_multiplier: 1.0        # realtime: simulated s per wall s
  command_timeout_s: 0.5      # no valid command for this long: planes to the safe angles
  safe_bow_deg: 0.0
  safe_stern_deg: 0.0
  lockstep_resend_s: 0.2
  initial_depth_m: 0.0
autopilot:
  min_depth_m: 0.0            # references outside [min, max] are rejected
  max_depth_m: 300.0
  max_reference_age_s: 10.0   # a reference stamped earlier than this is stale and rejected
  min_dt_s: 0.0001            # dt from the state's sim time; outside [min, max] the sample is skipped
  max_dt_s: 0.2
cli:
  settle_band: 0.02           # paper: 2 % of the target
  settle_hold_s: 20.0         # inside the band this long (simulated) = settled
  discovery_timeout_s: 5.0
