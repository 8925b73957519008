#!/usr/bin/env python3
"""Calm-water manoeuvre matrix: real plant (lockstep, no sea), autopilot and watchdog on private DDS
domains. From the surface and from mid-depth (50 m), to targets including the surface itself, small
steps, the paper's Table 2 steps (50/60/70/90 ft, which the paper flies with the bow at 30 deg) and the
a 60 m step from the surface; the legs from 150 m and near the maximum depth, and
the steps across most of the operating range, are DEEP_LEGS (see there). Every
manoeuvre must settle (`divectl depth N --wait` exits 0, and the vehicle within 2 % of the step) and the
watchdog must never leave NOMINAL once it has handed the planes to the L1 law: a hard manoeuvre in calm
water is not a fault. Legs run two at a time (the status deadline is wall time even in lockstep, and
more vehicles than cores starve it), one vehicle and one DDS domain each. The watchdog logs its
detector inputs once per simulated second (debug); the test prints each leg's peak detector signals,
the margins in docs/soak.md ("Detector margins in calm water").

  calm_matrix_test.py --bin-dir BUILD/services --config CONFIG [--leg NAME] [--shallow]
  calm_matrix_test.py ... --disturbance 10 [--seed 2]     # the same signals at sea (no verdict)
"""
import os
import re
import sys
import threading
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from dive.harness import Vehicle, argument_parser  # noqa: E402

FT = 0.3048
# name: (initial depth m, targets m). Table 2 steps start from rest at the surface like the paper's.
LEGS = {
    "surface_small": (0.0, [5.0, 0.0, 1.0, 0.0]),         # the 5 m dive that tripped ESTIMATE_PINNED
    "table2_50_70": (0.0, [50 * FT, 0.0, 70 * FT]),
    "table2_60_90": (0.0, [60 * FT, 0.0, 90 * FT]),
    "surface_to_60": (0.0, [60.0]),
    "mid_depth": (50.0, [51.0, 50.0, 0.0]),               # small steps at depth, then surfacing from 50 m
}
# Deep legs. With the paper's fixed depth origin at the surface they failed for the law's own reason: it
# degrades with the absolute depth (the same 10 ft step in dive-sim, no DDS, no watchdog: bow/stern
# 9.6/1.2 deg from the surface, 24.6/12.0 from 50 m, 30/26.5 from 100 m, both planes saturated from 150 m).
# The law's depth origin now follows the vehicle (autopilot.depth_origin_span_m, L1Autopilot::
# move_depth_origin): the same step needs the paper's 9.6/1.2 deg from any depth.
DEEP_LEGS = {
    "surface_to_150": (0.0, [150.0]),                     # `divectl depth 150` from the surface
    "from_150": (150.0, [151.0, 150.0, 0.0]),
    "near_max": (295.0, [299.0, 10.0]),                   # to the maximum, then across most of the range
}
# --disturbance: a measurement leg at sea (no verdict), the dive of failover_disturbance_10x.
SEA_LEGS = {"sea_dive": (20.0, [20.0 + 30 * FT])}
INPUTS = re.compile(r"inputs: .*pred ([-\d.naif]+) bound 0x([0-9a-f]+) sat (\w+)/(\w+) model_err ([-\d.naif]+) gap ([-\d.naif]+)")


class LockstepVehicle(Vehicle):
    """harness.Vehicle with the plant in lockstep (as fast as the loop runs) and the watchdog logging
    its detector inputs."""

    def __init__(self, bin_dir, config, plant_args):
        super().__init__(bin_dir, config, plant_args, mode="lockstep")

    def start(self, name, args=()):
        if name == "dive-watchdog":
            args = ["--log-level", "debug", *args]
        super().start(name, args)


def detector_peaks(log_path, offset):
    """Peaks of the watchdog's once-per-simulated-second debug line (what the detectors were fed)."""
    peaks = {"pred": 0.0, "model_err_m": 0.0, "gap_deg": 0.0, "saturated_s": 0, "pinned_s": 0}
    with open(log_path) as f:
        f.seek(offset)
        for line in f:
            m = INPUTS.search(line)
            if not m:
                continue
            peaks["pred"] = max(peaks["pred"], float(m.group(1)))
            peaks["model_err_m"] = max(peaks["model_err_m"], abs(float(m.group(5))))
            peaks["gap_deg"] = max(peaks["gap_deg"], float(m.group(6)) * 57.29577951308232)
            peaks["saturated_s"] += m.group(3) == "true" or m.group(4) == "true"
            peaks["pinned_s"] += int(m.group(2), 16) & 60 != 0
    return peaks


def fly_leg(a, name, start_m, targets, results):
    plant_args = ["--initial-depth-m", str(start_m)]
    if a.disturbance:
        plant_args += ["--disturbance", str(a.disturbance), "--seed", str(a.seed)]
    v = LockstepVehicle(a.bin_dir, a.config, plant_args)
    t_wall = time.monotonic()
    try:
        v.wait_mode("NOMINAL", 60)  # the watchdog starts in BACKUP and hands over after recovery_s
        handed_over = len(v.samples)
        log_from = os.path.getsize(v.logs["dive-watchdog"])  # detector peaks from the hand-over on
        settled = []
        previous = start_m
        for target in targets:
            r = v.divectl("depth", f"{target:.4f}", "--wait", "--json", "--timeout-s", str(a.timeout_s),
                          timeout=a.timeout_s + 30)
            settled.append((target, r.returncode, r.stdout.strip() or r.stderr.strip()))
            if r.returncode != 0 or a.disturbance:
                break
            # divectl's band is 2 % of the target, 2 m at 100 m: a 1 m step at depth "settles" at once.
            # The vehicle must also have made the step: within 2 % of the step itself (0.1 m at least).
            band = max(0.02 * abs(target - previous), 0.1)
            v.wait_for(lambda s: abs(s["depth_m"] - target) <= band, 60, f"within {band:.2f} m of {target} m")
            previous = target
        with v.cond:
            after = [s for (_, s) in v.samples[handed_over:]]
        modes = sorted({s["mode"] for s in after})
        ev = v.status()["watchdog"]
        rates = max((abs(s["depth_rate_mps"]) for s in after), default=0.0)
        depths = [s["depth_m"] for s in after]
        results[name] = dict(settled=settled, modes=modes, event=ev, max_rate_mps=rates,
                             depth_range_m=(min(depths, default=0.0), max(depths, default=0.0)),
                             peaks=detector_peaks(v.logs["dive-watchdog"], log_from), wall_s=time.monotonic() - t_wall)
    except Exception as e:  # reported with the leg's name below
        results[name] = dict(error=repr(e))
    finally:
        v.close()


def main():
    p = argument_parser(description=__doc__.splitlines()[0])
    p.add_argument("--leg", action="append", choices=sorted({**LEGS, **DEEP_LEGS, **SEA_LEGS}),
                   help="run only these legs")
    p.add_argument("--shallow", action="store_true", help="only the legs down to 60 m")
    p.add_argument("--parallel", type=int, default=2, help="legs flown at once (each is four processes)")
    p.add_argument("--disturbance", type=float, default=0.0, help="measure at a sea state instead (no verdict)")
    p.add_argument("--seed", type=int, default=2, help="sea seed with --disturbance")
    p.add_argument("--timeout-s", type=float, default=300.0, help="wall time per manoeuvre")
    a = p.parse_args()
    table = {**LEGS, **DEEP_LEGS, **SEA_LEGS}
    legs = a.leg or (sorted(SEA_LEGS) if a.disturbance else sorted(LEGS) + ([] if a.shallow else sorted(DEEP_LEGS)))
    results = {}
    for i in range(0, len(legs), max(1, a.parallel)):
        threads = [threading.Thread(target=fly_leg, args=(a, n, *table[n], results)) for n in legs[i:i + a.parallel]]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
    failures = []
    for n in legs:
        r = results[n]
        if "error" in r:
            failures.append(f"{n}: {r['error']}")
            print(f"{n}: ERROR {r['error']}")
            continue
        pk = r["peaks"]
        print(f"{n}: wall {r['wall_s']:.0f} s, modes after hand-over {r['modes']}, last event {r['event']['mode']} "
              f"({r['event']['reason']}), depth {r['depth_range_m'][0]:.3f}..{r['depth_range_m'][1]:.3f} m, "
              f"max |rate| {r['max_rate_mps']:.3f} m/s; peaks: |h - h_model| {pk['model_err_m']:.3f} m, "
              f"prediction error {pk['pred']:.4f}, hand-back gap {pk['gap_deg']:.3f} deg, "
              f"saturated {pk['saturated_s']} s, pinned {pk['pinned_s']} s")
        for target, rc, out in r["settled"]:
            print(f"  depth {target:.3f} m: exit {rc} {out}")
        if a.disturbance:
            continue  # a measurement run: no verdict
        if any(rc != 0 for _, rc, _ in r["settled"]) or len(r["settled"]) != len(table[n][1]):
            failures.append(f"{n}: a manoeuvre did not settle: {r['settled']}")
        if r["modes"] != ["NOMINAL"]:
            failures.append(f"{n}: the watchdog left NOMINAL: modes {r['modes']}")
        # The only transition since the start must be the start-up hand-over to the law.
        if r["event"]["mode"] != "NOMINAL" or r["event"]["reason"] != "RECOVERED":
            failures.append(f"{n}: last watchdog event {r['event']}")
    if failures:
        print("FAIL\n  " + "\n  ".join(failures))
        return 1
    print("PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())
