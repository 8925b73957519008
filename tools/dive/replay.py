"""`dive-soak replay RUN`: the same profile, seed, mode and config flown again, and its vehicle trajectory
compared with the recorded one sample by sample. The comparison is of the recorder's text (dive-record's
CSV, 17 significant digits: equal text is equal bits), by plant step, over the steps both recordings span: a lockstep plant re-sends
a state it still waits on, so the first row of each step is the state; a step inside that span that one run
has and the other not is a difference too."""
import csv

# What the vehicle did at each step: time, the four states and the planes applied.
TRAJECTORY = ("sim_time_s", "depth_m", "pitch_rad", "heave_velocity_mps", "pitch_rate_radps", "bow_applied_rad",
              "stern_applied_rad")
# What `dive-soak run` keeps of its command line in the run folder (run.json) for a replay.
RUN_ARGS = ("profile", "mode", "duration_s", "time_multiplier", "config", "bin_dir", "keystore", "usage_period_s",
            "disturbance_scale", "seed", "sequenced", "t0_s", "hold_timeout_s")


def trajectory_by_step(path):
    """{step: (sim_time_s, depth_m, ...)} from a vehicle_state.csv, the first row of each step."""
    by_step = {}
    with open(path) as f:
        for row in csv.DictReader(f):
            by_step.setdefault(int(row["step"]), tuple(row[c] for c in TRAJECTORY))
    return by_step


def first_difference(recorded, replayed):
    """None when both trajectories hold the same steps with the same values over the steps both recorded
    (the recorder joins after discovery, and a run ends when its schedule does: their first and last
    steps are not the vehicle's); else the first step that differs: {step, field, recorded, replayed}
    (field "present" when one run lacks a step inside that range)."""
    first, last = compared_range(recorded, replayed)
    for step in sorted(s for s in set(recorded) | set(replayed) if first <= s <= last):
        a, b = recorded.get(step), replayed.get(step)
        if a is None or b is None:
            return {"step": step, "field": "present", "recorded": a is not None, "replayed": b is not None}
        for field, x, y in zip(TRAJECTORY, a, b):
            if x != y:
                return {"step": step, "field": field, "recorded": x, "replayed": y, "sim_time_s": a[0]}
    return None


def compared_range(recorded, replayed):
    """The steps both recordings span: (first, last); empty (1, 0) when one holds none."""
    if not recorded or not replayed:
        return 1, 0
    return max(min(recorded), min(replayed)), min(max(recorded), max(replayed))
