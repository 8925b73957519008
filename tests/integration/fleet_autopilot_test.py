#!/usr/bin/env python3
"""Issue 12: one dive-autopilot process serving three vehicles (--vehicles sub1..sub3), each vehicle its own
single-vehicle dive-plant (lockstep, --vehicle X), on one private loopback domain.

  three_vehicles_distinct_depths  each vehicle gets its own depth request (`divectl --vehicle X depth D
      --wait`, run concurrently) and settles at its own target: the lanes do not mix states, missions or
      commands (a vehicle flying another's command would settle at the other's depth). Then a request for a
      vehicle the process does not serve (sub4) is not acknowledged (divectl exit 3), while each served
      vehicle still acknowledges its own.

Nothing sleeps: every wait is a process exit with a timeout. The settle band is the one divectl judges
with (services.yaml cli: 2 % of the target, never below settle_band_min_m).
"""
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from dive import config, paper  # noqa: E402
from dive.domain import claim_domain  # noqa: E402
from dive.harness import DIVECTL_GRACE_S, Services, argument_parser, run_case, service_env  # noqa: E402

# Distinct targets far enough apart that a swapped command would leave a vehicle outside its own band;
# sub2 flies Table 3's 10 ft step (3.048 m), so its manoeuvre is held to the paper's figures too.
TARGETS_M = {"sub1": 2.0, "sub2": 3.048, "sub3": 5.0}
TABLE3_VEHICLE, TABLE3_FT = "sub2", 10
NOT_SERVED = "sub4"
SETTLE_TIMEOUT_S = 120


def divectl_argv(exe, vehicle, *argv):
    return [exe, "--vehicle", vehicle, *argv]


def three_vehicles_distinct_depths(args):
    env = service_env(args.config, claim_domain(), loopback=True)
    s = Services(args.bin_dir, env)
    cli = config.section("services.yaml", "cli", args.config)
    try:
        for vehicle in TARGETS_M:
            s.start("dive-plant", ["--mode", "lockstep", "--vehicle", vehicle], inherit=True)
            s.procs[f"dive-plant-{vehicle}"] = s.procs.pop("dive-plant")
        s.start("dive-autopilot", ["--vehicles", ",".join(TARGETS_M)], inherit=True)

        divectl = s.exe("divectl")
        runs = {v: subprocess.Popen(divectl_argv(divectl, v, "depth", str(d), "--wait", "--json", "--timeout-s",
                                                 str(SETTLE_TIMEOUT_S)), env=env, stdout=subprocess.PIPE,
                                    stderr=subprocess.PIPE, text=True)
                for v, d in TARGETS_M.items()}
        results = {v: p.communicate(timeout=SETTLE_TIMEOUT_S + DIVECTL_GRACE_S) for v, p in runs.items()}
        for v, (out, err) in results.items():
            assert runs[v].returncode == 0, f"{v}: divectl depth exit {runs[v].returncode}: {out} {err}"
            m = json.loads(out.strip().splitlines()[-1])
            target = TARGETS_M[v]
            band = max(cli["settle_band"] * abs(target), cli["settle_band_min_m"])
            print(f"{v}: {json.dumps(m)} (band {band:.3f} m)")
            assert m["settled"] and m["target_depth_m"] == target, (v, m)
            assert abs(m["final_depth_m"] - target) <= band, (v, target, band, m)
            if v == TABLE3_VEHICLE:
                for key, got, want, dev, limit, ok in paper.table3_deviations(m, TABLE3_FT):
                    assert ok, f"{v} {key}: {got} vs the paper's {want} (limit {limit * 100:.1f} %): {m}"
            # The other vehicles' targets are outside this one's band: it flew its own mission.
            for other, d in TARGETS_M.items():
                if other != v:
                    assert abs(m["final_depth_m"] - d) > band, (v, other, m)

        r = subprocess.run(divectl_argv(divectl, NOT_SERVED, "depth", "4"), env=env, capture_output=True, text=True,
                           timeout=cli["discovery_timeout_s"] + DIVECTL_GRACE_S)
        print(f"{NOT_SERVED}: divectl depth -> rc {r.returncode}: {r.stderr.strip()}")
        assert r.returncode == 3 and "did not acknowledge" in r.stderr, (r.returncode, r.stderr)

        # The served vehicles still acknowledge their own requests (divectl status is not per vehicle yet).
        for v, d in TARGETS_M.items():
            r = subprocess.run(divectl_argv(divectl, v, "depth", str(d)), env=env, capture_output=True, text=True,
                               timeout=cli["discovery_timeout_s"] + DIVECTL_GRACE_S)
            assert r.returncode == 0, (v, r.returncode, r.stderr)
        s.assert_alive("after the requests")
    finally:
        s.stop(check=True)


CASES = [three_vehicles_distinct_depths]

if __name__ == "__main__":
    sys.exit(run_case(argument_parser(CASES).parse_args(), CASES))
