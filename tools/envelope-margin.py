#!/usr/bin/env python3
"""How close a soak run came to the watchdog's tracking-error detector: replays the detector's
reference-model envelope over a run's recording with the real C++ class (tools/envelope-replay, via
tools/dive/envelope.py) and prints, per manoeuvre, the largest |h - h_model| held for the detector's
hold time.

  tools/envelope-margin.py RUN_DIR [--omega W] [--zeta Z] [--hold-s S] [--segment-s 300]

Defaults come from the run's config (RUN_DIR/config when the profile overrode keys, else config/):
autopilot.yaml reference_model omega1_radps/zeta1 and watchdog.yaml detectors.tracking_hold_s.
Used to choose tracking_envelope_m (config/watchdog.yaml) from runs with the detector disabled
(docs/soak.md): the envelope must sit above what the paper's controlled cases (5x) reach and below
what the uncontrolled one (10x) reaches."""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from dive import config, envelope  # noqa: E402


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("run_dir")
    p.add_argument("--omega", type=float, help="reference model w (rad/s); default autopilot.yaml omega1_radps")
    p.add_argument("--zeta", type=float, help="reference model zeta; default autopilot.yaml zeta1")
    p.add_argument("--hold-s", type=float, help="default watchdog.yaml detectors.tracking_hold_s")
    p.add_argument("--segment-s", type=float, default=300.0, help="manoeuvre length (the profile's command spacing)")
    p.add_argument("--bin-dir", help="build's services dir, to find envelope-replay next to it")
    a = p.parse_args()
    cfg = os.path.join(a.run_dir, "config")
    cfg = cfg if os.path.isdir(cfg) else config.CONFIG_DIR
    model = config.section("autopilot.yaml", "autopilot", cfg)["reference_model"]
    omega = a.omega if a.omega is not None else model["omega1_radps"]
    zeta = a.zeta if a.zeta is not None else model["zeta1"]
    hold = a.hold_s if a.hold_s is not None else config.section("watchdog.yaml", "detectors", cfg)["tracking_hold_s"]
    t0, steps = envelope.recording_steps(os.path.join(a.run_dir, "recording"))
    replayed = envelope.replay(steps, omega, zeta, envelope.find_tool(a.bin_dir))
    peaks = envelope.manoeuvre_peaks(replayed, t0, a.segment_s, hold)
    for k, held, raw in peaks:
        print(f"manoeuvre {k:3d} ({k * a.segment_s:6.0f} s): held {held:.3f} m, peak {raw:.3f} m")
    held = sorted(x[1] for x in peaks)
    print(f"{os.path.basename(os.path.normpath(a.run_dir))}: {len(peaks)} manoeuvres, held peak "
          f"max {held[-1]:.3f} m, median {held[len(held) // 2]:.3f} m (w {omega}, zeta {zeta}, hold {hold} s)")


if __name__ == "__main__":
    main()
