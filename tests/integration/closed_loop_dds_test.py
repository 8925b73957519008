#!/usr/bin/env python3
"""Integration tests: the real dive-plant and dive-autopilot processes on loopback DDS, driven by divectl.

Each case uses its own DDS domain (an id locked by tools/dive/domain.py) so parallel runs do not meet, on the
loopback interface only. Nothing sleeps for synchronisation: every wait is a process exit with a
timeout, a repeated divectl query with a deadline, or a condition variable on a process's log.
Paper targets: Table 3 (h* = 10 ft, au = 1.6) from common/sim/paper_tables.hpp via tools/dive/paper.py.
"""
import json
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from dive import paper  # noqa: E402
from dive.domain import claim_domain  # noqa: E402
from dive.harness import Services, argument_parser, run_case, service_env, wait_until  # noqa: E402

DOMAIN = claim_domain()  # one per test process, held until it exits


def case_env(args):
    """Environment of every process of one case: a test-unique domain, the shipped Cyclone
    configuration pinned to the loopback interface (no test traffic leaves the host)."""
    return service_env(args.config, DOMAIN, loopback=True)


class System(Services):
    """dive-plant (its log captured with capture_plant) and, unless autopilot=False, dive-autopilot."""

    def __init__(self, args, plant_args, autopilot=True, capture_plant=False):
        super().__init__(args.bin_dir, case_env(args))
        self.config = args.config
        self.raw_publisher = getattr(args, "raw_publisher", None)
        self.start("dive-plant", plant_args, capture=capture_plant, inherit=not capture_plant)
        self.plant_log = self.logs["dive-plant"] if capture_plant else None
        if autopilot:
            self.start("dive-autopilot", inherit=True)

    def raw(self, *argv, timeout=60):
        assert self.raw_publisher, "--raw-publisher is required for this case"
        r = subprocess.run([self.raw_publisher, *argv], env=self.env, capture_output=True, text=True,
                           timeout=timeout)
        print(f"raw_publisher {' '.join(argv)} -> rc {r.returncode}: {r.stdout.strip()} {r.stderr.strip()}")
        return r

    def status(self):
        return self.status_with_rc()

    def close(self):
        self.stop(check=True)


def expect_table3(result, stern_tolerance=None):
    assert result.returncode == 0, f"divectl rc {result.returncode}: {result.stderr}"
    m = json.loads(result.stdout.strip().splitlines()[-1])
    print(json.dumps(m))
    assert m["settled"] and m["complete"], m
    # Every state and status of the manoeuvre was received (divectl exits 4 otherwise): the figures are
    # judged two-sided, a low one fails as a high one does.
    assert m["states_missed"] == 0 and m["ack_statuses_missed"] == 0, m
    tolerance = {"max_stern_deg": stern_tolerance} if stern_tolerance else None
    for key, got, want, dev, limit, ok in paper.table3_deviations(m, 10, tolerance):
        assert ok, f"{key}: {got} vs the paper's {want} (limit {limit * 100:.1f} %): {m}"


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
BAD_REFERENCES = [  # (target m, stamp options, pattern the autopilot's last_reject_reason must match)
    ("nan", [], r"not finite"),
    ("inf", [], r"not finite"),
    ("-inf", [], r"not finite"),
    ("-5", [], r"-5(\.0+)? m outside"),
    ("1000", [], r"1000(\.0+)? m outside"),  # services.yaml: max_depth_m 300
    ("10", ["--stale-s", "3600"], r"stale .*\b36\d\d(\.\d+)? s"),  # a valid depth, stamped an hour ago
    # A valid depth stamped an hour ahead of the autopilot's clock (services.yaml wire.max_clock_skew_s 1 s).
    ("10", ["--ahead-s", "3600"], r"stamp_ns is 3[56]\d\d(\.\d+)? s ahead of the receiver.s clock"),
]
AT_REST_M = 1e-9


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
        for i, (target, stamp_options, reason) in enumerate(BAD_REFERENCES, start=1):
            argv = [*stamp_options, "--", target]  # "--": "-5" is the target, not an option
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

        # One writer whose seq goes back: request 7001 (seq 5) is the mission, then 7002 from the same
        # writer with seq 4 is refused with its reason and the mission stays.
        rejects = len(BAD_REFERENCES)
        r = s.raw("reference", "--request-id", "7001", "--seq", "5", "--then-seq", "4", "--", "12")
        assert r.returncode == 0, (r.returncode, r.stderr)
        ap = wait_until("the seq going back refused", lambda: rejected_at_least(rejects + 1), 60)["autopilot"]
        assert ap["references_rejected"] == rejects + 1, ap
        assert re.search(r"seq 4 not above the writer's last 5", ap["last_reject_reason"]), ap
        assert ap["reference_request_id"] == 7001 and abs(ap["target_depth_m"] - 12) < 1e-9, ap
        # A new writer (another process) starting again at seq 1 is accepted.
        r = s.raw("reference", "--request-id", "7003", "--", "8")
        assert r.returncode == 0, (r.returncode, r.stderr)

        def took_new_writer():
            rc, st = s.status()
            return st["autopilot"] if rc == 0 and st["autopilot"]["reference_request_id"] == 7003 else None

        ap = wait_until("the new writer's seq 1 accepted", took_new_writer, 60)
        assert ap["references_rejected"] == rejects + 1 and abs(ap["target_depth_m"] - 8) < 1e-9, ap
        print(f"seq going back refused ('{ap['last_reject_reason']}'), a new writer from seq 1 accepted")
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


CASES = [lockstep_table3, realtime_converges, divectl_exit_codes, rejects_bad_references,
         plant_rejects_nonfinite_commands]

if __name__ == "__main__":
    p = argument_parser(CASES)
    p.add_argument("--raw-publisher", help="tests/integration raw_publisher executable (malformed-input cases)")
    sys.exit(run_case(p.parse_args(), CASES))
