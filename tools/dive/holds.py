"""The hold points of a sequenced lockstep soak (docs/determinism.md): every command and fault of a profile
at an exact plant step, known before the run.

`dive-soak run --sequenced` gives the plant the hold times (--hold-at-s); at each the plant stops after the
state of that step is answered and waits for SIGUSR1. The runner acts there (the actions below), waits
until what it did has settled into the services, and releases. Times are simulated seconds from the
plant's start; the profile's own times count from t0_s, a fixed time by which the watchdog must have
handed the planes to the autopilot (it starts in BACKUP for its recovery time).

Actions, in the order they are done at one hold:
  ("start",)            the first state: wait until the autopilot has answered it and the watchdog holds the planes
  ("t0",)               the profile's time zero (said when the vehicle is not NOMINAL by then)
  ("fault", event)      kill / pause a process (pause for_wall_s: stopped for that wall time, then continued)
  ("heal", event)       restart a killed process, continue a paused one
  ("depth", depth_m)    a depth command, acknowledged by the autopilot
  ("end",)              the run's end
"""
from .profile import expand

ORDER = {"start": 0, "t0": 1, "fault": 2, "heal": 3, "depth": 4, "end": 5}


def step_of(t_s, dt_s):
    return int(round(t_s / dt_s))


def hold_schedule(profile, duration_s, t0_s, dt_s):
    """[(step, [action, ...])] in step order, one entry per step that has an action (several actions at one
    step in ORDER)."""
    actions = [(0.0, ("start",)), (t0_s, ("t0",)), (t0_s + duration_s, ("end",))]
    for c in expand(profile.get("commands", {}), "sequence", duration_s):
        actions.append((t0_s + c["at_s"], ("depth", c["depth_m"])))
    for f in expand(profile.get("faults", {}), "events", duration_s):
        actions.append((t0_s + f["at_s"], ("fault", f)))
        if "for_s" in f:
            actions.append((t0_s + f["at_s"] + f["for_s"], ("heal", f)))
    by_step = {}
    for t, action in actions:
        by_step.setdefault(step_of(t, dt_s), []).append(action)
    return [(step, sorted(acts, key=lambda a: ORDER[a[0]])) for step, acts in sorted(by_step.items())]


def hold_times_arg(schedule, dt_s):
    """The plant's --hold-at-s value for a schedule (the step times, comma-separated, exact to the step)."""
    return ",".join(repr(step * dt_s) for step, _ in schedule)
