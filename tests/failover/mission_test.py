#!/usr/bin/env python3
"""One truth for the mission (issue 9): the latest request the autopilot accepted is the mission,
whoever sent it and whatever its id; the watchdog re-sends a mission only to an autopilot that has none
(a restarted one), never over a newer accepted request. Lockstep, real processes:

  1. client A sends 5 m with request id 1000, client B then 7 m with id 3 (smaller): 7 m is flown;
  2. the autopilot is killed and restarted: the watchdog re-sends the mission (id 3, 7 m);
  3. client A sends 4 m with id 2 (smaller than both): 4 m is flown and the vehicle settles there;
  4. the watchdog re-sent exactly once (after the restart), always request 3.

  mission_test.py --bin-dir B --config C --raw-publisher P"""
import re
import signal
import subprocess
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from dive.harness import Vehicle, argument_parser  # noqa: E402


def send(v, raw, target_m, request_id):
    r = subprocess.run([raw, "--timeout-s", "20", "reference", str(target_m), "--request-id", str(request_id)],
                       env=v.env, capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, f"raw_publisher {target_m} m id {request_id}: {r.returncode} {r.stderr}"


def autopilot(v):
    return v.status().get("autopilot") or {}


def wait_flown(v, target_m, request_id, timeout=60):
    """Until the autopilot's status acknowledges (request_id, target_m); each poll is one `divectl status`
    (a discovery and a wait for data), so the loop is bounded by count."""
    last = {}
    for _ in range(int(timeout)):
        last = autopilot(v)
        if last.get("reference_request_id") == request_id and abs(last.get("target_depth_m", -1) - target_m) < 1e-6:
            return last
    raise AssertionError(f"request {request_id} ({target_m} m) not flown; last status {last}")


def hold_while_vehicle_runs(v, sim_s):
    """Lets `sim_s` of vehicle time pass (a condition on the vehicle's clock)."""
    t0 = v.samples[-1][1]["sim_time_s"]
    v.wait_for(lambda s: s["sim_time_s"] >= t0 + sim_s, 60, f"{sim_s} s of vehicle time")


def resends(v):
    """Request ids the watchdog re-sent, from its log: the one record of its decision. The re-sent
    DepthReference's mission_resend flag is not among dive-record's depth_reference.csv columns, no
    SupervisorEvent is published for it, and an autopilot that has a mission ignores a re-send, so its
    status (reference_request_id) cannot show a needless one."""
    return re.findall(r"re-sending request (\d+)", open(v.logs["dive-watchdog"]).read())


def main(a):
    v = Vehicle(a.bin_dir, a.config, mode="lockstep")
    try:
        v.wait_mode("NOMINAL", 90)
        send(v, a.raw_publisher, 5.0, 1000)
        wait_flown(v, 5.0, 1000)
        send(v, a.raw_publisher, 7.0, 3)  # a second client whose ids are smaller
        wait_flown(v, 7.0, 3)
        hold_while_vehicle_runs(v, 30.0)
        ap = autopilot(v)
        assert ap["reference_request_id"] == 3 and abs(ap["target_depth_m"] - 7.0) < 1e-6, f"older mission came back: {ap}"
        assert resends(v) == [], f"the watchdog re-sent over an accepted request: {resends(v)}"

        v.signal("dive-autopilot", signal.SIGKILL)
        v.procs["dive-autopilot"].wait(timeout=10)
        v.start("dive-autopilot")
        ap = wait_flown(v, 7.0, 3)
        assert ap["has_mission"], ap
        print(f"restarted autopilot got the mission back: {ap['reference_request_id']} {ap['target_depth_m']} m")

        send(v, a.raw_publisher, 4.0, 2)  # smaller than both earlier ids
        wait_flown(v, 4.0, 2)
        v.wait_for(lambda s: abs(s["depth_m"] - 4.0) <= 0.02 * 4.0 and s.get("mode") == "NOMINAL", 120,
                   "settled at 4 m under the autopilot")
        hold_while_vehicle_runs(v, 30.0)
        ap = autopilot(v)
        assert ap["reference_request_id"] == 2 and abs(ap["target_depth_m"] - 4.0) < 1e-6, f"mission overridden: {ap}"
        sent = resends(v)
        print(f"watchdog re-sends: {sent}")
        assert sent and set(sent) == {"3"}, f"re-sends must be of request 3 only, after the restart: {sent}"
        v.assert_alive("at the end of the mission")
        print("mission: PASS")
    finally:
        v.close()


if __name__ == "__main__":
    sys.exit(main(argument_parser(required=("--raw-publisher",)).parse_args()))
