"""The paper's Table 3 (Lee & Singh 2014: h* = 10/20/30 ft, au = 1.6, no disturbance) as acceptance
targets for the tests over DDS and compose. The numbers have one home, common/sim/paper_tables.hpp
(what paper_tables_test and `dive-sim reproduce` use); this module reads them from there."""
import os
import re

from . import ROOT

PAPER_TABLES_HPP = os.path.join(ROOT, "common", "sim", "paper_tables.hpp")
# Tolerances of paper_tables_test.cpp: 0.5 % settling time, 2 % plane peaks (relative).
TOLERANCE = {"settling_time_s": 0.005, "max_bow_deg": 0.02, "max_stern_deg": 0.02}
COLUMNS = ("depth_ft", "settling_time_s", "max_bow_deg", "max_stern_deg", "max_pitch_deg")


def table3_rows(header_text):
    """Rows of `const double t3[][5] = {{depth_ft, Ts, bow, stern, pitch}, ...};` as dicts by depth (ft)."""
    m = re.search(r"\bt3\s*\[\s*\]\s*\[\s*5\s*\]\s*=\s*\{(.*?)\};", header_text, re.S)
    if not m:
        raise LookupError(f"{PAPER_TABLES_HPP}: no Table 3 array t3[][5]")
    rows = {}
    for inner in re.findall(r"\{([^{}]*)\}", m.group(1)):
        values = [float(x) for x in inner.split(",")]
        if len(values) != len(COLUMNS):
            raise ValueError(f"{PAPER_TABLES_HPP}: Table 3 row {{{inner}}} has {len(values)} values, not 5")
        row = dict(zip(COLUMNS, values))
        rows[row["depth_ft"]] = row
    return rows


def table3(depth_ft=10.0):
    with open(PAPER_TABLES_HPP) as f:
        return table3_rows(f.read())[float(depth_ft)]


def table3_deviations(result, depth_ft=10.0, tolerance=None):
    """[(key, got, paper, relative deviation, limit, within)] of a `divectl depth --wait --json` result
    against the paper's row, two-sided (|deviation| <= limit); tolerance overrides per key (a loaded
    realtime run's stern, say).

    Only a complete measurement is judged: divectl exits 4 with "complete": false and no figures when it
    lost a state or an autopilot status it needed, and a result that says it lost any is refused here
    (ValueError) rather than read as bounds: a loss in lockstep is a bug to find, and a caller in realtime
    retries the manoeuvre or fails."""
    lost = {k: result.get(k, 0) for k in ("states_missed", "ack_statuses_missed")}
    if result.get("complete") is False or any(lost.values()):
        raise ValueError(f"an incomplete divectl measurement cannot be judged against the paper: {result}")
    paper, limits = table3(depth_ft), dict(TOLERANCE, **(tolerance or {}))
    out = []
    for key, limit in limits.items():
        got = result.get(key)
        dev = None if got is None else (got - paper[key]) / paper[key]
        within = dev is not None and abs(dev) <= limit
        out.append((key, got, paper[key], dev, limit, within))
    return out
