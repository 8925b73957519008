#!/usr/bin/env python3
"""Every service restartable (issue 9): for each of plant, autopilot, watchdog and recorder, `kill -9`
then restart, and SIGSTOP then SIGCONT, in realtime and in lockstep. One case = one cell:

  restart_test.py CELL --bin-dir B --config C      CELL = <service>-<kill|pause>-<realtime|lockstep>

Expected outcome of each cell (what a user sees in `divectl watch`):

| service   | kill -9, restart                                     | SIGSTOP, SIGCONT                               |
|-----------|------------------------------------------------------|------------------------------------------------|
| plant     | new vehicle time: TIME_RESET -> BACKUP (backup flies  | no state for state_timeout_s: SAFE, the safe   |
|           | the new vehicle), NOMINAL after recovery_s            | command held; states back: BACKUP, NOMINAL     |
| autopilot | BACKUP (liveliness/deadline); the mission re-sent to  | BACKUP (deadline); NOMINAL after recovery_s    |
|           | the new autopilot; NOMINAL after recovery_s           |                                                |
| watchdog  | the autopilot keeps the planes; the new watchdog      | the autopilot keeps the planes; no fallback    |
|           | starts in BACKUP, hands back after recovery_s         | when it thaws                                  |
| recorder  | the vehicle never notices: NOMINAL throughout         | NOMINAL throughout (the plant may count state  |
|           |                                                       | write timeouts while the recorder is stopped)  |

In every cell: afterwards a new `divectl depth N --wait` settles; the watchdog ends NOMINAL; and at no
moment does the mode the watchdog reports disagree with the command source the plant applies (NOMINAL:
"l1", BACKUP: "backup", SAFE: "safe"), beyond a take-over grace after a change of either. Waits are
conditions with timeouts, never fixed sleeps (a pause lasts until a condition on the vehicle's time)."""
import os
import signal
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from dive.harness import Vehicle, argument_parser  # noqa: E402

MULTIPLIER = 5           # realtime cells: simulated s per wall s
# A take-over reaches the plant within the status deadline (0.25 s) plus one command lease (0.5 s);
# the mode event and the plant's source change each travel separately: one second of wall time.
GRACE_S = 1.0
SOURCE_OF_MODE = {"NOMINAL": {"l1"}, "BACKUP": {"backup"}, "SAFE": {"safe"}}
PAUSE_WALL_S = {"dive-plant": 3.0}  # beyond state_timeout_s (2 s): the plant's pause must reach SAFE
DEFAULT_PAUSE_WALL_S = 1.5          # beyond the status deadline and the command lease


def wall_wait(v, seconds, what):
    """Waits `seconds` of wall time while the vehicle runs, as a condition on the watch samples' clock
    (or on the clock alone when the vehicle is silent, as with a paused plant)."""
    end = time.monotonic() + seconds
    with v.cond:
        while time.monotonic() < end:
            v.cond.wait(end - time.monotonic())
    return what


def consistency_violations(samples):
    """Samples where the reported mode and the applied source disagree outside the grace after a change."""
    bad, last_mode, last_source, mode_since, source_since = [], None, None, 0, 0
    for wall_ns, s in samples:
        mode, source = s.get("mode"), s.get("command_source")
        if mode != last_mode:
            last_mode, mode_since = mode, wall_ns
        if source != last_source:
            last_source, source_since = source, wall_ns
        if mode not in SOURCE_OF_MODE or source in (None, "-", ""):
            continue  # not known yet (first samples)
        settled = min(wall_ns - mode_since, wall_ns - source_since) > GRACE_S * 1e9
        if settled and source not in SOURCE_OF_MODE[mode]:
            bad.append((wall_ns, mode, source, s.get("sim_time_s")))
    return bad


def modes_seen(v, t0_ns):
    out = []
    for s in v.samples_between(t0_ns, time.time_ns()):
        if not out or out[-1] != s.get("mode"):
            out.append(s.get("mode"))
    return out


def run_cell(a):
    service, fault, clock = a.cell.split("-")
    service = "dive-record" if service == "recorder" else "dive-" + service
    rec = tempfile.mkdtemp(prefix="restart-rec-")
    v = Vehicle(a.bin_dir, a.config, multiplier=MULTIPLIER, mode=clock, recorder_dir=rec)
    try:
        v.wait_mode("NOMINAL", 90)
        v.fly_to(4, 150, "first manoeuvre")
        v.wait_for(lambda s: s.get("command_source") == "l1", 10, "plant follows l1")
        t_fault = time.time_ns()
        args = {"dive-plant": v.plant_args, "dive-record": v.recorder_args}.get(service, [])
        if fault == "kill":
            v.signal(service, signal.SIGKILL)
            v.procs[service].wait(timeout=10)
            v.start(service, args)
        else:
            v.signal(service, signal.SIGSTOP)
            wall_wait(v, PAUSE_WALL_S.get(service, DEFAULT_PAUSE_WALL_S), "pause")
            v.signal(service, signal.SIGCONT)
        healed_ns = time.time_ns()
        expect_fallback = {("dive-plant", "kill"), ("dive-plant", "pause"), ("dive-autopilot", "kill"),
                           ("dive-autopilot", "pause"), ("dive-watchdog", "kill")}
        fresh = lambda s: s["stamp_ns"] > healed_ns  # a state the plant published after the heal
        if (service, fault) in expect_fallback:
            # The fallback may already be on (a paused autopilot is caught during its pause) or still to
            # come (a restarted watchdog starts in BACKUP): any non-NOMINAL sample since the fault.
            if all(s.get("mode") == "NOMINAL" for s in v.samples_between(t_fault, time.time_ns())):
                v.wait_for(lambda s: s.get("mode") != "NOMINAL", 60, "the fallback")
        # Recovery, then a new manoeuvre that must settle in the usual time.
        v.wait_for(lambda s: fresh(s) and s.get("mode") == "NOMINAL" and s.get("command_source") == "l1", 120,
                   "NOMINAL with the plant following l1 again")
        seen = modes_seen(v, t_fault)
        print(f"{a.cell}: modes after the fault {seen}")
        r = v.fly_to(8, 200, "manoeuvre after the fault")
        print(f"{a.cell}: depth 8 -> {r.stdout.strip()}")
        final = v.status()
        assert final["watchdog"]["mode"] == "NOMINAL", final["watchdog"]
        if (service, fault) in expect_fallback:
            assert "BACKUP" in seen, f"expected a fallback, saw {seen}"
        if (service, fault) == ("dive-plant", "pause") and clock == "realtime":
            assert "SAFE" in seen, f"a paused plant must reach SAFE, saw {seen}"
        if service == "dive-record" or (service, fault) == ("dive-watchdog", "pause"):
            assert seen == ["NOMINAL"], f"{service} {fault} must not disturb the vehicle, saw {seen}"
        bad = consistency_violations(v.samples)
        print(f"{a.cell}: {len(v.samples)} samples, {len(bad)} mode/source disagreements")
        assert not bad, f"mode and applied source disagree: {bad[:5]}"
    finally:
        v.close()
    for name, log in v.logs.items():
        if os.path.exists(log):
            crashes = [l for l in open(log, errors="replace") if "terminate called" in l or "Segmentation" in l]
            assert not crashes, f"{name}: {crashes[:3]}"
    print(f"{a.cell}: PASS")


if __name__ == "__main__":
    p = argument_parser()
    p.add_argument("cell")
    sys.exit(run_cell(p.parse_args()))
