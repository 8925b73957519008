# DDS QoS profiles, one per topic (loaded by dive::dds::load_qos_profiles, common/dds/qos_config.hpp).
# A profile is used for the topic and for its readers and writers alike, so requested and offered
# QoS always match. Keys (all optional; unknown keys and values are rejected):
#   reliability: reliable | best_effort      max_blocking_s: [0, 60]
#   history: keep_last | keep_all            depth: [1, 100000] (keep_last only)
#   durability: volatile | transient_local
#   deadline_s: [0, 3600], 0 = infinite      (requested by readers, offered by writers)
#   liveliness: automatic | manual_by_participant | manual_by_topic    lease_s: [0, 3600], 0 = infinite
#   ownership: shared | exclusive            strength: [0, 2147483647] (writers only)
#   base: <profile>                          start from another profile, then override keys
#
# Deadlines must exceed the slowest control period with margin: at the default 10 Hz the period is
# 0.1 s, so a 0.1 s deadline would fire on ordinary jitter; 0.25 s is 2.5 periods at 10 Hz.
#
# Exclusive ownership on the command topic: what Cyclone DDS 0.10 actually does, read from its
# reader history cache (src/core/ddsc/src/dds_rhc_default.c) and pinned by tests/dds/ownership_test.cpp:
# - a reader keeps, per instance (vehicle), the current owner writer; a sample from another
#   writer is dropped (counted as SAMPLE_LOST) unless that writer is stronger;
# - the owner is released, and the next sample from ANY matched writer (even a weaker one) is
#   accepted and makes that writer the owner, when
#     * the owner loses liveliness (its lease expires: it is treated as unregistered),
#     * the owner unregisters the instance or is deleted (process exit included),
#     * the reader's deadline for the instance expires -- BUT every arriving sample renews that
#       deadline, including the dropped samples of weaker writers, so a backup that keeps writing
#       faster than deadline_s never gets in this way (and the reader reports no deadline miss);
# - a stronger writer takes ownership back with its next sample, immediately.
# Hence failover rests on liveliness: "command" (the L1 autopilot, strength 20) is
# manual_by_topic with a 0.5 s lease, so within 0.5 s of its control loop stalling or its process
# dying the watchdog's always-writing "command_backup" (strength 10) owns the plant. For the same
# reason the watchdog cannot see a stalled autopilot as a deadline miss on the command topic while
# its own backup writes there: it watches liveliness_changed on that topic and the deadline of
# autopilot_status, which only the autopilot writes. A live but diverging autopilot keeps
# ownership: for that the watchdog writes with "command_override" (strength 30), and unregisters
# that instance (Writer::unregister_instance) to hand control back after an operator resume.
#
# Priority is bound to identity, not to the strength a writer offers: the watchdog writes in the
# partition "watchdog", which only its grant may write (tools/dive-keystore; Cyclone checks a writer's
# partitions against its grant locally and at every remote reader). The plant reads that partition and the
# default one (the autopilot's) with a reader each, and applies the watchdog's override over anything, the
# autopilot over the standby backup while its commands keep coming, and the standby backup otherwise. On
# each reader it obeys only the strengths of its profiles (default partition: "command", 20; watchdog:
# "command_backup" 10 and "command_override" 30): any other writer, e.g. the autopilot's identity claiming
# 30 or a script at 1000, is refused and counted (PlantStatus commands_foreign, foreign_command_writers).
#
# Transient-local data lives in the writer (Cyclone has no durability service for this): a late
# joiner gets the last reference or event only while the process that wrote it is running.

profiles:
  state:                       # plant -> autopilot, watchdog, CLI, recorder
    reliability: reliable
    max_blocking_s: 0.1
    history: keep_last
    depth: 16                  # readers: lockstep bursts; controllers take the latest anyway
    writer_depth: 4096         # the plant keeps 82 s (50 Hz) of unacknowledged state for a lagging
                               # recorder: a loaded machine delays samples instead of losing them. In
                               # lockstep, with the plant's back-pressure (services.yaml plant.lockstep_ack_*),
                               # a reader may lag 1.6 s of wall time: a recorder recovering from a 0.1 s
                               # stop lagged more than 0.4 s (1024 states) and lost 649-3652 states a day.
                               # 8192 left a reader that fell further behind stuck for good, never given the
                               # gap (integration_divectl_lost_state_is_an_error, 3 of 4 runs)
    durability: volatile
    deadline_s: 0.25
    liveliness: automatic
    lease_s: 1.0
    ownership: shared

  divectl_state:               # divectl depth --wait's reader of the states: Ts and the peaks need every one
    base: state
    depth: 65536               # a reliable keep-last reader overwrites its oldest sample when its taker lags:
                               # 22 min at 50 Hz, ~20 s of a lockstep plant at ~3000 steps/s. A whole divectl
                               # process stalled for longer than the plant's writer_depth (1024 steps) loses
                               # states at the writer instead; either loss is divectl's exit 4, never a bound

  command:                     # L1 autopilot -> plant (hydroplane commands)
    reliability: reliable
    max_blocking_s: 0.1
    history: keep_last
    depth: 4
    writer_depth: 4096         # unacknowledged commands kept for a lagging observer (recorder, divectl watch
                               # --fleet): measured at 50 vehicles on a loaded machine, depth 4 lost 24
                               # commands per vehicle to divectl in 24 s, 1024 none; as deep as state
    durability: volatile       # a stale command must never reach a restarted plant
    deadline_s: 0.25
    # manual_by_topic rather than automatic: an automatic writer is kept alive by Cyclone's own
    # threads, so a control loop that hangs in a live process never loses liveliness, and (see
    # above) no deadline fires while the backup writes either: the plant would follow a frozen
    # command forever. With manual_by_topic each write asserts liveliness, so the writer is alive
    # only while the loop runs. Measured across two processes on this config: after the last
    # write of a hung loop, or a SIGKILL, the backup owned the plant 0.50-0.54 s later; with
    # automatic liveliness a SIGKILL failed over as fast, a hung loop never.
    liveliness: manual_by_topic
    lease_s: 0.5
    ownership: exclusive
    strength: 20

  command_backup:              # watchdog's backup controller: takes over when "command" goes quiet
    base: command
    strength: 10
    partitions: [watchdog]     # only the watchdog's grant may write it (tools/dive-keystore): the plant
                               # applies standby, override and safe planes from this partition alone

  command_override:            # watchdog forcing BACKUP/SAFE over a live but diverging autopilot
    base: command
    strength: 30
    partitions: [watchdog]

  command_observer:            # readers of every command (recorder, divectl): the autopilot's and the watchdog's
    base: command
    partitions: ["", watchdog]

  reference:                   # CLI -> autopilot (depth requests)
    reliability: reliable
    max_blocking_s: 0.1
    history: keep_last
    depth: 1                   # only the latest request matters, also for a late joiner
    durability: transient_local
    deadline_s: 0              # sporadic
    liveliness: automatic
    lease_s: 0
    ownership: shared

  autopilot_status:            # autopilot -> watchdog, CLI, recorder (one per control step)
    reliability: reliable
    max_blocking_s: 0.1
    history: keep_last
    depth: 32                  # one per step; a recorder must lose none (soak target: 0 lost)
    writer_depth: 4096         # unacknowledged status kept for a lagging recorder (see state)
    durability: volatile
    deadline_s: 0.25           # only the autopilot writes it: a miss means the autopilot stalled
    liveliness: automatic
    lease_s: 0.5    # the watchdog reads the autopilot's liveliness here (only it writes this topic)
    ownership: shared

  divectl_status:              # divectl depth's reader of the autopilot status until the acknowledgement
    base: autopilot_status
    depth: 65536               # the acknowledging status is the manoeuvre's first step: a lost one is exit 4

  supervisor_event:            # watchdog -> everyone (mode changes with reason codes)
    reliability: reliable
    max_blocking_s: 0.1
    history: keep_last
    depth: 8                   # a late joiner replays the last few changes and ends on the current mode
    durability: transient_local
    deadline_s: 0
    liveliness: automatic
    lease_s: 0
    ownership: shared

  operator_request:            # CLI -> watchdog (`divectl resume`)
    reliability: reliable
    max_blocking_s: 0.1
    history: keep_all          # never drop a request
    durability: volatile       # a watchdog started later must not act on an old resume
    deadline_s: 0
    liveliness: automatic
    lease_s: 0
    ownership: shared

  plant_status:                # plant -> CLI, recorder, benches (counters, command source and its changes)
    reliability: reliable
    max_blocking_s: 0.1
    history: keep_last
    depth: 8                   # periodic (plant.status_period_s) plus one per source change: a recorder
                               # keeps every one, a late joiner (divectl status) gets the latest few
    durability: transient_local  # `divectl status` joins late and must see the current counters at once
    deadline_s: 0              # not a control input: nobody fails over on it
    liveliness: automatic
    lease_s: 0
    ownership: shared
