"""The envelope margin: the held peak a hold detector sees, and the C++ replay (tools/envelope-replay)
against the closed-form responses of the linear filters it implements (zeta = 1)."""
import math
import os

import pytest

from dive import envelope

W = 0.1


def test_held_peak_is_the_largest_error_held_for_the_hold_time():
    times = [0.1 * k for k in range(100)]
    # 3 m for 1 s only, 2 m for 3 s: a 2 s hold sees 2 m, a 0.5 s hold sees 3 m.
    errors = [3.0 if 1.0 <= t < 2.0 else 2.0 if 4.0 <= t < 7.0 else 0.5 for t in times]
    assert envelope.held_peak(times, errors, 2.0) == pytest.approx(2.0)
    assert envelope.held_peak(times, errors, 0.5) == pytest.approx(3.0)
    assert envelope.held_peak(times, [-e for e in errors], 2.0) == pytest.approx(2.0)  # |error|


def test_held_peak_of_a_run_shorter_than_the_hold_is_zero():
    assert envelope.held_peak([0.0, 0.5, 1.0], [5.0, 5.0, 5.0], 2.0) == 0.0


def test_manoeuvre_peaks_split_at_the_segment_length():
    replayed = [(t, 1.0 + (2.0 if t >= 300 else 0.0), 1.0) for t in range(0, 600)]
    assert envelope.manoeuvre_peaks(replayed, 0.0, 300.0, 2.0) == [(0, 0.0, 0.0), (1, 2.0, 2.0)]


def test_table_interpolates_and_clamps():
    f = envelope.Table([(0.0, 1.0), (1.0, 3.0), (2.0, 3.0)])
    assert (f(-1.0), f(0.5), f(1.5), f(9.0)) == (1.0, 2.0, 3.0, 3.0)


@pytest.fixture(scope="module")
def tool():
    try:
        return envelope.find_tool()
    except FileNotFoundError as e:
        if os.environ.get("DIVE_ENVELOPE_REPLAY"):
            raise
        pytest.skip(str(e))


def test_replay_of_a_step_is_the_critically_damped_response(tool):
    # Reference model h'' = -2 w h' - w^2 (h - r) from rest at h0: h = r + (h0 - r)(1 + w t) e^{-w t}.
    h0, r = 5.0, 25.0
    steps = [(0.02 * k, r, True, 0.0, 0.0) for k in range(0, 6001)]  # the vehicle stays at 0 m
    steps[0] = (0.0, r, True, h0, 0.0)  # the model starts at the vehicle's first state
    out = envelope.replay(steps, W, 1.0, tool)
    assert len(out) == 6000
    for t, depth, model in out[::500]:
        exact = r + (h0 - r) * (1 + W * t) * math.exp(-W * t)
        assert model == pytest.approx(exact, abs=0.01), t
        assert depth == 0.0


def test_replay_restarts_at_the_vehicle_when_the_law_is_not_in_control(tool):
    steps = [(0.0, 10.0, True, 0.0, 0.0), (1.0, 10.0, True, 0.0, 0.0), (2.0, 10.0, False, 7.0, 0.0),
             (3.0, 7.0, True, 7.0, 0.0), (2.5, 7.0, True, 3.0, 0.0), (3.5, 3.0, True, 3.0, 0.0)]
    out = envelope.replay(steps, W, 1.0, tool)
    # Rows 0, 2 and 4 restart the model (first, not in control, time went back): no output for them.
    assert [t for t, _, _ in out] == [1.0, 3.0, 3.5]
    assert out[1][2] == pytest.approx(7.0)  # restarted at 7 m with the reference at 7 m: stays
    assert out[2][2] == pytest.approx(3.0)
    assert out[0][2] > 0.0


def test_ideal_response_is_the_sixth_order_critically_damped_step(tool):
    # Command generator (4th order) then reference model (2nd), all poles at -w: (s + w)^-6.
    f = envelope.ideal_response(10.0, 30.0, 200.0, W, 1.0, tool)
    for t in (0.0, 20.0, 60.0, 120.0, 200.0):
        x = W * t
        exact = 10.0 + 20.0 * (1 - math.exp(-x) * sum(x ** k / math.factorial(k) for k in range(6)))
        assert f(t) == pytest.approx(exact, abs=0.01), t
    assert f(-5.0) == 10.0


def test_tool_refuses_bad_arguments(tool):
    with pytest.raises(RuntimeError, match="exit 2"):
        envelope.ideal_response(0, 1, 10, -0.1, 1.0, tool)
