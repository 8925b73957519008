#!/usr/bin/env python3
"""Integration tests: the real dive-plant and dive-autopilot processes on loopback DDS, driven by divectl.

Each case uses its own DDS domain (derived from the pid) so parallel runs do not meet. Nothing
sleeps for synchronisation: every wait is a process exit with a timeout.
Paper targets (Table 3, h* = 10 ft, au = 1.6): Ts 120.2985 s, max bow 9.6232 deg, max stern 1.2490 deg.
"""
import argparse
import json
import os
import subprocess
import sys

PAPER_TS, PAPER_BOW, PAPER_STERN = 120.2985, 9.6232, 1.2490


class System:
    def __init__(self, args, plant_args):
        self.bin, self.config = args.bin_dir, args.config
        self.env = dict(os.environ, DIVE_DOMAIN=str(100 + os.getpid() % 120), DIVE_CONFIG=self.config,
                        CYCLONEDDS_URI="file://" + os.path.join(self.config, "cyclonedds.xml"))
        self.procs = [
            subprocess.Popen([self.exe("dive-plant")] + plant_args, env=self.env),
            subprocess.Popen([self.exe("dive-autopilot")], env=self.env),
        ]

    def exe(self, name):
        return os.path.join(self.bin, name, name)

    def divectl(self, *argv, timeout=240):
        return subprocess.run([self.exe("divectl"), *argv], env=self.env, capture_output=True, text=True,
                              timeout=timeout)

    def close(self):
        for p in self.procs:
            p.terminate()
        for p in self.procs:
            try:
                assert p.wait(timeout=10) == 0, f"{p.args[0]} exited with {p.returncode}"
            except subprocess.TimeoutExpired:
                p.kill()
                raise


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
    env = dict(os.environ, DIVE_DOMAIN=str(100 + os.getpid() % 120), DIVE_CONFIG=args.config)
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


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("case", choices=["lockstep_table3", "realtime_converges", "divectl_exit_codes"])
    ap.add_argument("--bin-dir", required=True)
    ap.add_argument("--config", required=True)
    a = ap.parse_args()
    globals()[a.case](a)
    print(f"{a.case}: passed")
    sys.exit(0)
