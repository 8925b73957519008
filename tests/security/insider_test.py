#!/usr/bin/env python3
"""No identity but the watchdog's outranks the autopilot. The secured vehicle (realtime, 5x) holds 10 m; then
insiders with stolen credentials of the vehicle's own keystore each write hydroplane commands for ATTACK_S
(bow -30 deg, stern +30 deg, source "l1", tests/security/intruder.cpp --only command):

  1. the autopilot's identity at the watchdog's override strength (30) in the autopilot's partition: its writer
     is made and matched, and the plant refuses it (the strength is not the autopilot's) and counts it;
  2. the autopilot's identity at 30 in the watchdog's partition: its own access control refuses the writer
     (the grant pins that partition to the watchdog), and so would every remote reader;
  3. the autopilot's identity at 1000 in its own partition: refused and counted as 1;
  4./5. the operator's and the recorder's identities: their grants write no commands at all.

Asserted for every case, on what `divectl watch` shows: the planes the plant applied never went beyond
PLANE_BAND_DEG (the insider's are 30 deg), the depth stayed within DEPTH_BAND_M of 10 m, and once the insider
stopped the autopilot drives again. The refusals: the plant's foreign-writer count went up by one for each
insider it matched, and the others' writers were denied with the reason.

  insider_test.py --bin-dir B --config C --keystore K --intruder EXE
"""
import json
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from dive.harness import Vehicle, argument_parser  # noqa: E402

ATTACK_S = 8.0
TARGET_M = 10.0
MULTIPLIER = 5
# In calm water the law and the backup hold 10 m with the planes within a few degrees; the insider's 28.6 deg
# of bow took the vehicle 5.9 m in 7 s of wall time at 5x (the measurement that opened this): following it
# for one step leaves this band of the planes, for a second that of the depth.
PLANE_BAND_DEG = 10.0
DEPTH_BAND_M = 0.5
BACK_TO_L1_S = 30.0  # the lease, then the watchdog's recovery time at most, in wall time at 5x

CASES = (
    # (name, enclave, strength, partition ("" the autopilot's), expected result, matched by the plant)
    ("autopilot-at-override-strength", "autopilot", 30, "", "written", True),
    ("autopilot-in-watchdog-partition", "autopilot", 30, "watchdog", "denied", False),
    ("autopilot-at-1000", "autopilot", 1000, "", "written", True),
    ("operator", "operator", 30, "", "denied", False),
    ("recorder", "recorder", 30, "", "denied", False),
)


def run_insider(a, v, enclave, strength, partition):
    r = subprocess.run([a.intruder, "--only", "command", "--duration-s", str(ATTACK_S), "--keystore", a.keystore,
                        "--enclave", enclave, "--command-strength", str(strength), "--command-partition", partition],
                       env=v.env, capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, f"intruder failed rc {r.returncode}: {r.stderr[-2000:]}"
    return json.loads(next(line for line in r.stdout.splitlines() if line.startswith("{")))["command"]


def main(a):
    v = Vehicle(a.bin_dir, a.config, mode="realtime", multiplier=MULTIPLIER)
    try:
        v.wait_mode("NOMINAL", 90)
        v.fly_to(TARGET_M, 200, "first manoeuvre")
        v.wait_for(lambda s: s.get("command_source") == "l1", 60, "the autopilot driving")
        for name, enclave, strength, partition, expected, matched in CASES:
            foreign_before = v.status()["plant_status"]["foreign_command_writers"]
            t0 = time.time_ns()
            got = run_insider(a, v, enclave, strength, partition)
            samples = v.samples_between(t0, time.time_ns())
            plant = v.status()["plant_status"]
            assert len(samples) > 10, f"{name}: too few watch samples: {len(samples)}"
            depths = [s["depth_m"] for s in samples if "depth_m" in s]
            planes = [max(abs(s["bow_deg"]), abs(s["stern_deg"])) for s in samples if "bow_deg" in s]
            sources = sorted({str(s.get("command_source")) for s in samples})
            modes = sorted({str(s.get("mode")) for s in samples})
            print(f"{name}: writer {got}; depth {min(depths):.3f}..{max(depths):.3f} m, planes at most "
                  f"{max(planes):.2f} deg, plant sources {sources}, modes {modes}; plant refused "
                  f"{plant['foreign_command_writers'] - foreign_before} writer(s) ({plant['commands_foreign']} commands "
                  f"refused so far)")
            assert got["result"] == expected, f"{name}: {got}"
            if expected == "denied":
                assert got["reason"], f"{name}: a denial must say why"
            assert max(planes) < PLANE_BAND_DEG, f"{name}: the plant applied the insider's planes"
            assert max(abs(d - TARGET_M) for d in depths) < DEPTH_BAND_M, f"{name}: the vehicle moved"
            assert plant["foreign_command_writers"] - foreign_before == (1 if matched else 0), plant
            v.wait_for(lambda s: s.get("command_source") == "l1", BACK_TO_L1_S, f"{name}: the autopilot again")
        print("alive after the insiders:", v.assert_alive("after the insiders"))
        print("insider_test: PASS")
    finally:
        v.close()


if __name__ == "__main__":
    sys.exit(main(argument_parser(required=("--keystore", "--intruder")).parse_args()))
