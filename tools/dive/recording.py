"""A soak run's figures from dive-record's recording (CSV per topic + record_summary.json) and from
/proc: the mode timeline, time in mode, fallback entries, settled error, plane activity, the plant's
own counters (PlantStatus), RSS growth. The plant's counters are structured data (plant_status.csv),
never log lines."""
import bisect
import csv
import json
import math
import os

from .names import MODES, REASONS

STATE_COLUMNS = ("recv_ns", "stamp_ns", "step", "sim_time_s", "depth_m", "pitch_rad", "heave_velocity_mps", "pitch_rate_radps",
                 "bow_applied_rad", "stern_applied_rad")
STATUS_COLUMNS = ("step", "reference_depth_m", "omega1", "omega2", "mu1", "mu2", "sigma1", "sigma2")
PLANT_COUNTERS = ("overruns", "commands_applied", "commands_rejected", "command_timeouts", "state_write_timeouts",
                  "state_write_errors", "states_published", "sensor_dropped", "command_source_changes")
# A fallback entry means the autopilot failed: these reasons say it did not converge.
NON_CONVERGENCE_REASONS = {"TRACKING_ERROR", "PREDICTION_ERROR", "SATURATION", "ESTIMATE_PINNED"}
DEADLINE_REASONS = {"COMMAND_DEADLINE", "LIVELINESS_LOST"}
# A command closer than this to where the vehicle is moves it nowhere (the sea heaves a 1x-sea vehicle by
# a few centimetres): it has no direction to overshoot in.
AT_TARGET_M = 0.05


def read_csv(path, columns=None):
    """Rows as dicts; with columns, only those (a 24-hour recording has 4.3 million rows per topic)."""
    with open(path) as f:
        rows = csv.DictReader(f)
        if columns is None:
            return list(rows)
        return [{c: r[c] for c in columns} for r in rows]


def proc_usage(pid):
    """CPU seconds (user+system) and RSS in MiB of a process, from /proc."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
        cpu = (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
        with open(f"/proc/{pid}/status") as f:
            rss = next(int(line.split()[1]) for line in f if line.startswith("VmRSS:")) / 1024.0
        return {"cpu_s": round(cpu, 3), "rss_mib": round(rss, 2)}
    except (OSError, StopIteration):
        return None


def last_counters(rows):
    """The plant's counters summed over plant processes, each from its last PlantStatus row (a restarted
    plant is a new writer whose counters start at 0); None without rows."""
    last = {}
    for r in rows:
        last[r["writer"]] = r
    if not last:
        return None
    return {k: sum(int(r[k]) for r in last.values()) for k in PLANT_COUNTERS}


STATE_TOPIC = "dive/vehicle_state"


def plant_states_written(rows):
    """{vehicle_id: states the plant says it published}: per plant process (a writer of PlantStatus), the
    states_published of its last status, summed per vehicle. The plant publishes a last status after its
    last state as it stops (and the soak stops the recorder after it), so that count closes the account."""
    last = {}
    for r in rows:
        last[(r["writer"], r["vehicle_id"])] = r
    out = {}
    for (_, vehicle), r in last.items():
        out[vehicle] = out.get(vehicle, 0) + int(r["states_published"])
    return out


def sample_accounting(record, states_written=None):
    """Every recorded sample against what its writer says it wrote, per topic and writer.

    Each writer numbers the samples it writes 1, 2, ... per vehicle (idl/dive.idl), so a writer had written
    `last_seq` samples by its last one recorded: missing are the samples before the first recorded
    (first_seq - 1) and the gaps after it, as dive-record counted them (record_summary.json). The account
    closes at each writer's last recorded sample: the soak stops every writer while the recorder still runs,
    and a stopped writer delivers what it wrote before it goes (Cyclone lingers on unacknowledged samples),
    so in a clean run the last sample recorded is the last written. The plant's own count closes the state
    topic independently of the sequence numbers: states_written ({vehicle: count}, plant_states_written),
    and a state missing after the last one recorded counts as missing too.
    Returns {topic: {"reliable", "recorded", "written", "missing", "writers": [...]}}."""
    out = {}
    for t in record:
        writers, by_vehicle = [], {}
        for w in t.get("writers", []):
            recorded = w["received"] - w.get("repeated", 0)
            written = w["last_seq"]
            writers.append({"writer": w["writer"], "vehicle_id": w["vehicle_id"], "recorded": recorded,
                            "written": written, "missing": written - recorded,
                            "missing_before_first": w["missing_before_first"], "missing_in_gaps": w["missing_in_gaps"]})
            v = by_vehicle.setdefault(w["vehicle_id"], {"recorded": 0, "written": 0})
            v["recorded"] += recorded
            v["written"] += written
        if t["topic"] == STATE_TOPIC and states_written is not None:
            # The plant's count wins where it says more was written than the sequence numbers show (a tail).
            for vehicle in set(by_vehicle) | set(states_written):
                v = by_vehicle.setdefault(vehicle, {"recorded": 0, "written": 0})
                tail = states_written.get(vehicle, 0) - v["written"]
                if tail > 0:
                    writers.append({"writer": "plant_status", "vehicle_id": vehicle, "recorded": 0, "written": tail,
                                    "missing": tail, "missing_before_first": 0, "missing_in_gaps": 0,
                                    "missing_after_last": tail})
                    v["written"] += tail
        recorded = sum(w["recorded"] for w in writers)
        written = sum(w["written"] for w in writers)
        a = {"reliable": t.get("reliable", True), "recorded": recorded, "written": written,
             "missing": written - recorded, "writers": writers, "unexplained": written - recorded}
        if t.get("exclusive"):
            # Exclusive ownership: the recorder's reader keeps only the owning writer's samples, as the plant's
            # does; DDS counts the ones it dropped (SAMPLE_LOST), among them every sample of a writer never
            # owning (the watchdog's standby while the autopilot flies), which no sequence number can show.
            # What those drops cover is explained; a missing sample beyond them is not.
            a["exclusive"], a["dropped_by_ownership"] = True, t.get("sample_lost_status", 0)
            a["unexplained"] = max(0, a["missing"] - a["dropped_by_ownership"])
        out[t["topic"]] = a
    return out


def unaccounted(accounting):
    """Samples missing, unexplained, on reliable topics: {topic: count}, only the topics that miss some."""
    return {topic: a["unexplained"] for topic, a in accounting.items() if a["reliable"] and a["unexplained"] > 0}


def plant_counters(rec):
    """The plant's own counters from the recorded PlantStatus (dive/plant_status, published every
    plant.status_period_s and once more as the plant stops; the recorder is stopped after it). None if
    the recording has no plant status."""
    path = os.path.join(rec, "plant_status.csv")
    if not os.path.exists(path):
        return None
    return last_counters(read_csv(path, ("writer",) + PLANT_COUNTERS))


def fault_times_from_recording(faults, stamp_ns, sim_s, t0):
    """Each fault's simulated time as the vehicle's time at the wall instant it was injected: the first
    state the plant wrote after it (the states' stamp_ns, this host's wall clock as the injection's), the
    same clock the fallback entries are read on (mode_timeline). The progress sample that triggered the
    injection is divectl's 20 Hz watch: in lockstep at ~65x it lags the vehicle by up to ~3 s of
    simulated time, which made a 0.1 s detection read 1.3 s. Nor is the recorder's receive time a clock
    for this: it drains every 5 ms, and at 54x the 50 states of one drain shared one recv_ns, which put a
    kill a whole second of vehicle time before it happened (a 0.08 s detection read 1.08 s)."""
    def sim_at(ns):
        return round(sim_s[min(bisect.bisect_left(stamp_ns, ns), len(stamp_ns) - 1)] - t0, 2)

    out = []
    for f in faults:
        f = dict(f)
        wall_ns, healed_wall_ns = f.pop("wall_ns", None), f.pop("healed_wall_ns", None)
        if wall_ns is not None and stamp_ns:
            f["watch_sim_time_s"] = f["sim_time_s"]
            f["sim_time_s"] = sim_at(wall_ns)
        if healed_wall_ns is not None and stamp_ns:  # the restart or SIGCONT, on the same clock
            f["healed_sim_time_s"] = sim_at(healed_wall_ns)
        out.append(f)
    return out


def mode_timeline(events, stamp_ns, sim_s):
    """Supervisor events (recorded rows) as (sim time, mode, reason, detail), each event placed at the
    vehicle's time when the watchdog wrote it (the first state the plant wrote after the event's stamp_ns;
    both are this host's wall clock: see fault_times_from_recording); names from the IDL."""
    def sim_at(ns):
        return sim_s[min(bisect.bisect_left(stamp_ns, ns), len(sim_s) - 1)]
    return [(sim_at(int(e["stamp_ns"])), MODES[int(e["mode"])], REASONS[int(e["reason"])], e["detail"]) for e in events]


def time_in_mode(timeline, t0, end):
    """(seconds per mode over [t0, end], fallback entries NOMINAL -> BACKUP with a reason, final mode)."""
    mode_time, entries = {m: 0.0 for m in MODES}, []
    cur, cur_t = "NOMINAL", t0
    for t, m, reason, detail in timeline:
        if t < t0:
            cur = m
            continue
        mode_time[cur] += t - cur_t
        if m == "BACKUP" and cur == "NOMINAL" and reason != "NONE":
            entries.append({"sim_time_s": round(t - t0, 2), "reason": reason, "detail": detail})
        cur, cur_t = m, t
    mode_time[cur] += end - cur_t
    return mode_time, entries, cur


def worst_settled_error(sim_s, depth_m, schedule, settle_after_s):
    """Largest |depth - target| at least settle_after_s after each command (schedule: (time, target))."""
    targets = [t for t, _ in schedule]
    worst = 0.0
    for t, d in zip(sim_s, depth_m):
        i = bisect.bisect_right(targets, t) - 1
        if i >= 0 and t - targets[i] >= settle_after_s:
            worst = max(worst, abs(d - schedule[i][1]))
    return worst


def acknowledged_schedule(schedule, ack_steps, steps, sim_s):
    """The schedule from the steps the autopilot acknowledged each command at (divectl depth reports it;
    None where it did not), as (sim time, target); entries without an acknowledgement stay None.
    steps/sim_s: the states' (sorted)."""
    out = []
    for i, (_, target) in enumerate(schedule):
        step = ack_steps[i] if ack_steps and i < len(ack_steps) else None
        k = bisect.bisect_left(steps, step) if step is not None else len(steps)
        out.append((sim_s[k], target) if k < len(steps) else None)
    return out


def delivered_schedule(schedule, references, stamps_ns, sim_s):
    """The schedule as the vehicle received it: each command from the first state the plant stamped after
    the operator's reference for it was written (same target, within the command's slot, before the next
    command is due). The runner issues a command at its first watch sample after the scheduled time, and
    divectl needs wall time to join the secured domain: at a 100x speed-up each wall second of that is 100
    simulated seconds the vehicle did not have the command, so a settle window counted from the schedule
    judged a dive the vehicle had not yet been told to make. A command with no recorded reference in its
    slot keeps its scheduled time (nothing is forgiven for what the recording cannot show).
    references: depth_reference rows; stamps_ns/sim_s: the states' (sorted by stamp)."""
    operator = sorted((int(r["stamp_ns"]), float(r["target_depth_m"])) for r in references
                      if str(r.get("mission_resend", "0")).strip().lower() not in ("1", "true"))
    arrivals = []
    for stamp, target in operator:
        k = bisect.bisect_left(stamps_ns, stamp)
        if k < len(sim_s):
            arrivals.append((sim_s[k], target))
    out, j = [], 0
    for i, (t, target) in enumerate(schedule):
        next_t = schedule[i + 1][0] if i + 1 < len(schedule) else math.inf
        while j < len(arrivals) and arrivals[j][0] < t:
            j += 1
        start = t
        for arrived, sent in arrivals[j:]:
            if arrived >= next_t:
                break
            if abs(sent - target) < 1e-9:
                start = arrived
                break
        out.append((start, target))
    return out


def worst_beyond_target(sim_s, depth_m, schedule):
    """Largest excursion past the target of each command, in the direction the command moved the vehicle,
    from the command on (schedule: (time, target)): the overshoot, restarts and hand-backs included,
    whenever it happens. A command the vehicle is already at moves it nowhere: its settled error bounds it."""
    targets = [t for t, _ in schedule]
    direction, worst = {}, 0.0  # command index -> +1 down, -1 up, 0 already there (from its first sample)
    for t, d in zip(sim_s, depth_m):
        i = bisect.bisect_right(targets, t) - 1
        if i < 0:
            continue
        target = schedule[i][1]
        if i not in direction:
            gap = target - d
            direction[i] = math.copysign(1.0, gap) if abs(gap) > AT_TARGET_M else 0.0
        if direction[i]:
            worst = max(worst, direction[i] * (d - target))
    return worst


def mission_resends(references, recv_ns, sim_s):
    """(sim time, target) of each mission re-send in a depth_reference recording: the samples the watchdog
    itself marks as a re-send (DepthReference.mission_resend). recv_ns/sim_s are the states' (sorted), to
    put the re-send on the simulated clock."""
    out = []
    for r in sorted(references, key=lambda r: int(r["recv_ns"])):
        if str(r.get("mission_resend", "0")).strip().lower() in ("1", "true"):
            k = bisect.bisect_left(recv_ns, int(r["recv_ns"]))
            if k < len(sim_s):
                out.append((sim_s[k], float(r["target_depth_m"])))
    return out


def rms_rate_degps(sim_s, angle_rad):
    """RMS of the angle's rate between samples (deg/s); samples whose time does not advance are skipped."""
    sq, n = 0.0, 0
    for a, b, ta, tb in zip(angle_rad, angle_rad[1:], sim_s, sim_s[1:]):
        if tb > ta:
            sq += (math.degrees(b - a) / (tb - ta)) ** 2
            n += 1
    return round(math.sqrt(sq / n), 3) if n else 0.0


def analyse(run_dir, profile, t0, end, schedule, ack_steps=None):
    """The run's figures (summary dict) and the rows the plots need (states, status, timeline)."""
    rec = os.path.join(run_dir, "recording")
    states = [r for r in read_csv(os.path.join(rec, "vehicle_state.csv"), STATE_COLUMNS) if t0 <= float(r["sim_time_s"]) <= end]
    status = read_csv(os.path.join(rec, "autopilot_status.csv"), STATUS_COLUMNS)
    events = read_csv(os.path.join(rec, "supervisor_event.csv"))
    with open(os.path.join(rec, "record_summary.json")) as f:
        record = json.load(f)
    recv = [int(r["recv_ns"]) for r in states]
    stamps = [int(r["stamp_ns"]) for r in states]
    sim = [float(r["sim_time_s"]) for r in states]
    timeline = mode_timeline(events, stamps, sim)
    mode_time, entries, final_mode = time_in_mode(timeline, t0, end)
    settle = profile.get("pass", {}).get("settle_after_s", 200.0)
    depth = [float(r["depth_m"]) for r in states]
    # Settled error and overshoot count from the operator's commands alone: a re-send to a restarted
    # autopilot is the same mission, so whatever the restart does to the dive is judged, not forgiven.
    refs_path = os.path.join(rec, "depth_reference.csv")
    references = read_csv(refs_path) if os.path.exists(refs_path) else []
    resends = mission_resends(references, recv, sim)
    # Settle windows from when the vehicle had each command, not from the schedule: the step the autopilot
    # acknowledged it at, else the recorded reference (delivered_schedule), else the schedule.
    steps = [int(r["step"]) for r in states]
    in_order = all(a <= b for a, b in zip(steps, steps[1:]))  # a restarted plant numbers its steps again
    acknowledged = acknowledged_schedule(schedule, ack_steps if in_order else None, steps, sim)
    delivered = [ack or rec for ack, rec in zip(acknowledged, delivered_schedule(schedule, references, stamps, sim))]
    pitch = [abs(math.degrees(float(r["pitch_rad"]))) for r in states]
    plant = plant_counters(rec)
    plant_path = os.path.join(rec, "plant_status.csv")
    written = plant_states_written(read_csv(plant_path, ("writer", "vehicle_id", "states_published"))) \
        if os.path.exists(plant_path) else None
    accounting = sample_accounting(record, written)
    # Plane activity: RMS rate of each applied plane (actuator wear; chatter shows here, not in depth).
    plane_rms = {key.split("_")[0]: rms_rate_degps(sim, [float(r[key]) for r in states])
                 for key in ("bow_applied_rad", "stern_applied_rad")}
    return {
        "samples": len(states), "simulated_s": round(end - t0, 1),
        "max_settled_error_m": round(worst_settled_error(sim, depth, delivered, settle), 4),
        "max_beyond_target_m": round(worst_beyond_target(sim, depth, delivered), 4),
        "max_command_delivery_s": round(max((d - t for (t, _), (d, _) in zip(schedule, delivered)), default=0.0), 2),
        "commands_acknowledged": sum(a is not None for a in acknowledged),
        "mission_resends": len(resends),
        "max_pitch_deg": round(max(pitch), 4),
        "plane_rate_rms_degps": plane_rms,
        "min_depth_m": round(min(depth), 3), "max_depth_m": round(max(depth), 3),
        "finite": all(math.isfinite(v) for v in depth + pitch),
        "time_in_mode_s": {m: round(v, 1) for m, v in mode_time.items()},
        "backup_fraction": round((mode_time["BACKUP"] + mode_time["SAFE"]) / max(end - t0, 1e-9), 4),
        "fallback_entries": entries, "final_mode": final_mode,
        "missed_deadlines": sum(1 for e in entries if e["reason"] in DEADLINE_REASONS),
        "plant_overruns": plant["overruns"] if plant else "?",
        "plant_counters": plant,
        # Every reliable topic, commands included: recorded against written, per writer (sample_accounting).
        "lost_samples_reliable_topics": sum(unaccounted(accounting).values()),
        "sample_accounting": accounting,
        "recording": record,
    }, states, status, timeline


def rss_growth(samples, clock="wall_s", warmup_fraction=0.25):
    """Least-squares slope of each service's RSS in MiB per hour of `clock` (wall_s or sim_s), after
    the first warmup_fraction of the run (allocator pools and Cyclone's caches fill at start-up)."""
    if len(samples) < 4:
        return {}
    t_end = samples[-1][clock]
    out = {}
    for name in (k for k in samples[0] if k not in ("wall_s", "sim_s")):
        pts = [(s[clock], s[name]["rss_mib"]) for s in samples if s.get(name) and s[clock] >= warmup_fraction * t_end]
        if len(pts) < 3:
            continue
        mt, mr = sum(t for t, _ in pts) / len(pts), sum(r for _, r in pts) / len(pts)
        var = sum((t - mt) ** 2 for t, _ in pts)
        if var > 0:
            out[name] = round(3600.0 * sum((t - mt) * (r - mr) for t, r in pts) / var, 3)
    return out
