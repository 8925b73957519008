"""bench/numpy_loop.py, the plain numpy closed loop bench/run times beside the C++ step, flies the same
loop as dive-sim: checked against `dive-sim run` on the Table 3 case (h* = 10 ft, au = 1.6, dt 1 ms).

Only the first 10 s are flown (the numpy loop costs ~0.6 ms a step: the 300 s case would take minutes);
they hold the largest plane deflections' build-up and the adaptation's fastest transient (Gamma = 1000
starts from Omega_hat = 1e-4), which is where a wrong sign or index shows first.
Tolerances, stated: the metrics (printed by dive-sim at 17 digits) within 1e-9 relative -- the two
implementations differ only in the order of floating-point sums (Eigen vs numpy), about 1e-15 per
operation, which the loop does not amplify beyond 1e-12 over 10 000 steps; the 10 Hz trace (written by
dive-sim with 6 significant digits) within 1e-5 of each signal's largest magnitude."""
import csv
import importlib.util
import json
import os
import subprocess

import pytest

from dive import ROOT

DIVE_SIM = os.path.join(ROOT, "build", "default", "services", "dive-sim", "dive-sim")
DURATION_S = 10.0
TRACE_EVERY = 100  # dive-sim's CSV is at 10 Hz: every 100th 1 ms step


def load_numpy_loop():
    spec = importlib.util.spec_from_file_location("numpy_loop", os.path.join(ROOT, "bench", "numpy_loop.py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def both(tmp_path_factory):
    if not os.access(DIVE_SIM, os.X_OK):
        pytest.skip(f"{DIVE_SIM} not built")
    trace_csv = tmp_path_factory.mktemp("numpy_loop") / "trace.csv"
    args = [DIVE_SIM, "run", "--config", os.path.join(ROOT, "config"), "--depth-ft", "10", "--au", "1.6",
            "--dt-s", "0.001", "--duration-s", str(DURATION_S), "--json", "--csv", str(trace_csv)]
    cpp = json.loads(subprocess.run(args, check=True, capture_output=True, text=True, timeout=60).stdout)
    with open(trace_csv) as f:
        cpp_trace = [(float(r["time_s"]), float(r["depth_ft"]), float(r["pitch_deg"]), float(r["bow_deg"]),
                      float(r["stern_deg"])) for r in csv.DictReader(f)]
    ours = load_numpy_loop().run(depth_ft=10.0, duration_s=DURATION_S, dt_s=0.001, au=1.6, trace_every=TRACE_EVERY)
    return cpp, cpp_trace, ours


def test_metrics_match_dive_sim(both):
    cpp, _, ours = both
    assert ours["steps"] == cpp["steps"] == 10000
    m = ours["metrics"]
    for key in ("max_bow_deg", "max_stern_deg", "max_pitch_deg", "final_depth_ft"):
        assert m[key] == pytest.approx(cpp[key], rel=1e-9), key
    assert m["settling_time_s"] == pytest.approx(cpp["settling_time_s"], abs=1e-9)
    # Not trivially small: the planes are moving and the vehicle has started down.
    assert cpp["max_bow_deg"] > 0.1 and cpp["final_depth_ft"] > 1e-5


def test_trace_matches_dive_sim(both):
    _, cpp_trace, ours = both
    trace = ours["trace"]
    assert len(trace) == len(cpp_trace) == int(DURATION_S * 1000 / TRACE_EVERY)
    for column in range(1, 5):
        scale = max(abs(row[column]) for row in cpp_trace)
        assert scale > 0.0
        for mine, theirs in zip(trace, cpp_trace):
            assert mine[0] == pytest.approx(theirs[0], abs=1e-9)
            assert mine[column] == pytest.approx(theirs[column], abs=1e-5 * scale), (column, mine[0])
