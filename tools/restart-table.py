#!/usr/bin/env python3
"""Kill -9 the autopilot at points along a 30 ft dive (sequenced lockstep: repeatable), restart it 20 s
later, and split the peak beyond the target into the backup's flight (kill to hand-back) and the flight
after the hand-back to the restarted L1 autopilot. Prints a markdown table (docs/soak.md, "Restarts").

  tools/restart-table.py [--kill-at-s 10,20,...] [--out DIR]"""
import argparse
import csv
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
INITIAL_DEPTH_M, TARGET_M = 20.0, 29.144  # the faults profile's dive: 30 ft from 20 m
PROFILE = """name: restart-{t:g}
initial_depth_m: {h0}
disturbance: {{scale: 1, seed: 41}}
commands:
  sequence:
    - {{at_s: 0, depth_m: {target}}}
faults:
  events:
    - {{at_s: {t:g}, action: kill, target: dive-autopilot, for_s: {down:g}}}
"""
NOMINAL = "0"  # dive::supervision::Mode::Nominal on the wire (idl/dive.idl)


def phases(run_dir, t0_s, kill_s):
    """(peak beyond target under the backup, peak after the hand-back, depth at the hand-back), metres."""
    rec = os.path.join(run_dir, "recording")
    with open(os.path.join(rec, "vehicle_state.csv")) as f:
        # The writers' stamps (this host's wall clock), not the recorder's drain times: see
        # tools/dive/recording.py fault_times_from_recording.
        states = [(int(r["stamp_ns"]), float(r["sim_time_s"]), float(r["depth_m"])) for r in csv.DictReader(f)]
    with open(os.path.join(rec, "supervisor_event.csv")) as f:
        events = [(int(r["stamp_ns"]), r["mode"]) for r in csv.DictReader(f)]
    kill_sim = t0_s + kill_s
    kill_ns = next(ns for ns, t, _ in states if t >= kill_sim)
    handback_ns = next((ns for ns, mode in events if ns > kill_ns and mode == NOMINAL), None)
    backup = [h for ns, t, h in states if t >= kill_sim and (handback_ns is None or ns < handback_ns)]
    after = [h for ns, t, h in states if handback_ns is not None and ns >= handback_ns]
    at_handback = after[0] if after else float("nan")
    return max(backup) - TARGET_M, (max(after) - TARGET_M) if after else float("nan"), at_handback


def soak(profile_path, a):
    """(verdict, run folder) of one sequenced soak; its output goes to a file (its services inherit it)."""
    log_path = profile_path + ".log"
    with open(log_path, "w") as log:
        code = subprocess.call([os.path.join(ROOT, "tools", "dive-soak"), "run", profile_path, "--sequenced",
                                "--no-plots", "--duration-s", str(a.duration_s), "--out", a.out],
                               stdout=log, stderr=subprocess.STDOUT)
    with open(log_path) as log:
        lines = log.read().strip().splitlines()
    last = lines[-1].split() if lines else []
    if code not in (0, 1) or len(last) < 2 or last[0] not in ("PASS", "FAIL"):
        sys.exit(f"restart-table: dive-soak exited {code} for {profile_path} (log: {log_path})")
    return last[0], last[-1]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--kill-at-s", default="10,20,30,40,50,60,70,80,90,100",
                    help="seconds after the command (comma-separated)")
    ap.add_argument("--down-s", type=float, default=20.0, help="how long the autopilot stays dead")
    ap.add_argument("--duration-s", type=float, default=400.0)
    ap.add_argument("--out", default=tempfile.mkdtemp(prefix="restart-table-"))
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    t0_s = 20.0  # dive-soak --t0-s default: profile times count from the hand-over
    print("| kill at (s after command) | peak beyond target, backup (m) | depth at hand-back (m) | "
          "peak beyond target after hand-back (m) | hand-back adds (m) | verdict |")
    print("|---|---|---|---|---|---|")
    worst = 0.0
    for t in (float(x) for x in a.kill_at_s.split(",")):
        path = os.path.join(a.out, f"restart-{t:g}.yaml")
        with open(path, "w") as f:
            f.write(PROFILE.format(t=t, h0=INITIAL_DEPTH_M, target=TARGET_M, down=a.down_s))
        verdict, run_dir = soak(path, a)
        backup_m, after_m, handback_depth = phases(run_dir, t0_s, t)
        adds = max(0.0, after_m - max(0.0, backup_m))  # beyond the target, past what the backup reached
        worst = max(worst, backup_m, after_m)
        print(f"| {t:g} | {backup_m:+.3f} | {handback_depth:.3f} | {after_m:+.3f} | {adds:.3f} | {verdict} |", flush=True)
    print(f"\nworst peak beyond the target: {worst:+.3f} m")


if __name__ == "__main__":
    main()
