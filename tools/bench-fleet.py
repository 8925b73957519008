#!/usr/bin/env python3
"""Fleet bench (issue 12): N vehicles on one domain, realtime at 50 Hz, calm water, secured like users run
it. Prints one JSON object: CPU % of one core and RSS per process and in total, every vehicle's mode, and
the fleet's misses and losses from `divectl watch --fleet` (plant overruns, deadline take-overs, sequence
gaps on the reliable state and command topics). Not a timed test: it reports, and exits 0 unless
something could not be run.

  tools/bench-fleet.py --vehicles 50 --duration-s 600 --fault      # the issue's 10-minute run
  tools/bench-fleet.py --vehicles 10 --layout per-vehicle          # the one-process-per-vehicle design
  tools/bench-fleet.py --scaling 1,10,50 --duration-s 60           # cost against vehicles (markdown table)
  tools/bench-fleet.py --vehicles 50 --realtime ...                # with the services' real-time mode

--fault kills the last vehicle's autopilot (it runs in a process of its own) halfway through and reports
its take-over and its neighbours. Needs DIVE_KEYSTORE (tools/dive-keystore init DIR) or DIVE_INSECURE=1.
"""
import argparse
import json
import os
import signal
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__))))
from dive.fleet import Fleet, per_service_layout, per_vehicle_layout, vehicle_ids  # noqa: E402
from dive.harness import wait_until  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
START_DEPTH_M = 20.0
DEPTH_STEP_M = 0.25  # vehicle k is sent to 20 + 0.25 k m: every one flies a manoeuvre, all in calm water


def all_nominal(fleet, ids):
    summary = fleet.fleet_summary(2, ids)
    return all(summary["vehicles"].get(v, {}).get("mode") == "NOMINAL" for v in ids)


def run(args, n, layout_name, duration_s, fault):
    ids = vehicle_ids(n)
    victim = ids[-1] if fault else None
    layout = (per_vehicle_layout(ids) if layout_name == "per-vehicle"
              else per_service_layout(ids, own_autopilot=[victim] if victim else []))
    log_dir = tempfile.mkdtemp(prefix=f"bench-fleet-{n}-")
    t_start = time.monotonic()
    fleet = Fleet(args.bin_dir, args.config, layout, log_dir=log_dir,
                  extra_env={"DIVE_REALTIME": "1"} if args.realtime else None,
                  plant_args=["--mode", "realtime", "--time-multiplier", "1", "--rate-hz", str(args.rate_hz),
                              "--disturbance", "0", "--initial-depth-m", str(START_DEPTH_M)])
    try:
        wait_until("every vehicle NOMINAL", lambda: all_nominal(fleet, ids), 120 + 2 * n)
        start_up_s = time.monotonic() - t_start
        for k, v in enumerate(ids):
            r = fleet.divectl_vehicle(v, "depth", str(START_DEPTH_M + DEPTH_STEP_M * (k + 1)))
            assert r.returncode == 0, f"divectl --vehicle {v} depth: exit {r.returncode} {r.stderr}"
        before = fleet.fleet_summary(2, ids)
        watch = fleet.start_fleet_watch(duration_s, ids)
        usage_s = duration_s / 2 if fault else duration_s - 5
        usage = fleet.usage(min(usage_s, duration_s - 5))  # the measurement window, before any fault
        fault_report = None
        if fault:
            kill_ns = time.time_ns()
            fleet.signal(f"autopilot-{victim}", signal.SIGKILL)
            fleet.procs.pop(f"autopilot-{victim}").wait(timeout=10)
            st = wait_until(f"{victim} BACKUP", lambda: (lambda s: s if s and s["watchdog"]["mode"] == "BACKUP"
                                                        else None)(fleet.status_for(victim)), 30)
            fault_report = {"victim": victim, "detection_s": (st["watchdog"]["since_ns"] - kill_ns) * 1e-9,
                            "reason": st["watchdog"]["reason"]}
        out, err = watch.communicate(timeout=duration_s + 120)
        assert watch.returncode == 0, f"divectl watch --fleet: exit {watch.returncode}: {err[-2000:]}"
        after = json.loads(out.strip().splitlines()[-1])
        dead = [name for name, alive in fleet.alive().items() if not alive and name != f"autopilot-{victim}"]
    finally:
        fleet.stop()
    rows = after["vehicles"]
    neighbours = [v for v in ids if v != victim]
    report = {
        "vehicles": n, "layout": layout_name, "processes": len(layout), "rate_hz": args.rate_hz,
        "duration_s": duration_s, "usage_window_s": round(min(usage_s, duration_s - 5), 1),
        "start_up_s": round(start_up_s, 1), "secure": not os.environ.get("DIVE_INSECURE"),
        "realtime_mode": bool(args.realtime),
        "cpu_pct_of_core_total": round(sum(u["cpu_pct_of_core"] for u in usage.values()), 1),
        "rss_mib_total": round(sum(u["rss_mib"] for u in usage.values()), 1),
        "per_process": {k: {kk: round(vv, 2) for kk, vv in u.items()} for k, u in usage.items()},
        "missing_vehicles": [v for v in ids if v not in rows],
        "not_nominal": sorted(v for v in neighbours if rows.get(v, {}).get("mode") != "NOMINAL"),
        "mode_changes_of_neighbours": sum(len(rows.get(v, {}).get("mode_changes", [])) - 1 for v in neighbours),
        "plant_overruns_in_run": max((rows[v]["plant_overruns"] - before["vehicles"][v]["plant_overruns"]
                                      for v in ids if v in rows and v in before["vehicles"]), default=None),
        "state_seq_gaps": sum(rows.get(v, {}).get("state_seq_gaps", 0) for v in ids),
        "command_seq_gaps": sum(rows.get(v, {}).get("command_seq_gaps", 0) for v in neighbours),
        "states_per_vehicle_min": min((rows[v]["states"] for v in ids if v in rows), default=0),
        "dead_processes": dead, "fault": fault_report, "logs": log_dir,
    }
    if fault:
        report["victim_mode"] = rows.get(victim, {}).get("mode")
    return report


def scaling_table(reports):
    lines = ["| vehicles | layout | processes | CPU % of a core | per vehicle | RSS MiB | per vehicle | overruns | "
             "gaps (state/command) | neighbours not NOMINAL |", "|---|---|---|---|---|---|---|---|---|---|"]
    for r in reports:
        lines.append(f"| {r['vehicles']} | {r['layout']} | {r['processes']} | {r['cpu_pct_of_core_total']} | "
                     f"{r['cpu_pct_of_core_total'] / r['vehicles']:.2f} | {r['rss_mib_total']} | "
                     f"{r['rss_mib_total'] / r['vehicles']:.1f} | {r['plant_overruns_in_run']} | "
                     f"{r['state_seq_gaps']}/{r['command_seq_gaps']} | {len(r['not_nominal'])} |")
    return "\n".join(lines)


def bench_rows(reports):
    """bench/run's rows: per count and layout, CPU and RSS in total and per vehicle, misses and losses."""
    rows = []
    for r in reports:
        name = f"{r['vehicles']} vehicles, {r['layout']} ({r['processes']} processes)"
        rows += [{"metric": f"{name}: CPU % of a core", "values": [r["cpu_pct_of_core_total"]],
                  "reference": f"{r['cpu_pct_of_core_total'] / r['vehicles']:.2f} % per vehicle",
                  "target": "<= 100 % at 50" if r["vehicles"] == 50 else ""},
                 {"metric": f"{name}: RSS (MiB)", "values": [r["rss_mib_total"]],
                  "reference": f"{r['rss_mib_total'] / r['vehicles']:.1f} MiB per vehicle"},
                 {"metric": f"{name}: plant overruns in the run", "values": [r["plant_overruns_in_run"] or 0],
                  "target": "0", "digits": 0},
                 {"metric": f"{name}: lost state + command samples", "values": [r["state_seq_gaps"] + r["command_seq_gaps"]],
                  "target": "0", "digits": 0},
                 {"metric": f"{name}: vehicles not NOMINAL", "values": [len(r["not_nominal"])], "target": "0",
                  "digits": 0}]
    return rows


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--bin-dir", default=os.path.join(ROOT, "build", "default", "services"))
    p.add_argument("--config", default=os.path.join(ROOT, "config"))
    p.add_argument("--vehicles", type=int, default=10)
    p.add_argument("--layout", choices=("per-service", "per-vehicle"), default="per-service")
    p.add_argument("--duration-s", type=float, default=60.0)
    p.add_argument("--rate-hz", type=float, default=50.0)
    p.add_argument("--fault", action="store_true")
    p.add_argument("--realtime", action="store_true",
                   help="the services' real-time mode (DIVE_REALTIME=1: SCHED_FIFO, locked memory; docs/realtime.md)")
    p.add_argument("--scaling", help="comma-separated vehicle counts: one run each, then a markdown table")
    p.add_argument("--per-vehicle-up-to", type=int, default=10,
                   help="with --scaling, also run the per-vehicle layout for counts up to this")
    args = p.parse_args()
    if not (os.environ.get("DIVE_KEYSTORE") or os.environ.get("DIVE_INSECURE")):
        sys.exit("bench-fleet: set DIVE_KEYSTORE (tools/dive-keystore init DIR) or DIVE_INSECURE=1")
    if args.scaling:
        reports = []
        for n in (int(x) for x in args.scaling.split(",")):
            reports.append(run(args, n, "per-service", args.duration_s, False))
            print(json.dumps(reports[-1]), flush=True)
            if n <= args.per_vehicle_up_to:
                reports.append(run(args, n, "per-vehicle", args.duration_s, False))
                print(json.dumps(reports[-1]), flush=True)
        print(scaling_table(reports))
        print(json.dumps({"rows": bench_rows(reports)}))  # bench/run's fleet section reads this last line
        return 0
    print(json.dumps(run(args, args.vehicles, args.layout, args.duration_s, args.fault), indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
