"""A soak verdict: every threshold of the profile's `pass` section, the detection of injected faults."""
from dive.verdict import verdict

COUNTERS = {"overruns": 0, "state_write_errors": 0}


def summary(**over):
    s = {"finite": True, "plant_counters": dict(COUNTERS), "max_settled_error_m": 0.2, "max_pitch_deg": 3.0,
         "backup_fraction": 0.0, "lost_samples_reliable_topics": 0, "min_depth_m": 0.0, "max_depth_m": 40.0,
         "plane_rate_rms_degps": {"bow": 0.5, "stern": 0.2}, "final_mode": "NOMINAL", "fallback_entries": [],
         "faults": [], "sample_accounting": {}}
    s.update(over)
    return s


def test_no_thresholds_passes():
    assert verdict({}, summary()) == []


def test_a_run_without_plant_status_cannot_pass():
    assert verdict({}, summary(plant_counters=None)) == ["no plant status recorded (recording/plant_status.csv)"]


def test_non_finite_state_fails():
    assert verdict({}, summary(finite=False)) == ["non-finite state"]


def test_each_threshold_at_and_beyond_its_bound():
    limits = {"max_settled_error_m": 0.2, "max_pitch_deg": 3.0, "max_lost_samples": 0, "min_depth_m": 0.0,
              "max_depth_m": 40.0, "max_plane_rate_rms_degps": 0.5, "final_mode": "NOMINAL",
              "max_backup_fraction": 0.0, "max_fallbacks": 0, "max_plant_overruns": 0, "max_state_write_errors": 0}
    assert verdict({"pass": limits}, summary()) == []  # at the bound passes
    worse = summary(max_settled_error_m=0.21, max_pitch_deg=3.5, lost_samples_reliable_topics=1, min_depth_m=-0.5,
                    max_depth_m=41.0, plane_rate_rms_degps={"bow": 0.4, "stern": 0.6}, final_mode="BACKUP",
                    backup_fraction=0.01, plant_counters={"overruns": 3, "state_write_errors": 1},
                    fallback_entries=[{"sim_time_s": 50.0, "reason": "TRACKING_ERROR"}])
    fails = verdict({"pass": limits}, worse)
    assert sorted(f.split(":")[0] for f in fails) == sorted(limits)
    assert "max_plant_overruns: 3 vs 0" in fails
    assert "max_plane_rate_rms_degps: 0.6 vs 0.5" in fails


def test_an_autopilot_fault_needs_a_fallback_within_the_detection_time():
    fault = {"target": "dive-autopilot", "action": "kill", "sim_time_s": 100.0}
    p = {"pass": {"max_detection_s": 1.0}}
    caught = summary(faults=[fault], fallback_entries=[{"sim_time_s": 100.8, "reason": "COMMAND_DEADLINE"}])
    late = summary(faults=[fault], fallback_entries=[{"sim_time_s": 101.2, "reason": "COMMAND_DEADLINE"}])
    assert verdict(p, caught) == []
    assert verdict(p, late) == ["kill of the autopilot at 100.0 s: no fallback within 1.0 s"]
    # A watchdog fault is not the autopilot's: nothing to detect.
    assert verdict(p, summary(faults=[dict(fault, target="dive-watchdog")])) == []


def test_expect_fallback_wants_a_non_convergence_reason():
    p = {"pass": {"expect_fallback": True}}
    deadline = summary(fallback_entries=[{"sim_time_s": 5.0, "reason": "COMMAND_DEADLINE"}])
    tracking = summary(fallback_entries=[{"sim_time_s": 5.0, "reason": "TRACKING_ERROR"}])
    assert verdict(p, deadline) == ["expected the watchdog to take over for non-convergence; it did not"]
    assert verdict(p, tracking) == []


def test_a_missing_sample_on_a_reliable_topic_fails_whatever_the_profile():
    from dive.recording import sample_accounting
    record = [{"topic": "dive/hydroplane_command", "reliable": True, "writers": [
        {"writer": 9, "vehicle_id": "sub1", "first_seq": 1, "last_seq": 100, "received": 99,
         "missing_before_first": 0, "missing_in_gaps": 1, "repeated": 0}]}]
    fails = verdict({}, summary(sample_accounting=sample_accounting(record)))
    assert fails == ["dive/hydroplane_command: writer 9 (sub1) wrote 100, 99 recorded, 1 missing"]
    clean = [dict(record[0], writers=[dict(record[0]["writers"][0], received=100, missing_in_gaps=0)])]
    assert verdict({}, summary(sample_accounting=sample_accounting(clean))) == []


def test_a_summary_without_accounting_cannot_pass():
    s = summary()
    del s["sample_accounting"]
    assert verdict({}, s) == ["no sample accounting (recording/record_summary.json)"]
