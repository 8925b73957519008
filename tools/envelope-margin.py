#!/usr/bin/env python3
"""How close a soak run came to the watchdog's tracking-error detector: replays the detector's
reference-model envelope (the L1 reference h_r through h'' = -2 zeta w h' - w^2 (h - h_r), reset
whenever the law is not in control, as dive-watchdog does) over a run's recording and prints, per
manoeuvre, the largest |h - h_model| held for the detector's hold time.

  tools/envelope-margin.py RUN_DIR [--omega 0.1] [--zeta 1.0] [--hold-s 2.0]

Used to choose tracking_envelope_m (config/watchdog.yaml) from runs with the detector disabled
(docs/soak.md): the envelope must sit above what the paper's controlled cases (5x) reach and below
what the uncontrolled one (10x) reaches."""
import argparse
import csv
import math
import os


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


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("run_dir")
    p.add_argument("--omega", type=float, default=0.1, help="reference model w (rad/s), autopilot.yaml omega1")
    p.add_argument("--zeta", type=float, default=1.0, help="reference model zeta, autopilot.yaml zeta1")
    p.add_argument("--hold-s", type=float, default=2.0, help="watchdog.yaml tracking_hold_s")
    p.add_argument("--segment-s", type=float, default=300.0, help="manoeuvre length (the profile's command spacing)")
    a = p.parse_args()
    rec = os.path.join(a.run_dir, "recording")
    status = {}
    with open(os.path.join(rec, "autopilot_status.csv")) as f:
        for r in csv.DictReader(f):
            status[int(r["step"])] = (float(r["reference_depth_m"]), r["in_control"] == "1")
    h = v = None
    t_prev = None
    t0 = None
    segments = {}
    with open(os.path.join(rec, "vehicle_state.csv")) as f:
        for r in csv.DictReader(f):
            step, t, depth = int(r["step"]), float(r["sim_time_s"]), float(r["depth_m"])
            t0 = t if t0 is None else t0
            ref = status.get(step)
            if ref is None or not ref[1] or h is None or t <= t_prev:
                h, v, t_prev = depth, float(r["depth_rate_mps"]), t
                continue
            dt = t - t_prev
            n = max(1, math.ceil(dt / 0.01))
            for _ in range(n):  # the same semi-implicit Euler as supervision::ReferenceModelResponse
                v += dt / n * (-2.0 * a.zeta * a.omega * v - a.omega ** 2 * (h - ref[0]))
                h += dt / n * v
            t_prev = t
            seg = int((t - t0) // a.segment_s)
            segments.setdefault(seg, ([], []))
            segments[seg][0].append(t)
            segments[seg][1].append(depth - h)
    peaks = [(k, held_peak(ts, es, a.hold_s), max(abs(e) for e in es)) for k, (ts, es) in sorted(segments.items())]
    for k, held, raw in peaks:
        print(f"manoeuvre {k:3d} ({k * a.segment_s:6.0f} s): held {held:.3f} m, peak {raw:.3f} m")
    held = sorted(p[1] for p in peaks)
    print(f"{os.path.basename(os.path.normpath(a.run_dir))}: {len(peaks)} manoeuvres, held peak "
          f"max {held[-1]:.3f} m, median {held[len(held) // 2]:.3f} m")


if __name__ == "__main__":
    main()
