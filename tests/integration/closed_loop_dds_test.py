#!/usr/bin/env python3
"""Integration tests: the real dive-plant and dive-autopilot processes on loopback DDS, driven by divectl.

Each case uses its own DDS domain (an id locked by tools/dds_domain.py) so parallel runs do not meet, on the
loopback interface only. Nothing sleeps for synchronisation: every wait is a process exit with a
timeout, a repeated divectl query with a deadline, or a condition variable on a process's log.
Paper targets (Table 3, h* = 10 ft, au = 1.6): Ts 120.2985 s, max bow 9.6232 deg, max stern 1.2490 deg.
"""
import argparse
import json
import os
import re
import subprocess
import sys
import threading
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from dds_domain import claim_domain  # noqa: E402

DOMAIN = claim_domain()  # one per test process, held until it exits
PAPER_TS, PAPER_BOW, PAPER_STERN = 120.2985, 9.6232, 1.2490


def case_env(args):
    """Environment of every process of one case: a test-unique domain, the shipped Cyclone
    configuration pinned to the loopback interface (no test traffic leaves the host)."""
    return dict(os.environ, DIVE_DOMAIN=str(DOMAIN), DIVE_CONFIG=args.config,
                CYCLONEDDS_URI="file://" + os.path.join(args.config, "cyclonedds.xml"),
                DIVE_DDS_AUTODETERMINE="false", DIVE_DDS_INTERFACE="lo")


class LogWatcher:
    """Collects a process's output lines on a thread; wait_for() blocks on a condition variable
    until a line matches (or the process exits, or the timeout passes)."""

    def __init__(self, stream, name):
        self.lines, self.closed, self.name = [], False, name
        self.cond = threading.Condition()
        self.thread = threading.Thread(target=self._pump, args=(stream,), daemon=True)
        self.thread.start()

    def _pump(self, stream):
        for line in stream:
            sys.stdout.write(f"[{self.name}] {line}")
            with self.cond:
                self.lines.append(line.rstrip("\n"))
                self.cond.notify_all()
        with self.cond:
            self.closed = True
            self.cond.notify_all()

    def find(self, pattern):
        with self.cond:
            return [m for m in (re.search(pattern, l) for l in self.lines) if m]

    def wait_for(self, pattern, timeout):
        rx = re.compile(pattern)
        with self.cond:
            self.cond.wait_for(lambda: self.closed or any(rx.search(l) for l in self.lines), timeout)
            return next((m for m in (rx.search(l) for l in self.lines) if m), None)

    def join(self, timeout):
        self.thread.join(timeout)


class System:
    def __init__(self, args, plant_args, autopilot=True, capture_plant=False):
        self.bin, self.config = args.bin_dir, args.config
        self.raw_publisher = getattr(args, "raw_publisher", None)
        self.env = case_env(args)
        out = dict(stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True) if capture_plant else {}
        self.procs = [subprocess.Popen([self.exe("dive-plant")] + plant_args, env=self.env, **out)]
        # spdlog writes to stdout, Cyclone to stderr: the plant's log is both, merged.
        self.plant_log = LogWatcher(self.procs[0].stdout, "dive-plant") if capture_plant else None
        if autopilot:
            self.procs.append(subprocess.Popen([self.exe("dive-autopilot")], env=self.env))

    def exe(self, name):
        return os.path.join(self.bin, name, name)

    def divectl(self, *argv, timeout=240):
        return subprocess.run([self.exe("divectl"), *argv], env=self.env, capture_output=True, text=True,
                              timeout=timeout)

    def raw(self, *argv, timeout=60):
        assert self.raw_publisher, "--raw-publisher is required for this case"
        r = subprocess.run([self.raw_publisher, *argv], env=self.env, capture_output=True, text=True,
                           timeout=timeout)
        print(f"raw_publisher {' '.join(argv)} -> rc {r.returncode}: {r.stdout.strip()} {r.stderr.strip()}")
        return r

    def state(self):
        """One VehicleState (divectl watch --once --json), as a dict."""
        r = self.divectl("watch", "--once", "--json", timeout=60)
        assert r.returncode == 0, (r.returncode, r.stderr)
        return json.loads(r.stdout.strip().splitlines()[-1])

    def status(self):
        r = self.divectl("status", "--json", timeout=60)
        return r.returncode, (json.loads(r.stdout) if r.stdout.strip() else None)

    def close(self):
        for p in self.procs:
            p.terminate()
        for p in self.procs:
            try:
                assert p.wait(timeout=10) == 0, f"{p.args[0]} exited with {p.returncode}"
            except subprocess.TimeoutExpired:
                p.kill()
                raise
        if self.plant_log:
            self.plant_log.join(10)


def expect_table3(result, stern_tolerance=0.02):
    assert result.returncode == 0, f"divectl rc {result.returncode}: {result.stderr}"
    m = json.loads(result.stdout.strip().splitlines()[-1])
    print(json.dumps(m))
    assert m["settled"]
    assert abs(m["settling_time_s"] - PAPER_TS) <= 0.005 * PAPER_TS, m
    assert abs(m["max_bow_deg"] - PAPER_BOW) <= 0.02 * PAPER_BOW, m
    assert abs(m["max_stern_deg"] - PAPER_STERN) <= stern_tolerance * PAPER_STERN, m


def lockstep_table3(args):
    s = System(args, ["--mode", "lockstep"])
    try:
        expect_table3(s.divectl("depth", "10", "--unit", "ft", "--wait", "--json", "--timeout-s", "200"))
        # The plant never moved because of bad requests: they are refused before publication.
        for bad in (["nan"], ["inf"], ["-5"], ["1000"], ["10", "--unit", "yards"]):
            r = s.divectl("depth", *bad)
            assert r.returncode == 2, (bad, r.returncode, r.stderr)
        st = json.loads(s.divectl("status", "--json").stdout)
        assert st["autopilot"]["healthy"] and st["autopilot"]["references_rejected"] == 0, st
    finally:
        s.close()


def realtime_converges(args):
    # Realtime pacing at 50 Hz with a 5x time multiplier (a 4 ms wall period): 140 simulated s in
    # about 30 wall s. Under load a period can overrun and the plant then applies the previous
    # command for one step, which shows in the small stern peak (1.25 deg): 10 % allowed there.
    s = System(args, ["--mode", "realtime", "--rate-hz", "50", "--time-multiplier", "5"])
    try:
        expect_table3(s.divectl("depth", "10", "--unit", "ft", "--wait", "--json", "--timeout-s", "120"),
                      stern_tolerance=0.10)
    finally:
        s.close()


def divectl_exit_codes(args):
    env = case_env(args)
    exe = os.path.join(args.bin_dir, "divectl", "divectl")
    run = lambda *a: subprocess.run([exe, *a], env=env, capture_output=True, text=True, timeout=60)
    assert run("--help").returncode == 0
    assert run().returncode == 2
    assert run("depth").returncode == 2
    assert run("depth", "abc").returncode == 2
    assert run("depth", "10", "--bogus").returncode == 2
    r = run("depth", "10")  # nobody listening on this domain
    assert r.returncode == 3, (r.returncode, r.stderr)
    assert "no autopilot" in r.stderr


# Issue 3: every rejected bad input, published straight onto the topics by raw_publisher (divectl
# refuses these before publishing), is counted and named, and the plant never moves because of it.
BAD_REFERENCES = [  # (target m, stamp age s, pattern the autopilot's last_reject_reason must match)
    ("nan", 0, r"not finite"),
    ("inf", 0, r"not finite"),
    ("-inf", 0, r"not finite"),
    ("-5", 0, r"-5(\.0+)? m outside"),
    ("1000", 0, r"1000(\.0+)? m outside"),  # services.yaml: max_depth_m 300
    ("10", 3600, r"stale .*\b36\d\d(\.\d+)? s"),  # a valid depth, stamped an hour ago
]
AT_REST_M = 1e-9


def wait_until(what, probe, timeout):
    """Calls probe() until it returns something truthy or `timeout` s pass; each probe is a
    divectl run, which itself waits for discovery and data, so there is no sleep here."""
    deadline, last = time.monotonic() + timeout, None
    while time.monotonic() < deadline:
        last = probe()
        if last:
            return last
    raise AssertionError(f"timed out after {timeout} s waiting for {what} (last: {last})")


def rejects_bad_references(args):
    # Lockstep: the plant advances as fast as the autopilot answers, with no disturbance. The
    # autopilot holds the first measured depth (0 m) until it accepts a reference, so any accepted
    # bad reference would show as a dive.
    s = System(args, ["--mode", "lockstep"])
    try:
        def rejected_at_least(n):  # or a reference was accepted: then fail at once, not on a timeout
            rc, st = s.status()
            ap = st["autopilot"] if rc == 0 else None
            return st if ap and (ap["references_rejected"] >= n or abs(ap["reference_depth_m"]) > AT_REST_M) else None

        st = wait_until("an autopilot status", lambda: rejected_at_least(0), 60)
        assert st["autopilot"]["references_rejected"] == 0, st
        first_step = s.state()["step"]
        for i, (target, age_s, reason) in enumerate(BAD_REFERENCES, start=1):
            argv = ["--stale-s", str(age_s), "--", target]  # "--": "-5" is the target, not an option
            r = s.raw("reference", *argv)
            assert r.returncode == 0, (argv, r.returncode, r.stderr)
            ap = wait_until(f"reject #{i} ({argv})", lambda: rejected_at_least(i), 60)["autopilot"]
            print(f"{argv}: rejected {ap['references_rejected']}, reason '{ap['last_reject_reason']}'")
            assert ap["references_rejected"] == i, (argv, ap)
            assert re.search(reason, ap["last_reject_reason"]), (argv, reason, ap["last_reject_reason"])
            assert ap["healthy"], ap
            assert abs(ap["reference_depth_m"]) <= AT_REST_M, (argv, ap)
            v = s.state()
            assert abs(v["depth_m"]) <= AT_REST_M, (argv, v)
        v = s.state()
        assert v["step"] > first_step, ("the loop did not run", first_step, v)
        print(f"depth {v['depth_m']:.3e} m after {v['step']} lockstep steps and {len(BAD_REFERENCES)} rejects")
        # Positive control: the same path with a valid reference does move the vehicle.
        r = s.raw("reference", "--", "10")
        assert r.returncode == 0, (r.returncode, r.stderr)

        def dived():
            v = s.state()
            return v if v["depth_m"] > 0.01 else None

        v = wait_until("a dive after a valid reference", dived, 60)
        rc, st = s.status()
        assert rc == 0 and st["autopilot"]["references_rejected"] == len(BAD_REFERENCES), st
        print(f"valid reference accepted: depth {v['depth_m']:.3f} m at step {v['step']}")
    finally:
        s.close()


BAD_COMMANDS = [  # (bow, stern) in rad, each sent 3 times with source_id "fuzz" at the current plant step
    ("nan", "0"),
    ("0", "inf"),
    ("-inf", "nan"),
]


def plant_rejects_nonfinite_commands(args):
    # Realtime plant alone (no autopilot), so only raw_publisher's commands reach it: it has had
    # no valid command ever, holds the safe planes (0 deg) and must stay exactly at rest.
    s = System(args, ["--mode", "realtime"], autopilot=False, capture_plant=True)
    try:
        v0 = s.state()
        assert (v0["depth_m"], v0["pitch_deg"], v0["bow_deg"], v0["stern_deg"]) == (0.0, 0.0, 0.0, 0.0), v0
        per_kind = 3
        for bow, stern in BAD_COMMANDS:
            r = s.raw("command", "--bow", bow, "--stern", stern, "--count", str(per_kind), "--source-id", "fuzz")
            assert r.returncode == 0, (bow, stern, r.returncode, r.stderr)
        total = per_kind * len(BAD_COMMANDS)
        m = s.plant_log.wait_for(rf"rejected non-finite command from 'fuzz' \(seq \d+\), {total} so far", 30)
        assert m, f"plant did not log {total} rejected commands"
        assert len(s.plant_log.find(r"rejected non-finite command from 'fuzz'")) == total
        v = s.state()
        print(f"after {total} rejected commands: {json.dumps(v)}")
        assert v["step"] > v0["step"], (v0, v)
        for key in ("depth_m", "pitch_deg", "heave_velocity_mps", "depth_rate_mps", "pitch_rate_degps",
                    "bow_deg", "stern_deg"):
            assert v[key] == 0.0, (key, v)
        # Positive control: a finite command on the same path does move the vehicle.
        r = s.raw("command", "--bow", "0.05", "--stern", "0", "--count", "10", "--source-id", "fuzz")
        assert r.returncode == 0, (r.returncode, r.stderr)
        assert s.plant_log.wait_for(r"commands from 'fuzz' resumed", 30), "valid command not taken"

        def moved():
            v = s.state()
            return v if v["depth_m"] != 0.0 or v["pitch_deg"] != 0.0 else None

        print(f"after a valid command: {json.dumps(wait_until('the vehicle to move', moved, 60))}")
    finally:
        s.close()
    m = s.plant_log.find(r"stopped after (\d+) steps .* (\d+) rejected commands")
    assert m and int(m[-1].group(2)) == total, [x.group(0) for x in m]


CASES = ["lockstep_table3", "realtime_converges", "divectl_exit_codes", "rejects_bad_references",
         "plant_rejects_nonfinite_commands"]

if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("case", choices=CASES)
    ap.add_argument("--bin-dir", required=True)
    ap.add_argument("--config", required=True)
    ap.add_argument("--raw-publisher", help="tests/integration raw_publisher executable (malformed-input cases)")
    a = ap.parse_args()
    globals()[a.case](a)
    print(f"{a.case}: passed")
    sys.exit(0)
