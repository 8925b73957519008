#!/usr/bin/env python3
"""One dive-watchdog for a fleet (issue 12): three vehicles, each with its own dive-plant (realtime, 50 Hz,
x1) and its own dive-autopilot, and ONE dive-watchdog serving all three (--vehicles). Each vehicle gets its
own depth command; the autopilot of one is killed (SIGKILL). That vehicle goes BACKUP within the status
deadline (config/watchdog.yaml: 0.25 s) plus one plant period and the loop's margin (as
watchdog_test.py), and the other two stay NOMINAL, with no SupervisorEvent other than their start-up
ones, for 10 s after, their plants still following their own autopilots. A new autopilot for the killed
one then gets its vehicle's mission again and earns the planes back (RECOVERED), the others still untouched."""
import json
import os
import signal
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from dive.harness import Services, argument_parser, run_case, service_env, wait_until  # noqa: E402

VEHICLES = ("sub1", "sub2", "sub3")
VICTIM = "sub2"
TARGETS_M = {"sub1": 2.0, "sub2": 3.0, "sub3": 4.0}  # distinct: each acknowledgement names its own vehicle
DEADLINE_S, PERIOD_WALL_S = 0.25, 0.02  # status deadline; plant period at 50 Hz x1
DETECTION_BOUND_S = DEADLINE_S + PERIOD_WALL_S + 0.02
QUIET_AFTER_S = 10.0
RECOVERY_S = 10.0  # config/watchdog.yaml recovery_s: vehicle time, = wall time at x1
# Start-up: discovery, then recovery_s = 10 s of healthy autopilot before the first NOMINAL.
STARTUP_TIMEOUT_S = 60
MODE_LINE = r"\[{vid}\] mode (\w+) \((\w+)\): (.*)$"


def mode_lines(watchdog_log, vid):
    return [(m.group(1), m.group(2), m.group(3)) for m in watchdog_log.find(MODE_LINE.format(vid=vid))]


def wait_mode_line(watchdog_log, vid, mode, after, timeout):
    """The first log line of vehicle `vid` entering `mode` after the first `after` mode lines of it."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        lines = mode_lines(watchdog_log, vid)[after:]
        hit = next(((i + after, line) for i, line in enumerate(lines) if line[0] == mode), None)
        if hit:
            return hit
        watchdog_log.wait_for(MODE_LINE.format(vid=vid), 0.5)  # wakes on any new line of the watchdog
    raise AssertionError(f"{vid}: no mode {mode} within {timeout} s; its mode lines: {mode_lines(watchdog_log, vid)}")


def one_watchdog_three_vehicles(a):
    env = service_env(a.config, loopback=True)
    per_vehicle = {vid: Services(a.bin_dir, env) for vid in VEHICLES}
    watchdog = Services(a.bin_dir, env)
    try:
        for vid, s in per_vehicle.items():
            s.start("dive-plant", ["--vehicle", vid, "--mode", "realtime", "--time-multiplier", "1"], log_suffix=f"-{vid}")
            s.start("dive-autopilot", ["--vehicle", vid], log_suffix=f"-{vid}")
        watchdog.start("dive-watchdog", ["--vehicles", ",".join(VEHICLES)], capture=True)
        log = watchdog.logs["dive-watchdog"]
        nominal_at = {vid: wait_mode_line(log, vid, "NOMINAL", 0, STARTUP_TIMEOUT_S)[0] for vid in VEHICLES}
        print(f"all NOMINAL: {nominal_at}")

        # Each vehicle its own depth: its autopilot accepts it and the watchdog learns it for that vehicle alone.
        for vid, s in per_vehicle.items():
            r = s.divectl("--vehicle", vid, "depth", str(TARGETS_M[vid]))
            assert r.returncode == 0, (vid, r.stdout, r.stderr)
        for vid in VEHICLES:
            m = log.wait_for(rf"\[{vid}\] mission from the autopilot's acknowledgement: request \d+ "
                             rf"\(target {TARGETS_M[vid]:.2f} m\)", 30)
            assert m, f"{vid}: the watchdog never learned its mission of {TARGETS_M[vid]} m"
        for vid in VEHICLES:
            lines = mode_lines(log, vid)
            assert lines[-1][0] == "NOMINAL" and len(lines) == nominal_at[vid] + 1, (vid, lines)
        others_before = {vid: len(mode_lines(log, vid)) for vid in VEHICLES if vid != VICTIM}

        fault_ns = time.time_ns()
        per_vehicle[VICTIM].signal("dive-autopilot", signal.SIGKILL)
        index, (mode, reason, detail) = wait_mode_line(log, VICTIM, "BACKUP", len(mode_lines(log, VICTIM)), 10)
        assert reason in ("COMMAND_DEADLINE", "LIVELINESS_LOST"), (reason, detail)
        ev = wait_until(f"{VICTIM}'s BACKUP event", lambda: backup_event(per_vehicle[VICTIM], VICTIM), 30)
        detection_s = (ev["since_ns"] - fault_ns) * 1e-9
        print(f"{VICTIM}: autopilot killed -> BACKUP in {detection_s:.3f} s ({ev['reason']}: {ev['detail']})")
        assert detection_s <= DETECTION_BOUND_S, detection_s

        # The other two: untouched for QUIET_AFTER_S (an observation window, not a synchronisation).
        quiet_end = time.monotonic() + QUIET_AFTER_S
        while time.monotonic() < quiet_end:
            log.wait_for(r"\[(sub1|sub3)\] mode", quiet_end - time.monotonic())
            for vid, n in others_before.items():
                assert len(mode_lines(log, vid)) == n, f"{vid} changed mode: {mode_lines(log, vid)[n:]}"
        watchdog.assert_alive("after the quiet window")
        for vid, s in per_vehicle.items():
            if vid != VICTIM:
                s.assert_alive("after the quiet window")
            st = status(s, vid)
            source = (st.get("plant_status") or {}).get("command_source")
            print(f"{vid}: mode {st['watchdog']['mode']} ({st['watchdog']['reason']}), plant follows {source}")
            if vid == VICTIM:
                assert st["watchdog"]["mode"] == "BACKUP", st["watchdog"]
                assert source == "backup", source
            else:
                assert st["watchdog"]["mode"] == "NOMINAL", st["watchdog"]
                assert source not in (None, "backup", "safe"), source
        for vid, n in others_before.items():
            assert len(mode_lines(log, vid)) == n, f"{vid} changed mode: {mode_lines(log, vid)[n:]}"

        # A new autopilot for the victim: its status instance is alive again (a liveliness that stayed lost
        # would block the recovery), it gets its vehicle's mission again, and earns the planes back.
        restart_ns = time.time_ns()
        per_vehicle[VICTIM].start("dive-autopilot", ["--vehicle", VICTIM], log_suffix=f"-{VICTIM}")
        assert log.wait_for(rf"\[{VICTIM}\] autopilot reports no mission: re-sending request \d+ "
                            rf"\(target {TARGETS_M[VICTIM]:.2f} m\)", 30), f"{VICTIM}: mission not re-sent"
        _, (mode, reason, detail) = wait_mode_line(log, VICTIM, "NOMINAL", index + 1, 60)
        assert reason == "RECOVERED", (reason, detail)
        back_s = (time.time_ns() - restart_ns) * 1e-9
        print(f"{VICTIM}: new autopilot -> NOMINAL within {back_s:.1f} s ({reason}: {detail})")
        assert back_s >= RECOVERY_S, "recovery must wait for the autopilot to be healthy for recovery_s"
        for vid, n in others_before.items():
            assert len(mode_lines(log, vid)) == n, f"{vid} changed mode: {mode_lines(log, vid)[n:]}"
    finally:
        watchdog.stop()
        for s in per_vehicle.values():
            s.stop()


def status(services, vid):
    """`divectl status --json` of vehicle `vid` (its plant status and its watchdog event), or {}."""
    r = services.divectl("--vehicle", vid, "status", "--json", timeout=60)
    return json.loads(r.stdout) if r.stdout.strip() else {}


def backup_event(services, vid):
    ev = status(services, vid).get("watchdog")
    return ev if ev and ev["mode"] == "BACKUP" else None


CASES = [one_watchdog_three_vehicles]

if __name__ == "__main__":
    sys.exit(run_case(argument_parser(CASES).parse_args(), CASES))
