#!/usr/bin/python3
"""Where the loop's latency over ddsperf goes (issue 12): the shipped config/qos.yaml against copies with one
QoS feature more switched off each (the command deadline; then automatic liveliness on command and state;
then reader and writer depth 1), interleaved, plain (ddsperf cannot join a secured domain), each variant
`dds_loop_latency --rate-hz 100` against a `dive-autopilot`, and `ddsperf ping 100Hz waitset` beside them.
Exclusive ownership and the state/status deadlines are not varied: the config loader refuses them (the
failover rests on them). Not a timed test: prints a JSON line per measurement and a summary table.

  tools/bench-qos-variants.py [--reps 3] [--samples 1000]      (expects `cmake --build --preset default`)"""
import argparse
import copy
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile

import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from dive import ROOT  # noqa: E402
from dive.ddsperf import round_trip_us  # noqa: E402
from dive.domain import claim_domain  # noqa: E402


def no_command_deadline(p):
    p["command"]["deadline_s"] = 0


def automatic_liveliness(p):
    no_command_deadline(p)
    p["command"].update(liveliness="automatic", lease_s=0)
    p["state"]["lease_s"] = 0


def depth_one(p):
    automatic_liveliness(p)
    for topic in ("state", "command", "autopilot_status"):
        p[topic]["depth"] = 1
        p[topic].pop("writer_depth", None)


VARIANTS = [("shipped", lambda p: None), ("no command deadline", no_command_deadline),
            ("+ automatic liveliness", automatic_liveliness), ("+ depth 1", depth_one)]


def config_copy(config, edit, tmp):
    d = tempfile.mkdtemp(dir=tmp)
    shutil.copytree(config, d, dirs_exist_ok=True)
    profiles = yaml.safe_load(open(os.path.join(config, "qos.yaml")))["profiles"]
    edited = copy.deepcopy(profiles)
    edit(edited)
    with open(os.path.join(d, "qos.yaml"), "w") as f:
        yaml.safe_dump({"profiles": edited}, f, sort_keys=False)
    return d


def loop_latency(bin_dir, env, domain, config, samples):
    ap = subprocess.Popen([os.path.join(bin_dir, "services/dive-autopilot/dive-autopilot"), "--domain", str(domain),
                           "--config", config], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        r = subprocess.run([os.path.join(bin_dir, "bench/dds_loop_latency"), "--domain", str(domain), "--config",
                            config, "--rate-hz", "100", "--samples", str(samples)],
                           env=env, capture_output=True, text=True, timeout=samples / 100 + 60)
    finally:
        ap.terminate()
        ap.wait(10)
    lines = [line for line in r.stdout.splitlines() if line.startswith("{")]
    if not lines:
        raise RuntimeError(f"dds_loop_latency printed no result (exit {r.returncode}): {r.stderr[-500:]}")
    d = json.loads(lines[-1])
    return {"p50": d["latency_us"]["p50"], "p99": d["latency_us"]["p99"],
            "to_autopilot_p50": d["leg_to_autopilot_us"]["p50"], "back_p50": d["leg_back_us"]["p50"]}


def ddsperf_paced(env, domain, seconds=15):
    pong = subprocess.Popen(["ddsperf", "-i", str(domain), "-D", str(seconds + 10), "pong", "waitset"], env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        r = subprocess.run(["ddsperf", "-i", str(domain), "-D", str(seconds), "ping", "100Hz", "waitset"], env=env,
                           capture_output=True, text=True, timeout=seconds + 30)
    finally:
        pong.terminate()
        pong.wait(10)
    last = [line for line in r.stdout.splitlines() if " size " in line][-1]
    # ddsperf prints half the round trip (tools/dive/ddsperf.py): doubled, so that it compares with
    # dds_loop_latency's whole round trip.
    return {"p50": round_trip_us(re.search(r"50% ([0-9.]+)us", last)[1]),
            "p99": round_trip_us(re.search(r"99% ([0-9.]+)us", last)[1])}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--samples", type=int, default=1000)
    ap.add_argument("--bin-dir", default=os.path.join(ROOT, "build", "default"))
    ap.add_argument("--config", default=os.path.join(ROOT, "config"))
    a = ap.parse_args()
    env = dict(os.environ, DIVE_INSECURE="1", DIVE_LOG_LEVEL="warn", DIVE_DDS_AUTODETERMINE="false",
               DIVE_DDS_INTERFACE="lo", CYCLONEDDS_URI="file://" + os.path.join(a.config, "cyclonedds.xml"))
    results = {name: [] for name, _ in VARIANTS}
    results["ddsperf paced 100 Hz"] = []
    with tempfile.TemporaryDirectory() as tmp:
        configs = {name: config_copy(a.config, edit, tmp) for name, edit in VARIANTS}
        domain, perf_domain = claim_domain(), claim_domain()
        for rep in range(a.reps):
            for name, config in configs.items():
                results[name].append(loop_latency(a.bin_dir, env, domain, config, a.samples))
                print(json.dumps({"rep": rep, "variant": name, **results[name][-1]}), flush=True)
            results["ddsperf paced 100 Hz"].append(ddsperf_paced(env, perf_domain))
            print(json.dumps({"rep": rep, "variant": "ddsperf", **results["ddsperf paced 100 Hz"][-1]}), flush=True)
    print("\n| variant | p50 | p99 | plant -> autopilot p50 | autopilot -> plant p50 |\n|---|---|---|---|---|")
    for name, rows in results.items():
        cells = []
        for key in ("p50", "p99", "to_autopilot_p50", "back_p50"):
            v = sorted(r[key] for r in rows if key in r)
            cells.append(f"{v[0]:.0f} / {statistics.median(v):.0f} / {v[-1]:.0f}" if v else "")
        print(f"| {name} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
