#!/usr/bin/env python3
"""The vehicle's own services refuse what a participant's own side lets through. The secured vehicle (realtime,
5x) holds 10 m; then, for ATTACK_S each, a participant whose enclave is self-consistent (its own copies of the
CAs verify its own files, so its library raises no objection: `dive-keystore make-bad ... remote-*`) writes
hydroplane commands at the autopilot's strength in the autopilot's partition (bow -30 deg, stern +30 deg, source
"l1", tests/security/intruder.cpp --only command):

  1. foreign-permissions-ca: an identity of our identity CA, its grant (the autopilot's rules) and its
     governance signed by a permissions CA of its own. The vehicle's peers verify the grant against the
     keystore's permissions CA and refuse the participant after the handshake.
  2. foreign-identity-ca: an identity of a CA of its own (same subject as ours), granted by our permissions CA,
     accepting our identity CA too (--trusted-ca-dir), so only the vehicle's side can fail the handshake.
  3. ungranted: a valid identity and grant of the recorder (no command writes), with a governance that turns
     write access control off, so its own library creates the writer. The vehicle's readers require
     write-protected writers and refuse one that is not.

Asserted for each, on what `divectl status` and `divectl watch` show: the insider's writer was made and wrote
(its side did not refuse), matched no reader (no match), the planes the plant applied stayed within
PLANE_BAND_DEG and the depth within DEPTH_BAND_M of 10 m (nothing applied), the plant's foreign-writer count
did not move (it never saw the writer), and the plant's `security_refusals` rose (the refusal counted). Before
any attack the count is 0: the vehicle's own peers are never refused.

  remote_rejection_test.py --bin-dir B --config C --keystore K --intruder EXE --keystore-tool T
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from dive.harness import Vehicle, argument_parser  # noqa: E402

ATTACK_S = 8.0
TARGET_M = 10.0
MULTIPLIER = 5
# As in insider_test.py: the law holds 10 m in calm water with the planes within a few degrees; the insider's
# 30 deg planes, applied for one step, leave the plane band, for a second the depth band.
PLANE_BAND_DEG = 10.0
DEPTH_BAND_M = 0.5
# The plant publishes its status every plant.status_period_s; a refusal logged during the attack shows in
# the next one. Wall seconds.
STATUS_WAIT_S = 10.0

CASES = (
    # (name, make-bad kind, accepts our identity CA too)
    ("foreign-permissions-ca", "remote-foreign-permissions-ca", False),
    ("foreign-identity-ca", "remote-foreign-identity-ca", True),
    ("ungranted", "remote-ungranted", False),
)


def run_insider(a, v, keystore, enclave, trusted_ca_dir):
    argv = [a.intruder, "--only", "command", "--duration-s", str(ATTACK_S), "--keystore", keystore,
            "--enclave", enclave, "--command-strength", "20", "--command-partition", ""]
    if trusted_ca_dir:
        argv += ["--trusted-ca-dir", trusted_ca_dir]
    r = subprocess.run(argv, env=v.env, capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, f"{enclave}: the insider's own side refused it (rc {r.returncode}): {r.stderr[-2000:]}"
    return json.loads(next(line for line in r.stdout.splitlines() if line.startswith("{")))["command"]


def main(a):
    attackers = tempfile.mkdtemp(prefix="remote-rejection-")
    keystore = os.path.join(attackers, "keystore")
    # A copy: the same CAs as the vehicle's, and the fixture's keystore is left as the other tests expect it.
    shutil.copytree(a.keystore, keystore)
    v = Vehicle(a.bin_dir, a.config, mode="realtime", multiplier=MULTIPLIER)
    try:
        v.wait_mode("NOMINAL", 90)
        v.fly_to(TARGET_M, 200, "first manoeuvre")
        v.wait_for(lambda s: s.get("command_source") == "l1", 60, "the autopilot driving")
        status = v.status()
        plant = status["plant_status"]
        assert status["insecure"] == [] and plant["secured"] is True, f"a secured stack: {status['insecure']}"
        assert plant["security_refusals"] == 0, f"the vehicle's own peers must never be refused: {plant}"
        for name, kind, trusts_ours in CASES:
            enclave = f"insider-{name}"
            made = subprocess.run(["bash", a.keystore_tool, "make-bad", keystore, kind, enclave],
                                  capture_output=True, text=True, timeout=60)
            assert made.returncode == 0, made.stderr
            before = v.status()["plant_status"]
            t0 = time.time_ns()
            got = run_insider(a, v, keystore, enclave,
                              os.path.join(keystore, "enclaves", enclave, "trusted_ca") if trusts_ours else "")
            samples = v.samples_between(t0, time.time_ns())
            deadline = time.monotonic() + STATUS_WAIT_S
            plant = v.status()["plant_status"]
            while plant["security_refusals"] == before["security_refusals"] and time.monotonic() < deadline:
                plant = v.status()["plant_status"]
            assert len(samples) > 10, f"{name}: too few watch samples: {len(samples)}"
            depths = [s["depth_m"] for s in samples if "depth_m" in s]
            planes = [max(abs(s["bow_deg"]), abs(s["stern_deg"])) for s in samples if "bow_deg" in s]
            print(f"{name}: insider's writer {got}; depth {min(depths):.3f}..{max(depths):.3f} m, planes at most "
                  f"{max(planes):.2f} deg; plant security_refusals {before['security_refusals']} -> "
                  f"{plant['security_refusals']}, foreign writers {before['foreign_command_writers']} -> "
                  f"{plant['foreign_command_writers']}")
            assert got["result"] == "written" and got["written"] > 0, f"{name}: its own side refused it: {got}"
            assert got["matched_readers"] == 0, f"{name}: a vehicle reader matched the insider: {got}"
            assert max(planes) < PLANE_BAND_DEG, f"{name}: the plant applied the insider's planes"
            assert max(abs(d - TARGET_M) for d in depths) < DEPTH_BAND_M, f"{name}: the vehicle moved"
            assert plant["foreign_command_writers"] == before["foreign_command_writers"], plant
            assert plant["security_refusals"] > before["security_refusals"], f"{name}: refusal not counted: {plant}"
        print("alive after the insiders:", v.assert_alive("after the insiders"))
        print("remote_rejection_test: PASS")
    finally:
        v.close()
        shutil.rmtree(attackers, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main(argument_parser(required=("--keystore", "--intruder", "--keystore-tool")).parse_args()))
