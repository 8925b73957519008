"""tools/dive/robustness.py: the series the plots draw from `dive-sim robustness --json`."""
import json

from dive import robustness


def stats(held, ts=120.0, rms=0.0, bow=0.0, stern=0.0):
    return {"held": held, "settling_time_s": ts, "settled_rms_ft": rms, "settled_max_ft": 2 * rms,
            "rms_bow_rate_degps": bow, "rms_stern_rate_degps": stern}


REPORT = {
    "options": {"ts_tolerance": 0.05},
    "cases": [{"label": "Table 3, h* = 30 ft"}],
    "noise_case": "Table 3, h* = 30 ft",
    "curves": [
        {"controller": "L1", "quantity": "actuator delay",
         "points": [{"x": 0.2, "stats": stats(False, 600.0)}, {"x": 0.0, "stats": stats(True, 120.3)},
                    {"x": 0.1, "stats": stats(True, 150.0)}]},
        {"controller": "LQR", "quantity": "sensor delay", "points": [{"x": 0.0, "stats": stats(True, 118.0)}]},
    ],
    "delay_margin": [
        {"case": "Table 3, h* = 30 ft", "controller": "L1", "channel": "actuator", "bounded": True, "margin_s": 0.15},
        {"case": "Table 3, h* = 30 ft", "controller": "LQR", "channel": "actuator", "bounded": False, "margin_s": 20.0},
        {"case": "other", "controller": "L1", "channel": "actuator", "bounded": True, "margin_s": 9.0},
    ],
    "rate_limit": [
        {"case": "Table 3, h* = 30 ft", "controller": "L1", "unlimited": stats(True, 120.258)},
        {"case": "Table 3, h* = 30 ft", "controller": "LQR", "unlimited": stats(False)},
    ],
    "noise": [
        {"controller": "L1", "multiple": 2.0, "stats": stats(True, rms=0.2, stern=3.0)},
        {"controller": "L1", "multiple": 0.0, "stats": stats(True, rms=0.0, stern=0.0)},
        {"controller": "LQR", "multiple": 1.0, "stats": stats(False, rms=0.5, bow=1.5)},
    ],
}


def test_curve_is_sorted_and_lost_points_have_no_ts():
    xs, ts, held = robustness.curve_series(REPORT, "actuator delay")["L1"]
    assert xs == [0.0, 0.1, 0.2]
    assert ts == [120.3, 150.0, None]
    assert held == [True, True, False]
    assert list(robustness.curve_series(REPORT, "sensor delay")) == ["LQR"]
    assert robustness.curve_series(REPORT, "plane rate") == {}


def test_margins_of_one_case_and_unbounded_searches_are_none():
    assert robustness.margins(REPORT, "Table 3, h* = 30 ft", "actuator") == {"L1": 0.15, "LQR": None}
    assert robustness.margins(REPORT, "Table 3, h* = 30 ft", "sensor") == {}


def test_unlimited_ts_skips_a_controller_that_did_not_hold():
    assert robustness.unlimited_ts(REPORT, "Table 3, h* = 30 ft") == {"L1": 120.258}


def test_noise_series_by_controller_in_ascending_noise():
    s = robustness.noise_series(REPORT)
    assert s["L1"]["multiple"] == [0.0, 2.0]
    assert s["L1"]["rms_ft"] == [0.0, 0.2]
    assert s["L1"]["max_ft"] == [0.0, 0.4]
    assert s["L1"]["stern_rate"] == [0.0, 3.0]
    assert s["LQR"]["held"] == [False]


def test_plot_writes_three_pngs(tmp_path):
    paths = robustness.plot(json.loads(json.dumps(REPORT)), str(tmp_path))
    assert [p.rsplit("/", 1)[1] for p in paths] == ["robustness-delay.png", "robustness-rate.png",
                                                     "robustness-noise.png"]
    for p in paths:
        with open(p, "rb") as f:
            assert f.read(8) == b"\x89PNG\r\n\x1a\n"
