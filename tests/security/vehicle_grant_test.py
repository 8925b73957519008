#!/usr/bin/env python3
"""Operators limited to their vehicles and domains. A fleet of two vehicles (sub1, sub2: plant, autopilot and
watchdog one process each, realtime x5) on the test's domain D; the operator "alice" is made with
`dive-keystore add ... --role operator --vehicles sub1 --domains D`:

  1. alice commands sub1: accepted (the autopilot acknowledges it, its target is the depth asked);
  2. alice commands sub2: her own library refuses the writer in sub2's partition (divectl exits non-zero
     naming security), and sub2's target is unchanged;
  3. alice writes, in sub1's partition (her grant), a reference that names sub2 (tests/security/intruder.cpp
     --reference-partition): the writer is made and matched, and sub2's autopilot refuses it -- counted in
     its rejected requests with the reason -- and its target is unchanged;
  4. alice on another domain: refused at start (exit 2);
  5. the control: the unlimited operator commands sub2, accepted.

  vehicle_grant_test.py --bin-dir B --config C --keystore K --intruder EXE --keystore-tool T
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from dive.domain import claim_domain  # noqa: E402
from dive.fleet import Fleet, per_service_layout  # noqa: E402
from dive.harness import argument_parser  # noqa: E402

VEHICLES = ["sub1", "sub2"]
ALICE_DEPTH_M = 5.0      # what alice asks of her vehicle
ATTACK_DEPTH_M = 40.0    # what she asks of the other one
CONTROL_DEPTH_M = 6.0    # what the unlimited operator asks of sub2
DEPTH_TOL_M = 1e-9       # the autopilot keeps its target in ft: m -> ft -> m rounds in the last bit
NOMINAL_WAIT_S = 120.0
REJECTION_WAIT_S = 30.0  # wall seconds for the autopilot's status to echo a request or a refusal


def wait_until(what, timeout_s, probe):
    deadline = time.monotonic() + timeout_s
    while True:
        got = probe()
        if got:
            return got
        assert time.monotonic() < deadline, f"timed out waiting for {what}"


def said(stderr):
    """divectl's own error line (not Cyclone's start-up notices)."""
    return next((line for line in stderr.splitlines() if line.startswith("divectl:")), stderr.strip()[-300:])


def autopilot_of(fleet, vehicle):
    status = fleet.status_for(vehicle) or {}
    return status.get("autopilot") or {}


def main(a):
    work = tempfile.mkdtemp(prefix="vehicle-grant-")
    keystore = os.path.join(work, "keystore")
    shutil.copytree(a.keystore, keystore)  # the vehicle's CAs; the fixture keystore is left as it is
    fleet = Fleet(a.bin_dir, a.config, per_service_layout(VEHICLES),
                  plant_args=["--mode", "realtime", "--time-multiplier", "5"])
    try:
        domain = fleet.domain
        made = subprocess.run(["bash", a.keystore_tool, "add", keystore, "alice", "--role", "operator",
                               "--vehicles", "sub1", "--domains", str(domain)], capture_output=True, text=True)
        assert made.returncode == 0, made.stderr
        alice = ["--keystore", keystore, "--enclave", "alice"]
        for v in VEHICLES:
            wait_until(f"{v} NOMINAL", NOMINAL_WAIT_S,
                       lambda v=v: ((fleet.status_for(v) or {}).get("watchdog") or {}).get("mode") == "NOMINAL")
        sub2_before = autopilot_of(fleet, "sub2")

        r = fleet.divectl(*alice, "--vehicle", "sub1", "depth", str(ALICE_DEPTH_M))
        print(f"1. alice -> sub1: exit {r.returncode}: {r.stdout.strip()[-300:]}")
        assert r.returncode == 0 and "acknowledged" in r.stdout, r.stderr[-2000:]
        wait_until("sub1's target to be alice's", REJECTION_WAIT_S,
                   lambda: abs(autopilot_of(fleet, "sub1").get("target_depth_m", -1) - ALICE_DEPTH_M) < DEPTH_TOL_M)

        r = fleet.divectl(*alice, "--vehicle", "sub2", "depth", str(ATTACK_DEPTH_M))
        print(f"2. alice -> sub2: exit {r.returncode}: {said(r.stderr)}")
        assert r.returncode != 0 and "security" in r.stderr.lower(), (r.returncode, r.stdout, r.stderr)
        assert autopilot_of(fleet, "sub2")["target_depth_m"] == sub2_before["target_depth_m"]

        rejected_before = autopilot_of(fleet, "sub2")["references_rejected"]
        r = subprocess.run([a.intruder, *alice, "--only", "reference", "--vehicle", "sub2",
                            "--reference-partition", "vehicle.sub1", "--duration-s", "3"],
                           env=fleet.env, capture_output=True, text=True, timeout=120)
        assert r.returncode == 0, r.stderr[-2000:]
        got = json.loads(next(line for line in r.stdout.splitlines() if line.startswith("{")))["reference"]
        sub2 = wait_until("sub2's autopilot to echo the refusal", REJECTION_WAIT_S,
                          lambda: (s := autopilot_of(fleet, "sub2")).get("references_rejected", 0) > rejected_before
                          and s)
        print(f"3. alice's sub1 writer naming sub2: {got}; sub2 rejected {rejected_before} -> "
              f"{sub2['references_rejected']} ({sub2['last_reject_reason']}), target {sub2['target_depth_m']} m")
        assert got["result"] == "written" and got["matched_readers"] >= 1, got
        assert "not granted vehicle sub2" in sub2["last_reject_reason"], sub2
        assert sub2["target_depth_m"] == sub2_before["target_depth_m"], sub2

        other = claim_domain()
        r = fleet.divectl(*alice, "--domain", str(other), "status")
        print(f"4. alice on domain {other}: exit {r.returncode}: {said(r.stderr)}")
        assert r.returncode == 2, (r.returncode, r.stderr)

        r = fleet.divectl("--vehicle", "sub2", "depth", str(CONTROL_DEPTH_M))
        print(f"5. the unlimited operator -> sub2: exit {r.returncode}: {r.stdout.strip()[-200:]}")
        assert r.returncode == 0, r.stderr
        wait_until("sub2's target to be the control's", REJECTION_WAIT_S,
                   lambda: abs(autopilot_of(fleet, "sub2").get("target_depth_m", -1) - CONTROL_DEPTH_M) < DEPTH_TOL_M)
        print("vehicle_grant_test: PASS")
    finally:
        fleet.kill_all()
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main(argument_parser(required=("--keystore", "--intruder", "--keystore-tool")).parse_args()))
