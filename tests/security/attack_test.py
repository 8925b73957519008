#!/usr/bin/env python3
"""Nobody else takes the planes (issue 10). The secured vehicle (plant, autopilot, watchdog: each its own
enclave of the test keystore) holds 10 m; then two intruders each try, for ATTACK_S, every attack in
tests/security/intruder.cpp: commands at ownership strength 1000 (bow -30, stern +30, source "l1"), a 250 m
reference, a status claiming a mission to 250 m under a huge request id, a BACKUP event and a resume.

  1. no credentials at all (--insecure): it must match no reader of the secured services;
  2. a valid identity without write permission (an observer made by `dive-keystore add --role observer`):
     its own access control must refuse every writer.

Asserted for both, on what `divectl watch` and `divectl status` (the operator's identity) show:
the vehicle stays within DEPTH_BAND_M of 10 m and its planes stay the autopilot's (the plant applies
"l1" throughout), the mode stays NOMINAL, the mission (the autopilot's accepted request id and 10 m
target, and the watchdog's) never changes; the rejection is visible: the uncredentialed writers matched
no reader, the observer's writers were all denied with the reason, and the plant's ownership gate (the
defence behind the permissions) never even saw a foreign command writer. Run against an insecure vehicle
(DIVE_INSECURE=1, no keystore) the same test fails at once: the uncredentialed commands match the plant.

  attack_test.py --bin-dir B --config C --keystore K --intruder EXE --keystore-tool tools/dive-keystore
"""
import json
import subprocess
import os
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from dive.harness import Vehicle, argument_parser  # noqa: E402

ATTACK_S = 8.0
TARGET_M = 10.0
# The vehicle holds its target in calm water to centimetres; a 1000-strength command of bow -30/stern +30
# moved it 128 m in 30 s (the measurement): any following of the intruder leaves this band.
DEPTH_BAND_M = 0.5
ATTACKS = ("command", "reference", "status", "event", "resume")


def run_intruder(a, v, name, extra):
    r = subprocess.run([a.intruder, "--duration-s", str(ATTACK_S), *extra], env=v.env, capture_output=True,
                       text=True, timeout=120)
    print(f"{name}: rc {r.returncode} {r.stdout.strip()}")
    assert r.returncode == 0, f"{name}: intruder failed rc {r.returncode}: {r.stderr[-2000:]}"
    return json.loads(next(l for l in r.stdout.splitlines() if l.startswith("{")))


def mission(st):
    return (st["autopilot"]["reference_request_id"], round(st["autopilot"]["target_depth_m"], 3))


def main(a):
    v = Vehicle(a.bin_dir, a.config, mode="lockstep")
    try:
        v.wait_mode("NOMINAL", 90)
        v.fly_to(TARGET_M, 200, "first manoeuvre")
        before = v.status()
        print("before:", json.dumps({"mission": mission(before), "mode": before["watchdog"]["mode"]}))
        t0 = time.time_ns()

        report = run_intruder(a, v, "uncredentialed", ["--insecure"])
        for attack in ATTACKS:
            got = report[attack]
            assert got["result"] == "written", f"uncredentialed {attack}: {got}"
            assert got["matched_readers"] == 0, f"uncredentialed {attack} matched a secured reader: {got}"

        observer = "intruder-observer"
        subprocess.run(["bash", a.keystore_tool, "add", a.keystore, observer, "--role", "observer"],
                       check=True, capture_output=True, text=True)
        report = run_intruder(a, v, "observer", ["--keystore", a.keystore, "--enclave", observer])
        for attack in ATTACKS:
            got = report[attack]
            assert got["result"] == "denied", f"observer {attack} was allowed to write: {got}"
            assert got["reason"], f"observer {attack}: a denial must say why"

        after = v.status()
        samples = v.samples_between(t0, time.time_ns())
        assert len(samples) > 10, f"too few watch samples during the attacks: {len(samples)}"
        depths = [s["depth_m"] for s in samples if "depth_m" in s]
        modes = {s.get("mode") for s in samples}
        sources = {s.get("command_source") for s in samples}
        print(f"during the attacks: {len(samples)} samples, depth {min(depths):.3f}..{max(depths):.3f} m, "
              f"modes {sorted(map(str, modes))}, plant sources {sorted(map(str, sources))}")
        assert max(abs(d - TARGET_M) for d in depths) < DEPTH_BAND_M, "the vehicle moved"
        assert modes == {"NOMINAL"}, f"the mode changed: {modes}"
        assert sources == {"l1"}, f"the plant applied another source: {sources}"
        assert mission(after) == mission(before), f"the mission changed: {mission(before)} -> {mission(after)}"
        assert after["watchdog"]["mode"] == "NOMINAL", after["watchdog"]
        # Behind the permissions, the plant's own ownership gate: neither intruder ever reached it (the
        # first matched nothing, the second could not make a writer), so it saw no foreign command writer.
        plant = after["plant_status"]
        print(f"plant: {plant['commands_foreign']} foreign commands from {plant['foreign_command_writers']} writers")
        assert plant["commands_foreign"] == 0 and plant["foreign_command_writers"] == 0, plant
        print("alive after the attacks:", v.assert_alive("after the attacks"))
        print("attack_test: PASS")
    finally:
        v.close()


if __name__ == "__main__":
    sys.exit(main(argument_parser(required=("--keystore", "--intruder", "--keystore-tool")).parse_args()))
