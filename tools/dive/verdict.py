"""A soak run judged against its profile's `pass` thresholds: the list of failures (empty = PASS).
Pure: the summary dict from recording.analyse (plus faults) in, strings out."""
from .recording import NON_CONVERGENCE_REASONS

# (pass key, summary figure, holds when) for the plain threshold checks.
THRESHOLDS = [
    ("max_settled_error_m", lambda s: s["max_settled_error_m"], lambda a, b: a <= b),
    ("max_beyond_target_m", lambda s: s["max_beyond_target_m"], lambda a, b: a <= b),
    ("max_pitch_deg", lambda s: s["max_pitch_deg"], lambda a, b: a <= b),
    ("max_backup_fraction", lambda s: s["backup_fraction"], lambda a, b: a <= b),
    ("max_fallbacks", lambda s: len(s["fallback_entries"]), lambda a, b: a <= b),
    ("max_lost_samples", lambda s: s["lost_samples_reliable_topics"], lambda a, b: a <= b),
    ("min_depth_m", lambda s: s["min_depth_m"], lambda a, b: a >= b),
    ("max_plane_rate_rms_degps", lambda s: max(s["plane_rate_rms_degps"].values(), default=0.0), lambda a, b: a <= b),
    ("max_depth_m", lambda s: s["max_depth_m"], lambda a, b: a <= b),
    ("final_mode", lambda s: s["final_mode"], lambda a, b: a == b),
]
# pass key -> PlantStatus counter it bounds.
PLANT_COUNTER_LIMITS = (("max_plant_overruns", "overruns"), ("max_state_write_errors", "state_write_errors"))
# An injected fault counts as caught by a fallback entered up to this long before it (the entry and the
# injection are read on the same recorded clock, a step apart at most).
DETECTION_SLACK_S = 0.1


def accounting_failures(s):
    """One failure per writer of a reliable topic that wrote samples the recording lacks (commands included):
    no profile can allow them. Best-effort topics are in the summary, not judged. A summary without the
    accounting (no recording) fails too: nothing was accounted for."""
    accounting = s.get("sample_accounting")
    if accounting is None:
        return ["no sample accounting (recording/record_summary.json)"]
    fails = []
    for topic, a in accounting.items():
        if not a["reliable"] or a.get("unexplained", a["missing"]) <= 0:
            continue
        if a.get("exclusive"):
            fails.append(f"{topic}: {a['missing']} missing, more than the {a['dropped_by_ownership']} its exclusive "
                         f"ownership dropped ({a['written']} written by the writers recorded, {a['recorded']} recorded)")
            continue
        for w in a["writers"]:
            if w["missing"] > 0:
                fails.append(f"{topic}: writer {w['writer']} ({w['vehicle_id']}) wrote {w['written']}, "
                             f"{w['recorded']} recorded, {w['missing']} missing")
    return fails


def verdict(profile, s):
    p, fails = profile.get("pass", {}), []
    if not s["finite"]:
        fails.append("non-finite state")
    fails += accounting_failures(s)
    # The plant's counters come from its PlantStatus topic: a run without one cannot be judged on them.
    plant = s.get("plant_counters")
    if plant is None:
        fails.append("no plant status recorded (recording/plant_status.csv)")
    else:
        for key, counter in PLANT_COUNTER_LIMITS:
            if key in p and plant[counter] > p[key]:
                fails.append(f"{key}: {plant[counter]} vs {p[key]}")
    for key, figure, ok in THRESHOLDS:
        if key in p and not ok(figure(s), p[key]):
            fails.append(f"{key}: {figure(s)} vs {p[key]}")
    for f in s.get("faults", []):  # every autopilot fault must be caught, in simulated time
        if "max_detection_s" in p and f["target"] == "dive-autopilot":
            t = f["sim_time_s"]
            if not any(t - DETECTION_SLACK_S <= e["sim_time_s"] <= t + p["max_detection_s"] for e in s["fallback_entries"]):
                fails.append(f"{f['action']} of the autopilot at {t} s: no fallback within {p['max_detection_s']} s")
    if p.get("expect_fallback"):
        reasons = {e["reason"] for e in s["fallback_entries"]}
        if not reasons & NON_CONVERGENCE_REASONS:
            fails.append("expected the watchdog to take over for non-convergence; it did not")
    return fails
