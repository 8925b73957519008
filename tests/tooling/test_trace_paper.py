"""divectl's JSON as data (watch traces, fault entries, depth band) and the paper's Table 3 targets."""
import pytest

from dive import paper, trace


def sample(t_ns, mode, depth=3.048):
    return {"stamp_ns": t_ns, "mode": mode, "depth_m": depth}


def test_last_json_object_skips_warnings_and_cut_lines():
    text = 'warning: something\n{"a": 1}\n{"a": 2}\n{"a": \nnot json\n'
    assert trace.last_json_object(text) == {"a": 2}
    assert trace.last_json_object("nothing here") is None


def test_backup_entries_count_nominal_to_backup_only():
    # The start-up BACKUP is not a fault; BACKUP -> SAFE -> BACKUP is not a new entry.
    modes = ["BACKUP", "NOMINAL", "BACKUP", "SAFE", "BACKUP", "NOMINAL", "BACKUP", "NOMINAL"]
    samples = [sample(10 * k, m) for k, m in enumerate(modes)]
    assert trace.backup_entries(samples) == 2
    assert trace.backup_entries(samples, t0_ns=30) == 1  # from t0 on, the first sample has no predecessor


def test_depth_window_within_and_outside_the_band():
    samples = [sample(k, "NOMINAL", 3.048 + 0.05 * (k == 5)) for k in range(10)]
    ok, text = trace.depth_window(samples, 0, 4, 3.048, 0.02)
    assert ok and "samples 5" in text
    ok, text = trace.depth_window(samples, 0, 9, 3.048, 0.02)  # 5 cm is inside 2 % of 3.048 m (6.1 cm)
    assert ok
    ok, _ = trace.depth_window([sample(0, "NOMINAL", 3.2)], 0, 9, 3.048, 0.02)
    assert not ok
    ok, text = trace.depth_window(samples, 100, 200, 3.048, 0.02)
    assert not ok and "samples 0" in text


def test_within_band_is_relative_to_the_target():
    assert trace.within_band(3.048 * 1.019, 3.048, 0.02)
    assert not trace.within_band(3.048 * 1.021, 3.048, 0.02)


HEADER = """
  const double t3[][5] = {{10, 120.2985, 9.6232, 1.2490, 0.0029}, {20, 120.2975, 19.2265, 2.5046, 0.0058},
                          {30, 120.2977, 28.8696, 3.7466, 0.0087}};
"""


def test_table3_rows_parsed_from_the_header_text():
    rows = paper.table3_rows(HEADER)
    assert sorted(rows) == [10.0, 20.0, 30.0]
    assert rows[20.0]["max_bow_deg"] == 19.2265


def test_table3_of_the_real_header_is_the_papers():
    # Lee & Singh (2014), Table 3, h* = 10 ft: Ts 120.2985 s, bow 9.6232 deg, stern 1.2490 deg.
    row = paper.table3(10)
    assert (row["settling_time_s"], row["max_bow_deg"], row["max_stern_deg"]) == (120.2985, 9.6232, 1.2490)


def test_deviations_against_the_tolerances():
    at_edge = {"settling_time_s": 120.2985 * 1.005, "max_bow_deg": 9.6232 * 0.98, "max_stern_deg": 1.2490}
    assert all(row[-1] for row in paper.table3_deviations(at_edge))
    off = dict(at_edge, max_stern_deg=1.2490 * 1.05)
    bad = [row[0] for row in paper.table3_deviations(off) if not row[-1]]
    assert bad == ["max_stern_deg"]
    assert all(row[-1] for row in paper.table3_deviations(off, tolerance={"max_stern_deg": 0.10}))
    missing = paper.table3_deviations({"settling_time_s": 120.2985})
    assert [row[0] for row in missing if not row[-1]] == ["max_bow_deg", "max_stern_deg"]


def test_a_header_without_table3_is_an_error():
    with pytest.raises(LookupError):
        paper.table3_rows("const double t1[][5] = {{1, 2, 3, 4, 5}};")


def test_a_low_value_fails_as_a_high_one_does():
    # Two-sided: a settling time or peak below the paper's by more than the limit fails like one above it.
    low = {"settling_time_s": 120.2985 * 0.99, "max_bow_deg": 9.6232 * 0.97, "max_stern_deg": 1.2490}
    assert [row[0] for row in paper.table3_deviations(low) if not row[-1]] == ["settling_time_s", "max_bow_deg"]


@pytest.mark.parametrize("lost", [{"states_missed": 120}, {"ack_statuses_missed": 1}, {"complete": False}])
def test_a_measurement_that_lost_data_is_refused(lost):
    # divectl lost a state or a status before the acknowledgement (its exit 4): not a bound, no verdict.
    within = {"settling_time_s": 120.24, "max_bow_deg": 9.6026, "max_stern_deg": 1.2460,
              "states_missed": 0, "ack_statuses_missed": 0}
    assert all(row[-1] for row in paper.table3_deviations(within))
    with pytest.raises(ValueError, match="incomplete"):
        paper.table3_deviations(dict(within, **lost))
