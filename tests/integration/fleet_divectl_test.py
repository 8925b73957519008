#!/usr/bin/env python3
"""divectl over a fleet (issue 12): two vehicles, each its own single-vehicle plant, autopilot and watchdog
(realtime, services.yaml rates) on one private domain, read through divectl.

  fleet_watch_two_vehicles
      - `divectl --vehicle subN status/watch --once` answer for that vehicle only (the topics carry both);
      - `divectl --vehicle sub2 depth 5` is acknowledged by sub2's autopilot only: the fleet watch then
        shows target 5 m for sub2 and no target for sub1;
      - `divectl watch --fleet --duration-s 5 --json` prints one object listing both vehicles NOMINAL with
        the autopilot ("l1") as the plant's command source, states at the plant's configured rate and
        0 sequence gaps on state and command (reliable topics, loopback, nothing killed: nothing may be lost);
      - `--vehicles sub2,sub3 watch --fleet`: only those two, sub3 (no such vehicle) listed without a state
        and exit 3; a --vehicles list is refused (exit 2) by the commands that address one vehicle.

No sleeps: every wait is a divectl run (which blocks on discovery and data) repeated until a deadline.
"""
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from dive.config import section  # noqa: E402
from dive.domain import claim_domain  # noqa: E402
from dive.harness import Services, argument_parser, run_case, service_env, wait_until  # noqa: E402

DOMAIN = claim_domain()  # one per test process, held until it exits
VEHICLES = ["sub1", "sub2"]
AUTOPILOT_SOURCE = "l1"  # dive-autopilot's default --source-id
WATCH_S = 5.0


class Fleet:
    """One Services (plant, autopilot, watchdog, started with --vehicle ID) per vehicle, one domain."""

    def __init__(self, args, vehicles):
        env = service_env(args.config, DOMAIN, loopback=True)
        self.vehicles = {v: Services(args.bin_dir, env) for v in vehicles}
        try:
            for v, s in self.vehicles.items():
                for name in ("dive-plant", "dive-autopilot", "dive-watchdog"):
                    s.start(name, ["--vehicle", v], log_suffix=f"-{v}")
        except BaseException:
            self.close()
            raise
        self.any = next(iter(self.vehicles.values()))

    def divectl(self, *argv, timeout=120):
        r = self.any.divectl(*argv, timeout=timeout)
        print(f"$ divectl {' '.join(argv)} -> rc {r.returncode}\n{r.stdout[-4000:]}{r.stderr}", end="")
        return r

    def close(self):
        for s in self.vehicles.values():
            s.stop(["dive-watchdog"])  # first: its stop must not be judged a fault of the others
            s.stop()
        for v, s in self.vehicles.items():
            for name in s.procs:
                print(f"{name} --vehicle {v}: log {s.log_path(name, f'-{v}')}")


def status_of(fleet, vehicle):
    r = fleet.divectl("--vehicle", vehicle, "status", "--json", timeout=60)
    return json.loads(r.stdout) if r.returncode == 0 and r.stdout.strip() else None


def nominal_and_flying(fleet, vehicle):
    st = status_of(fleet, vehicle)
    ok = (st and st["plant"] and st["autopilot"] and st["watchdog"] and st["plant_status"]
          and st["watchdog"]["mode"] == "NOMINAL" and st["plant_status"]["command_source"] == AUTOPILOT_SOURCE)
    return st if ok else None


def fleet_watch_two_vehicles(args):
    rate_hz = section("services.yaml", "plant", args.config)["rate_hz"]
    fleet = Fleet(args, VEHICLES)
    try:
        for v in VEHICLES:
            st = wait_until(f"{v} NOMINAL with its autopilot driving", lambda: nominal_and_flying(fleet, v), 90)
            assert st["plant"]["state"]["vehicle_id"] == v, st
        for v in VEHICLES:
            r = fleet.divectl("--vehicle", v, "watch", "--once", "--json", timeout=60)
            assert r.returncode == 0, r.stderr
            assert json.loads(r.stdout.strip().splitlines()[-1])["vehicle_id"] == v, r.stdout

        r = fleet.divectl("--vehicle", "sub2", "depth", "5")
        assert r.returncode == 0, (r.returncode, r.stderr)

        r = fleet.divectl("watch", "--fleet", "--duration-s", str(WATCH_S), "--json", timeout=WATCH_S + 60)
        assert r.returncode == 0, (r.returncode, r.stderr)
        lines = r.stdout.strip().splitlines()
        assert len(lines) == 1, f"--duration-s --json prints one object, got {len(lines)} lines"
        report = json.loads(lines[0])
        vehicles, totals = report["vehicles"], report["totals"]
        assert sorted(vehicles) == VEHICLES, sorted(vehicles)
        for v in VEHICLES:
            x = vehicles[v]
            assert x["mode"] == "NOMINAL", (v, x["mode"], x["reason"], x["mode_changes"])
            assert x["mode_changes"] and x["mode_changes"][-1]["mode"] == "NOMINAL", (v, x["mode_changes"])
            assert x["command_source"] == AUTOPILOT_SOURCE, (v, x["command_source"])
            assert x["state_seq_gaps"] == 0 and x["command_seq_gaps"] == 0, (v, x)
            assert x["status_seq_gaps"] == 0 and x["plant_status_seq_gaps"] == 0, (v, x)
            assert x["state_duplicates"] == 0 and x["command_duplicates"] == 0, (v, x)
            assert x["invalid_samples"] == 0, (v, x)
            # The plant publishes one state per step at services.yaml plant.rate_hz (stamp to stamp);
            # over 5 s the count is that rate times the watch, less what the first and last step cut off.
            assert abs(x["state_rate_hz"] - rate_hz) <= 0.02 * rate_hz, (v, x["state_rate_hz"], rate_hz)
            assert x["states"] >= (WATCH_S - 1.0) * rate_hz, (v, x["states"], rate_hz)
            assert x["commands"] >= (WATCH_S - 1.0) * rate_hz, (v, x["commands"], rate_hz)  # one per state
            # No command_writers == 1: a new exclusive-ownership reader takes the first writer it hears as
            # owner, so the watchdog's always-writing backup may own divectl's reader for its first few
            # samples until the stronger autopilot's next one (an ownership change, not a loss).
            print(f"{v}: {x['states']} states at {x['state_rate_hz']:.2f} Hz, {x['commands']} commands, "
                  f"depth {x['depth_m']:.3f} m, target {x['target_m']}")
        # The autopilot keeps its target in ft (the paper's units): 5 m comes back to within rounding.
        assert abs(vehicles["sub2"]["target_m"] - 5.0) < 1e-9, vehicles["sub2"]
        assert vehicles["sub1"]["target_m"] is None, vehicles["sub1"]  # sub1's autopilot got no request
        assert totals["vehicles"] == 2 and totals["modes"] == {"NOMINAL": 2}, totals
        assert totals["state_seq_gaps"] == 0 and totals["command_seq_gaps"] == 0, totals
        assert totals["bad_vehicle_id_samples"] == 0 and totals["ignored_samples"] == 0, totals

        r = fleet.divectl("--vehicles", "sub2,sub3", "watch", "--fleet", "--duration-s", "2", "--json")
        assert r.returncode == 3, (r.returncode, r.stderr)  # sub3 never sent a state
        report = json.loads(r.stdout.strip().splitlines()[-1])
        assert sorted(report["vehicles"]) == ["sub2", "sub3"], sorted(report["vehicles"])
        assert report["vehicles"]["sub2"]["mode"] == "NOMINAL" and report["vehicles"]["sub2"]["states"] > 0, report
        assert report["vehicles"]["sub3"]["states"] == 0 and report["vehicles"]["sub3"]["mode"] is None, report
        assert report["totals"]["ignored_samples"] > 0, report["totals"]  # sub1's samples

        for argv in (["depth", "5"], ["status"], ["resume"], ["watch", "--once"]):
            r = fleet.divectl("--vehicles", "sub1,sub2", *argv)
            assert r.returncode == 2 and "addresses one vehicle" in r.stderr, (argv, r.returncode, r.stderr)
        for v, s in fleet.vehicles.items():
            s.assert_alive(f"after the fleet watch ({v})")
    finally:
        fleet.close()


CASES = [fleet_watch_two_vehicles]

if __name__ == "__main__":
    sys.exit(run_case(argument_parser(CASES).parse_args(), CASES))
