"""The watchdog's reference-model envelope over a recording, and the ideal take-over response, computed
by the real C++ classes (tools/envelope-replay links supervision::ReferenceModelResponse and
control::CommandGenerator): the tooling keeps no second copy of the model. What stays here is analysis
of the errors: the peak a hold detector sees, per manoeuvre."""
import bisect
import csv
import os
import shutil
import subprocess

from . import ROOT

TOOL_NAME = "envelope-replay"


def find_tool(bin_dir=None):
    """The envelope-replay executable: DIVE_ENVELOPE_REPLAY, then <build>/tools/envelope-replay under
    bin_dir's build tree (bin_dir = <build>/services), then build/*/ of the source tree, then PATH."""
    candidates = [os.environ.get("DIVE_ENVELOPE_REPLAY", "")]
    if bin_dir:
        candidates.append(os.path.join(bin_dir, "..", "tools", TOOL_NAME, TOOL_NAME))
    build = os.path.join(ROOT, "build")
    if os.path.isdir(build):
        candidates += [os.path.join(build, d, "tools", TOOL_NAME, TOOL_NAME) for d in sorted(os.listdir(build))]
    candidates.append(shutil.which(TOOL_NAME) or "")
    for c in candidates:
        if c and os.access(c, os.X_OK):
            return os.path.abspath(c)
    raise FileNotFoundError(f"no {TOOL_NAME} executable (build the target {TOOL_NAME}, or set DIVE_ENVELOPE_REPLAY)")


def _run(tool, argv, stdin_text=""):
    r = subprocess.run([tool, *argv], input=stdin_text, capture_output=True, text=True, timeout=600)
    if r.returncode != 0:
        raise RuntimeError(f"{TOOL_NAME} {' '.join(argv)}: exit {r.returncode}: {r.stderr.strip()}")
    return [tuple(float(x) for x in line.split()) for line in r.stdout.splitlines() if line.strip()]


def replay(steps, omega_radps, zeta, tool):
    """steps: (sim_time_s, reference_depth_m or None, in_control, depth_m, depth_rate_mps) per recorded
    vehicle state; returns (sim_time_s, depth_m, model_depth_m) for every step the model ran on."""
    text = "".join(f"{t!r} {0.0 if ref is None else ref!r} {1 if (ref is not None and ok) else 0} {d!r} {v!r}\n"
                   for t, ref, ok, d, v in steps)
    return _run(tool, ["envelope", repr(omega_radps), repr(zeta)], text)


class Table:
    """A (t, value) table sorted by t, interpolated linearly, clamped at its ends."""

    def __init__(self, rows):
        self.ts = [r[0] for r in rows]
        self.vs = [r[1] for r in rows]

    def __call__(self, t):
        i = bisect.bisect_right(self.ts, t)
        if i == 0:
            return self.vs[0]
        if i == len(self.ts):
            return self.vs[-1]
        ta, tb = self.ts[i - 1], self.ts[i]
        return self.vs[i - 1] + (self.vs[i] - self.vs[i - 1]) * (t - ta) / (tb - ta)


def ideal_response(h0, h1, duration_s, omega_radps, zeta, tool, dt_s=0.01):
    """The ideal depth response to a step h0 -> h1 at t = 0 as a function of t (h0 before): the command
    generator and the reference model, no disturbance, no rate limit; any unit (the filters are linear)."""
    return Table(_run(tool, ["response", repr(omega_radps), repr(zeta), repr(h0), repr(h1), repr(duration_s),
                             repr(dt_s)]))


def held_peak(times, errors, hold_s):
    """Largest e such that |error| >= e for hold_s without a break (what a hold detector sees)."""
    best, window = 0.0, []
    for t, e in zip(times, errors):
        window.append((t, abs(e)))
        while window and t - window[0][0] > hold_s:
            window.pop(0)
        if t - window[0][0] >= hold_s - 1e-9:
            best = max(best, min(v for _, v in window))
    return best


def manoeuvre_peaks(replayed, t0, segment_s, hold_s):
    """Per manoeuvre (segment of segment_s from t0): (index, held peak, raw peak) of |h - h_model|."""
    segments = {}
    for t, depth, model in replayed:
        ts, es = segments.setdefault(int((t - t0) // segment_s), ([], []))
        ts.append(t)
        es.append(depth - model)
    return [(k, held_peak(ts, es, hold_s), max(abs(e) for e in es)) for k, (ts, es) in sorted(segments.items())]


def recording_steps(rec_dir):
    """(t0, steps) of a recording for replay(): each vehicle state with the autopilot status that
    answered it (reference, in control); a state with no status is not in control."""
    status = {}
    with open(os.path.join(rec_dir, "autopilot_status.csv")) as f:
        for r in csv.DictReader(f):
            status[int(r["step"])] = (float(r["reference_depth_m"]), r["in_control"] == "1")
    steps, t0 = [], None
    with open(os.path.join(rec_dir, "vehicle_state.csv")) as f:
        for r in csv.DictReader(f):
            t = float(r["sim_time_s"])
            t0 = t if t0 is None else t0
            ref, ok = status.get(int(r["step"]), (None, False))
            steps.append((t, ref, ok, float(r["depth_m"]), float(r["depth_rate_mps"])))
    return t0, steps
