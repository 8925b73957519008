#!/usr/bin/env python3
"""Fleet integration tests (issue 12): ONE dive-plant process serves three vehicles, each flown by its own
single-vehicle dive-autopilot process (--vehicle X) and commanded by divectl --vehicle X.

  fleet_lockstep   lockstep plant for fleet1..fleet3; each vehicle is sent its own depth (3, 6, 9 m:
                   distinct by more than divectl's settle band, so a vehicle flying another's command
                   cannot pass), each settles at its own target, and each vehicle's PlantStatus names the
                   autopilot ('l1') as its command source and has applied commands. The three requests are
                   in flight at once: the lanes advance independently.
  fleet_realtime   realtime plant at 50 Hz for three vehicles with their autopilots: over a window of ~10
                   wall s once every vehicle is commanded (start-up and the security handshakes excluded),
                   every lane's PlantStatus counts 0 new overruns (the count is the process's: one tick
                   steps every lane) and no command timeout.

Nothing sleeps for synchronisation: every wait is a divectl run with its own deadline, a repeated divectl
query with a deadline, or a process exit with a timeout.
"""
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from dive.domain import claim_domain  # noqa: E402
from dive.harness import DIVECTL_GRACE_S, Services, argument_parser, run_case, service_env, wait_until  # noqa: E402

DOMAIN = claim_domain()  # one per test process, held until it exits
VEHICLES = ["fleet1", "fleet2", "fleet3"]
TARGETS_M = {"fleet1": 3.0, "fleet2": 6.0, "fleet3": 9.0}
# divectl's settle band (config/services.yaml cli): 2 % of the target, never narrower than 0.1 m.
SETTLE_BAND = 0.02
SETTLE_BAND_MIN_M = 0.1
SETTLE_TIMEOUT_S = 40


class Fleet(Services):
    """One dive-plant for VEHICLES (its log captured) and one dive-autopilot per vehicle."""

    def __init__(self, args, plant_args):
        super().__init__(args.bin_dir, service_env(args.config, DOMAIN, loopback=True))
        self.start("dive-plant", ["--vehicles", ",".join(VEHICLES), *plant_args], capture=True)
        self.plant_log = self.logs["dive-plant"]
        for v in VEHICLES:
            self.start(f"dive-autopilot-{v}", ["--vehicle", v], inherit=True)

    def exe(self, name):
        if name.startswith("dive-autopilot"):
            name = "dive-autopilot"
        return super().exe(name)

    def vehicle_ctl(self, vehicle, *argv, timeout=200):
        return self.divectl("--vehicle", vehicle, *argv, timeout=timeout)

    def plant_status_of(self, vehicle):
        r = self.vehicle_ctl(vehicle, "status", "--json", timeout=60)
        st = json.loads(r.stdout) if r.stdout.strip() else None
        return st.get("plant_status") if st else None


def fleet_lockstep(args):
    s = Fleet(args, ["--mode", "lockstep"])
    try:
        flights = {v: subprocess.Popen([s.exe("divectl"), "--vehicle", v, "depth", str(TARGETS_M[v]), "--wait",
                                        "--json", "--timeout-s", str(SETTLE_TIMEOUT_S)],
                                       env=s.env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
                   for v in VEHICLES}
        results = {v: p.communicate(timeout=SETTLE_TIMEOUT_S + DIVECTL_GRACE_S) + (p.returncode,)
                   for v, p in flights.items()}
        for v, (out, err, rc) in results.items():
            assert rc == 0, f"{v}: divectl depth {TARGETS_M[v]} exit {rc}: {out} {err}"
            m = json.loads(out.strip().splitlines()[-1])
            print(f"{v}: {json.dumps(m)}")
            band_m = max(SETTLE_BAND * TARGETS_M[v], SETTLE_BAND_MIN_M)
            assert m["settled"] and m["target_depth_m"] == TARGETS_M[v], m
            assert abs(m["final_depth_m"] - TARGETS_M[v]) <= band_m, f"{v} settled off its own target: {m}"
        for v in VEHICLES:
            ps = wait_until(f"{v}'s plant status", lambda: s.plant_status_of(v), 60)
            print(f"{v} plant status: {json.dumps(ps)}")
            assert ps["command_source"] == "l1", ps
            assert ps["commands_applied"] > 0 and ps["commands_rejected"] == 0 and ps["commands_foreign"] == 0, ps
            assert ps["mode"] == "lockstep", ps
        s.assert_alive("after the three manoeuvres")
    finally:
        s.stop(check=True)
    # Every lane logged its own summary, named by its vehicle.
    for v in VEHICLES:
        assert s.plant_log.find(rf"^.*\[{v}\] dive-plant: stopped after \d+ steps"), f"no summary for {v}"


REALTIME_RATE_HZ = 50.0
REALTIME_WINDOW_STEPS = 500  # 10 wall s at 50 Hz


def fleet_realtime(args):
    s = Fleet(args, ["--mode", "realtime", "--rate-hz", str(REALTIME_RATE_HZ), "--time-multiplier", "1"])
    try:
        # Start of the window: every vehicle is commanded by its autopilot.
        first = {v: wait_until(f"{v} commanded by l1", lambda: (lambda p: p if p and p["command_source"] == "l1"
                                                                   else None)(s.plant_status_of(v)), 60)
                 for v in VEHICLES}
        start_step = max(p["step"] for p in first.values())

        def window_done(v):
            return lambda: (lambda p: p if p and p["step"] >= start_step + REALTIME_WINDOW_STEPS else None)(
                s.plant_status_of(v))

        last = {v: wait_until(f"{v} {REALTIME_WINDOW_STEPS} steps on", window_done(v), 60) for v in VEHICLES}
        for v in VEHICLES:
            print(f"{v}: {json.dumps(last[v])}")
            overruns = last[v]["overruns"] - first[v]["overruns"]
            assert overruns == 0, f"{v}: {overruns} overruns in {REALTIME_WINDOW_STEPS} steps at 50 Hz with 3 vehicles"
            assert last[v]["command_source"] == "l1" and not last[v]["command_timed_out"], last[v]
            assert last[v]["rate_hz"] == REALTIME_RATE_HZ, last[v]
        s.assert_alive("after the realtime window")
    finally:
        s.stop(check=True)


CASES = [fleet_lockstep, fleet_realtime]

if __name__ == "__main__":
    sys.exit(run_case(argument_parser(CASES).parse_args(), CASES))
