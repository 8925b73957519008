# Service settings: clock mode and rates, timeouts, operating range. All keys optional.
plant:
  mode: realtime              # realtime (monotonic clock, absolute deadlines) | lockstep (advance on command)
  rate_hz: 50.0               # 50 Hz: Table 3 holds over DDS (a 20 ms sample with 1 ms law sub-steps); the step
                              # must be n or 1/n times plant.yaml disturbance.noise_sample_time_s (checked)
  time_multiplier: 1.0        # realtime: simulated s per wall s
  command_timeout_s: 0.5      # no valid command for this long: planes to the safe angles
  safe_bow_deg: 0.0           # within plant.yaml plant.plane_limit_deg (checked)
  safe_stern_deg: 0.0
  lockstep_resend_s: 0.2
  lockstep_ack_period_steps: 256  # lockstep: every this many states, wait until every reliable reader (the recorder,
  lockstep_ack_timeout_s: 0.1     # divectl) has them, at most this long: without it a 0.1 s recorder stall at a
                                  # 148x speed-up outran the 1024-state writer history (qos.yaml state) and lost
                                  # states. Below qos.yaml writer_depth and half the watchdog's status deadline (checked)
  initial_depth_m: 0.0
  status_period_s: 1.0        # PlantStatus (counters, command source) every this many wall s, and at once
                              # on every command-source change
autopilot:
  # The accepted depth range is not set here: it is watchdog.yaml operating_limits.[min,max]_depth_m
  # shrunk by operating_limits.surface_target_margin_m and target_margin_m (today [0, 299] m), so there is one max depth.
  max_depth_rate_mps: 0.25    # reference rate limit for requests carrying 0 and the largest one accepted:
                              # level-pitch heave with the bow at 30 deg holds 0.28 m/s; the paper's 30 ft
                              # step peaks at 0.205 m/s (unchanged); below the watchdog's 2 m/s limit (checked)
  max_reference_age_s: 10.0   # a reference stamped earlier than this is stale and rejected
  min_dt_s: 0.0001            # dt from the state's sim time; outside [min, max] the sample is skipped
  max_dt_s: 0.2
cli:
  settle_band: 0.02           # paper: 2 % of the target
  settle_band_min_m: 0.1      # the band is never narrower than this (a surface target, 0 m, has no 2 %)
  settle_hold_s: 20.0         # inside the band this long (simulated) = settled
  discovery_timeout_s: 5.0
security:                     # DDS Security (docs/security.md); --keystore/DIVE_KEYSTORE and --insecure/DIVE_INSECURE override
  keystore: ""                # keystore root made by tools/dive-keystore init DIR; relative = against the cwd; "" = none given
  insecure: false             # true runs WITHOUT DDS Security (anyone on the network can command the vehicle): never aboard
  expiry_warning_s: 2592000   # 30 days: an identity this close to its certificate's end is a warning in the start-up log,
                              # the healthcheck and divectl status (renew: tools/dive-keystore renew); 0..10 years
wire:                         # what every receiver holds samples from the wire to (docs/wire-validation.md)
  max_clock_skew_s: 1.0       # a stamp this far ahead of the receiver's wall clock is refused: hosts need clocks
                              # synchronised (NTP) well within it; 0.001..60 s
recorder:                     # only with --wait-for-recorder (the soak harness passes it when dive-record runs)
  match_timeout_s: 10.0       # plant, autopilot and watchdog write nothing until the recorder's readers match their
                              # writers, or this long (then they log and write anyway); 0.1..600 s
realtime:                     # only with --realtime / DIVE_REALTIME (docs/realtime.md); refused (exit 2) without CAP_SYS_NICE
  plant:                      # the vehicle's clock: its period jitter is everyone's, so the highest priority
    priority: 80              # SCHED_FIFO 1..99 of the loop thread
    dds_threads_priority: 60  # Cyclone's threads (recv delivers every sample) SCHED_FIFO below the loops; 0: SCHED_OTHER
                              # (state->command p99 under load 4.2 ms with 0, 0.6 ms with 60: docs/realtime.md)
    lock_memory: true         # mlockall, malloc never trims (needs CAP_IPC_LOCK or ulimit memlock)
    prefault_stack_bytes: 262144
  watchdog:                   # arbitrates the planes: above the autopilot it supervises
    priority: 75
    dds_threads_priority: 60
    lock_memory: true
    prefault_stack_bytes: 262144
  autopilot:
    priority: 70
    dds_threads_priority: 60
    lock_memory: true
    prefault_stack_bytes: 262144
