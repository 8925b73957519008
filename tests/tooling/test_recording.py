"""A run's figures from its recording: RSS slope, mode timeline, settled error, plane rates, counters."""
import math

import pytest

from dive import recording as rec


def usage(t_s, rss_mib):
    return {"wall_s": t_s, "sim_s": 10 * t_s, "dive-plant": {"rss_mib": rss_mib, "cpu_s": 0.0}}


def test_rss_slope_is_mib_per_hour_after_the_warm_up():
    # Start-up growth (100 -> 150 MiB in the first quarter) is excluded; then 1 MiB per 1800 s.
    samples = [usage(t, 100 + t / 10 if t < 500 else 150 + (t - 500) / 1800) for t in range(0, 3601, 100)]
    got = rec.rss_growth(samples, "wall_s")
    assert got["dive-plant"] == pytest.approx(2.0, abs=1e-3)
    # The same samples on the simulated clock (10x): 0.2 MiB per simulated hour.
    assert rec.rss_growth(samples, "sim_s")["dive-plant"] == pytest.approx(0.2, abs=1e-3)


def test_rss_slope_of_a_flat_process_is_zero_and_short_runs_give_nothing():
    assert rec.rss_growth([usage(t, 80.0) for t in range(0, 1000, 100)])["dive-plant"] == 0.0
    assert rec.rss_growth([usage(t, 80.0) for t in range(3)]) == {}


def test_a_process_missing_from_samples_is_skipped():
    samples = [{"wall_s": t, "sim_s": t, "dive-plant": None} for t in range(10)]
    assert rec.rss_growth(samples) == {}


def test_time_in_mode_and_fallback_entries():
    timeline = [(5.0, "NOMINAL", "RECOVERED", ""), (100.0, "BACKUP", "TRACKING_ERROR", "3.1 m"),
                (130.0, "NOMINAL", "RECOVERED", ""), (200.0, "SAFE", "STATE_DEADLINE", "")]
    modes, entries, final = rec.time_in_mode(timeline, 10.0, 250.0)
    assert modes == {"NOMINAL": pytest.approx(160.0), "BACKUP": pytest.approx(30.0), "SAFE": pytest.approx(50.0)}
    assert entries == [{"sim_time_s": 90.0, "reason": "TRACKING_ERROR", "detail": "3.1 m"}]
    assert final == "SAFE"


def test_an_event_before_t0_sets_the_starting_mode():
    modes, entries, final = rec.time_in_mode([(1.0, "BACKUP", "NONE", "")], 10.0, 20.0)
    assert modes["BACKUP"] == pytest.approx(10.0) and modes["NOMINAL"] == 0.0 and final == "BACKUP"


def test_settled_error_counts_only_after_the_settling_time():
    sim = [0, 100, 199, 200, 250, 300, 450]
    depth = [0, 19.2, 19.0, 19.5, 20.2, 5, 9.9]
    schedule = [(0.0, 20.0), (300.0, 10.0)]
    # 200 s after the first command: 19.5 (0.5), 20.2 (0.2); the second command's error counts from 500 s.
    assert rec.worst_settled_error(sim, depth, schedule, 200.0) == pytest.approx(0.5)
    assert rec.worst_settled_error(sim, depth, schedule, 100.0) == pytest.approx(1.0)  # 19.0 at 199 s


def test_rms_rate_of_a_constant_rate_plane():
    sim = [0.1 * k for k in range(11)]
    angle = [math.radians(2.0) * t for t in sim]  # 2 deg/s
    assert rec.rms_rate_degps(sim, angle) == pytest.approx(2.0, abs=1e-3)
    assert rec.rms_rate_degps([1.0, 1.0], [0.0, 1.0]) == 0.0  # time did not advance: no rate


def test_plant_counters_sum_the_last_row_of_each_writer():
    zero = {k: "0" for k in rec.PLANT_COUNTERS}
    rows = [dict(zero, writer="a", overruns="1"), dict(zero, writer="a", overruns="4"),
            dict(zero, writer="b", overruns="2", commands_applied="7")]
    got = rec.last_counters(rows)
    assert got["overruns"] == 6 and got["commands_applied"] == 7
    assert rec.last_counters([]) is None


def test_fault_time_is_the_vehicle_time_of_the_first_state_written_after_the_injection():
    stamp_ns = [1000, 2000, 3000]
    sim_s = [50.0, 50.02, 50.04]
    faults = [{"target": "dive-autopilot", "sim_time_s": 37.0, "wall_ns": 1500}]
    got = rec.fault_times_from_recording(faults, stamp_ns, sim_s, 10.0)
    assert got == [{"target": "dive-autopilot", "sim_time_s": 40.02, "watch_sim_time_s": 37.0}]


def test_a_heal_is_placed_on_the_same_clock():
    stamp_ns = [1000, 2000, 3000, 4000]
    sim_s = [50.0, 60.0, 70.0, 80.0]
    faults = [{"target": "dive-autopilot", "sim_time_s": 37.0, "wall_ns": 1500,
               "healed_sim_time_s": 55.0, "healed_wall_ns": 3500}]
    got = rec.fault_times_from_recording(faults, stamp_ns, sim_s, 10.0)
    # Injected when the vehicle was at 60 s, healed at 80 s: 20 s of outage from t0 = 10 s.
    assert got[0]["sim_time_s"] == 50.0 and got[0]["healed_sim_time_s"] == 70.0
    assert "healed_wall_ns" not in got[0] and "wall_ns" not in got[0]


def test_a_mission_resend_is_what_the_watchdog_marks_as_one_on_the_states_clock():
    # The watchdog's re-send keeps the request id and is marked (DepthReference.mission_resend); an
    # operator's request is not, whatever its id or stamp.
    refs = [{"recv_ns": "100", "stamp_ns": "90", "request_id": "7", "target_depth_m": "29.144", "mission_resend": "0"},
            {"recv_ns": "500", "stamp_ns": "9", "request_id": "9", "target_depth_m": "20", "mission_resend": "0"},
            {"recv_ns": "350", "stamp_ns": "340", "request_id": "7", "target_depth_m": "29.144", "mission_resend": "1"}]
    recv_ns, sim_s = [0, 100, 200, 300, 400, 500], [0.0, 1.0, 2.0, 3.0, 4.0, 5.0]
    assert rec.mission_resends(refs, recv_ns, sim_s) == [(4.0, 29.144)]


def test_a_repeated_id_or_a_new_stamp_alone_is_not_a_resend():
    refs = [{"recv_ns": "100", "stamp_ns": "90", "request_id": "7", "target_depth_m": "29.144", "mission_resend": "0"},
            {"recv_ns": "350", "stamp_ns": "340", "request_id": "7", "target_depth_m": "29.144", "mission_resend": "0"}]
    assert rec.mission_resends(refs, [0, 100, 200, 300, 400], [0.0, 1.0, 2.0, 3.0, 4.0]) == []


def test_a_restart_overshoot_counts_in_the_settled_error_and_beyond_the_target():
    # Command at 0 s from 0 to 10 m; the autopilot restarts mid-dive and the vehicle runs 1.2 m past the
    # target at 210 s. The settled error counts from the operator's command alone, so it is judged; the
    # peak past the target shows it whenever it happens.
    sim = [0.0, 100.0, 150.0, 210.0, 360.0]
    depth = [0.0, 8.0, 9.5, 11.2, 10.05]
    assert rec.worst_settled_error(sim, depth, [(0.0, 10.0)], 200.0) == pytest.approx(1.2)
    assert rec.worst_beyond_target(sim, depth, [(0.0, 10.0)]) == pytest.approx(1.2)


def test_beyond_the_target_follows_the_direction_of_each_command():
    # Down to 10 m (peak 10.3), then up to 4 m (lowest 3.8): 0.3 and 0.2 past; short of a target is not past.
    sim = [0.0, 50.0, 100.0, 300.0, 350.0, 400.0]
    depth = [0.0, 9.0, 10.3, 10.0, 3.8, 4.0]
    assert rec.worst_beyond_target(sim, depth, [(0.0, 10.0)]) == pytest.approx(0.3)
    assert rec.worst_beyond_target(sim[3:], depth[3:], [(300.0, 4.0)]) == pytest.approx(0.2)
    assert rec.worst_beyond_target(sim[:2], depth[:2], [(0.0, 10.0)]) == 0.0


def test_a_command_to_where_the_vehicle_is_has_no_overshoot():
    assert rec.worst_beyond_target([0.0, 10.0], [5.01, 5.04], [(0.0, 5.0)]) == 0.0


def writer(handle, first, last, received, repeated=0, vehicle="sub1"):
    """One writer's entry of record_summary.json as dive-record writes it (WriterSequence)."""
    gaps = last - first + 1 - (received - repeated)
    return {"writer": handle, "vehicle_id": vehicle, "first_seq": first, "last_seq": last, "received": received,
            "missing_before_first": first - 1, "missing_in_gaps": gaps, "repeated": repeated}


def topic(name, writers, reliable=True, exclusive=False, sample_lost=0):
    return {"topic": name, "reliable": reliable, "exclusive": exclusive, "sample_lost_status": sample_lost,
            "writers": writers}


def test_every_sample_recorded_is_exactly_written():
    record = [topic("dive/vehicle_state", [writer(1, 1, 500, 500)]),
              topic("dive/hydroplane_command", [writer(2, 1, 480, 480), writer(3, 1, 20, 20)])]
    acc = rec.sample_accounting(record, {"sub1": 500})
    assert acc["dive/vehicle_state"]["recorded"] == acc["dive/vehicle_state"]["written"] == 500
    assert acc["dive/hydroplane_command"]["written"] == 500 and acc["dive/hydroplane_command"]["missing"] == 0
    assert rec.unaccounted(acc) == {}


def test_samples_before_the_first_received_are_missing():
    # The recorder matched the writer after its third sample: seq 4 first, 3 missing.
    acc = rec.sample_accounting([topic("dive/autopilot_status", [writer(7, 4, 100, 97)])])
    w = acc["dive/autopilot_status"]["writers"][0]
    assert (w["written"], w["recorded"], w["missing"], w["missing_before_first"]) == (100, 97, 3, 3)
    assert rec.unaccounted(acc) == {"dive/autopilot_status": 3}


def test_a_gap_and_a_repeat_count_once_each_way():
    acc = rec.sample_accounting([topic("dive/plant_status", [writer(7, 1, 10, 9, repeated=1)])])
    assert acc["dive/plant_status"]["missing"] == 2  # 10 written, 8 distinct recorded


def test_the_plants_own_count_closes_the_state_tail():
    # States 1..500 recorded, but the plant's last status says 503 were published: 3 lost at the tail.
    acc = rec.sample_accounting([topic("dive/vehicle_state", [writer(1, 1, 500, 500)])], {"sub1": 503})
    assert acc["dive/vehicle_state"]["missing"] == 3
    assert acc["dive/vehicle_state"]["writers"][-1]["missing_after_last"] == 3
    # A state count at or below the sequence numbers adds nothing.
    assert rec.sample_accounting([topic("dive/vehicle_state", [writer(1, 1, 500, 500)])],
                                 {"sub1": 500})["dive/vehicle_state"]["missing"] == 0


def test_plant_states_written_is_the_last_status_of_each_plant_process():
    rows = [{"writer": "a", "vehicle_id": "sub1", "states_published": "10"},
            {"writer": "a", "vehicle_id": "sub1", "states_published": "50"},
            {"writer": "b", "vehicle_id": "sub1", "states_published": "7"}]  # a restarted plant
    assert rec.plant_states_written(rows) == {"sub1": 57}


def test_best_effort_topics_are_counted_not_judged():
    acc = rec.sample_accounting([topic("dive/vehicle_state", [writer(1, 1, 10, 5)], reliable=False)])
    assert acc["dive/vehicle_state"]["missing"] == 5 and rec.unaccounted(acc) == {}


def test_exclusive_ownership_drops_are_explained_up_to_sample_lost():
    # The override owned the planes while the autopilot wrote its first 50: DDS dropped them (SAMPLE_LOST 50,
    # plus 200 of a standby that never owned and so never shows).
    owned = [writer(2, 51, 400, 350), writer(3, 1, 60, 60)]
    acc = rec.sample_accounting([topic("dive/hydroplane_command", owned, exclusive=True, sample_lost=250)])
    assert acc["dive/hydroplane_command"]["missing"] == 50 and rec.unaccounted(acc) == {}
    acc = rec.sample_accounting([topic("dive/hydroplane_command", owned, exclusive=True, sample_lost=40)])
    assert rec.unaccounted(acc) == {"dive/hydroplane_command": 10}


def test_fault_and_fallback_share_the_writers_clock_not_the_recorders_drains():
    # A lockstep burst: 51 states written 0.1 ms apart, all taken in one 5 ms drain (one recv_ns); the
    # autopilot is killed after the last of them, and the watchdog's fallback is written 264 ms later,
    # after which the plant goes on. On recv_ns the kill read as the burst's first state (1.0 s early).
    stamp_ns = [1_000_000 + 100_000 * k for k in range(51)] + [270_000_000]
    sim_s = [106.5 + 0.02 * k for k in range(51)] + [107.52]
    faults = [{"target": "dive-autopilot", "action": "kill", "sim_time_s": 0.0, "wall_ns": 6_100_000}]
    fault = rec.fault_times_from_recording(faults, stamp_ns, sim_s, 0.0)[0]
    events = [{"recv_ns": "5000000", "stamp_ns": "269000000", "mode": "1", "reason": "2", "detail": "late"}]
    (fallback_s, mode, _, _), = rec.mode_timeline(events, stamp_ns, sim_s)
    assert fault["sim_time_s"] == 107.52 and fallback_s == 107.52 and mode == "BACKUP"
