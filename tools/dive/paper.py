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
    against the paper's row; tolerance overrides per key (a loaded realtime run's stern, say).

    A result with states_missed > 0 (divectl's reader fell behind a lockstep plant and lost states) holds
    lower bounds: a lost state can only hide a later exit from the band or a larger peak. Each value must
    then not exceed the paper's by more than the limit; how far below it is says nothing. So does one with
    ack_statuses_missed > 0 (statuses lost before the acknowledging one: the start step may be late, which
    only shortens Ts)."""
    paper, limits = table3(depth_ft), dict(TOLERANCE, **(tolerance or {}))
    bounds_only = result.get("states_missed", 0) > 0 or result.get("ack_statuses_missed", 0) > 0
    out = []
    for key, limit in limits.items():
        got = result.get(key)
        dev = None if got is None else (got - paper[key]) / paper[key]
        within = dev is not None and (dev <= limit if bounds_only else abs(dev) <= limit)
        out.append((key, got, paper[key], dev, limit, within))
    return out
