#!/usr/bin/env python3
"""A fleet on one domain (issue 12): ten vehicles, realtime at 50 Hz, calm water. The plant and the watchdog
serve all ten in one process each, the autopilot serves nine in one process and the victim in its own. Each
vehicle gets its own depth command through `divectl --vehicle`. Killing the victim's autopilot must put the
victim, and only the victim, in BACKUP: its neighbours keep their L1 autopilot on the planes, see no mode
change, lose no sample on the reliable state and command topics and miss no plant deadline.

Thresholds: config/watchdog.yaml (status deadline 0.25 s) and config/services.yaml (plant 50 Hz); the
manoeuvre is 20 m -> 20 + 0.5 k m (k = 1..10), inside the calm-water envelope the calm matrix flies."""
import json
import os
import re
import signal
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from dive import config  # noqa: E402
from dive.fleet import Fleet, per_service_layout, vehicle_ids  # noqa: E402
from dive.harness import argument_parser, run_case, wait_until  # noqa: E402
from dive.machine_probe import MachineStallProbe, explained_by_stall  # noqa: E402

PERIOD_S = 1.0 / 50  # the plant's step at 50 Hz, realtime x1
START_DEPTH_M = 20.0


def modes(fleet, ids):
    summary = fleet.fleet_summary(2, ids)
    return {v: summary["vehicles"].get(v, {}).get("mode") for v in ids}, summary


OVERRUN = re.compile(r"overrun (\d+) at .*\(monotonic ([0-9.]+) s\): woke ([0-9.]+) ms after its deadline")


def overruns_logged(fleet):
    """The plant's own account of each overrun: {number: (CLOCK_MONOTONIC s, lateness s, the line)}."""
    with open(fleet.logs["plant"]) as log:
        return {int(m[1]): (float(m[2]), float(m[3]) * 1e-3, line.strip())
                for line in log if (m := OVERRUN.search(line))}


def overruns_of_the_code(fleet, first, last, probe):
    """Plant overruns first..last that no stall of the machine explains (MachineStallProbe): a period
    missed because the whole machine stalled is not a fault of one vehicle reaching its neighbours."""
    logged = overruns_logged(fleet)
    stalls = probe.stalls()
    unexplained = []
    for n in range(first, last + 1):
        if n not in logged:
            unexplained.append(f"overrun {n}: not logged")
            continue
        at_s, late_s, line = logged[n]
        stall = explained_by_stall(at_s, late_s, stalls, 2 * PERIOD_S) if probe.available() else None
        if stall:
            print(f"plant overrun {n} (woke {late_s * 1e3:.1f} ms late) explained by the machine: cyclictest at "
                  f"SCHED_FIFO 99 woke {stall[1] * 1e3:.1f} ms late at {stall[0]:.3f} s ({line})")
        else:
            unexplained.append(line)
    if not probe.available():
        print(f"machine stall probe unavailable ({probe.why_unavailable}): every overrun counts")
    return unexplained


def isolation_10(a):
    ids = vehicle_ids(10)
    victim, neighbours = ids[-1], ids[:-1]
    deadline_s = config.section("watchdog.yaml", "detectors", a.config)["status_deadline_s"]
    log_dir = os.environ.get("FLEET_LOG_DIR", f"/tmp/fleet-test-{os.getpid()}")
    os.makedirs(log_dir, exist_ok=True)
    fleet = Fleet(a.bin_dir, a.config, per_service_layout(ids, own_autopilot=[victim]),
                  plant_args=["--mode", "realtime", "--time-multiplier", "1", "--disturbance", "0",
                              "--initial-depth-m", str(START_DEPTH_M)], log_dir=log_dir)
    try:
        wait_until("every vehicle NOMINAL", lambda: all(m == "NOMINAL" for m in modes(fleet, ids)[0].values()), 90)
        targets = {v: START_DEPTH_M + 0.5 * (k + 1) for k, v in enumerate(ids)}
        for v, depth_m in targets.items():
            r = fleet.divectl_vehicle(v, "depth", str(depth_m), "--json")
            assert r.returncode == 0, f"divectl --vehicle {v} depth {depth_m}: exit {r.returncode} {r.stderr}"
        fleet.assert_alive("after the depth commands")
        before = fleet.fleet_summary(2, ids)
        watch_s = 30.0
        watch = fleet.start_fleet_watch(watch_s, ids)
        probe = MachineStallProbe(watch_s + 5, spike_us=PERIOD_S * 1e6 / 2)
        # Scenario time, not synchronisation: the fleet flies 10 s under the watch before the fault.
        time.sleep(10)
        kill_ns = time.time_ns()
        fleet.signal(f"autopilot-{victim}", signal.SIGKILL)
        fleet.procs.pop(f"autopilot-{victim}").wait(timeout=10)  # dead by design: not a service that died
        backup = wait_until(f"{victim} in BACKUP", lambda: (lambda st: st if st and st["watchdog"]["mode"] == "BACKUP"
                                                             else None)(fleet.status_for(victim)), 20)
        detection_s = (backup["watchdog"]["since_ns"] - kill_ns) * 1e-9
        print(f"{victim}: autopilot killed -> BACKUP in {detection_s:.3f} s ({backup['watchdog']['reason']}: "
              f"{backup['watchdog']['detail']})")
        assert detection_s <= deadline_s + 2 * PERIOD_S + 0.05, detection_s
        out, err = watch.communicate(timeout=watch_s + 60)
        assert watch.returncode == 0, f"divectl watch --fleet: exit {watch.returncode}: {err[-2000:]}"
        after = json.loads(out.strip().splitlines()[-1])
        fleet.assert_alive("after the watch")
        victim_row = after["vehicles"][victim]
        print(f"{victim}: {victim_row}")
        assert victim_row["mode"] == "BACKUP", victim_row
        assert victim_row["command_source"] == "backup", victim_row
        for v in neighbours:
            row = after["vehicles"][v]
            print(f"{v}: mode {row['mode']}, changes {len(row['mode_changes'])}, source {row['command_source']}, "
                  f"depth {row['depth_m']:.2f} m (target {targets[v]:.2f}), states {row['states']}, gaps "
                  f"{row['state_seq_gaps']}/{row['command_seq_gaps']}, overruns {row['plant_overruns']} "
                  f"(was {before['vehicles'][v]['plant_overruns']})")
            assert row["mode"] == "NOMINAL" and [c["mode"] for c in row["mode_changes"]] == ["NOMINAL"], row
            assert row["command_source"] == "l1", row
            assert row["state_seq_gaps"] == 0 and row["command_seq_gaps"] == 0, row
            # 30 s of wall time at 50 Hz, less a second for discovery of the watch.
            assert row["states"] >= (watch_s - 1) / PERIOD_S, row
        # One plant serves the ten: its overruns are the same count in every row.
        first, last = before["vehicles"][ids[0]]["plant_overruns"] + 1, after["vehicles"][ids[0]]["plant_overruns"]
        unexplained = overruns_of_the_code(fleet, first, last, probe)
        assert not unexplained, f"plant deadlines missed while the machine did not stall: {unexplained}"
    finally:
        fleet.stop(one_by_one=False)


if __name__ == "__main__":
    cases = [isolation_10]
    sys.exit(run_case(argument_parser(cases).parse_args(), cases))
