#!/usr/bin/env python3
"""Failover bench (issue 4): kill -9 the autopilot N times mid-flight and measure
  detection  = watchdog's BACKUP event time - kill time
  takeover   = first plant step commanded by 'backup' - BACKUP event time
with the plant in real time at 50 Hz (20 ms period, time multiplier 1). Prints min/median/max.
Usage: tools/bench-failover.py [--kills 20] [--bin-dir build/default/services] [--config config] [--json]
--json: also one last line {"detection_ms": [...], "takeover_ms": [...]} for bench/run."""
import argparse
import json
import os
import signal
import statistics
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from dive.harness import Vehicle  # noqa: E402


def backup_took_over_ns(status, kill_ns):
    """Wall time (ns) at which the plant applied its first 'backup' command after kill_ns, from the
    plant's own PlantStatus (dive/plant_status: command source, and the stamp of its last change,
    published at once on every change). None if the plant is not on the backup since the kill."""
    ps = status.get("plant_status")
    if not ps or ps["command_source"] != "backup" or ps["source_changed_ns"] < kill_ns:
        return None
    return ps["source_changed_ns"]


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--kills", type=int, default=20)
    p.add_argument("--bin-dir", default="build/default/services")
    p.add_argument("--config", default="config")
    p.add_argument("--json", action="store_true", help="end with one JSON line of the per-kill figures (ms)")
    a = p.parse_args()
    v = Vehicle(a.bin_dir, os.path.abspath(a.config), multiplier=1)
    detection, takeover = [], []
    try:
        for k in range(a.kills):
            nominal = v.wait_mode("NOMINAL", 60)[1]
            # Let the plant follow the autopilot's writer for a second before the kill.
            v.wait_for(lambda s: s["sim_time_s"] >= nominal["sim_time_s"] + 1.0, 10, "1 s of NOMINAL")
            kill_ns = time.time_ns()
            v.signal("dive-autopilot", signal.SIGKILL)
            v.procs["dive-autopilot"].wait(timeout=10)
            v.wait_mode("BACKUP", 10)
            st = v.status()
            ev = st["watchdog"]
            det = (ev["since_ns"] - kill_ns) * 1e-9
            # The plant may already follow the standby writer (ownership) before the BACKUP event.
            changed_ns = backup_took_over_ns(st, kill_ns)
            if changed_ns is None:
                print(f"kill {k + 1:2d}: the plant status does not show a take-over by 'backup': {st.get('plant_status')}")
            take = (changed_ns - ev["since_ns"]) * 1e-9 if changed_ns is not None else float("nan")
            detection.append(det)
            takeover.append(take)
            print(f"kill {k + 1:2d}: detection {det * 1e3:7.1f} ms, backup commanding {take * 1e3:+7.1f} ms after it",
                  flush=True)
            v.start("dive-autopilot")
            # Repeated faults latch BACKUP (max_auto_recoveries): the operator acknowledges each one.
            assert v.divectl("resume", timeout=30).returncode == 0
    finally:
        v.close()

    def row(name, xs, target):
        xs = [x * 1e3 for x in xs if x == x]
        print(f"{name:28s} {min(xs):8.1f} {statistics.median(xs):8.1f} {max(xs):8.1f}   {target}")

    print(f"\n{a.kills} kills, plant realtime 50 Hz (period 20 ms), status deadline 250 ms")
    print(f"{'':28s} {'min':>8s} {'median':>8s} {'max':>8s}   target (ms)")
    row("detection (ms)", detection, "<= 270 (deadline + 1 period)")
    row("backup commanding (ms)", takeover, "<= 40 (2 periods after detection)")
    if a.json:
        ms = lambda xs: [round(x * 1e3, 3) for x in xs if x == x]
        print(json.dumps({"kills": a.kills, "detection_ms": ms(detection), "takeover_ms": ms(takeover)}))


if __name__ == "__main__":
    main()
