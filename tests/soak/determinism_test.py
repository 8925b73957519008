#!/usr/bin/env python3
"""Issue 13: two sequenced lockstep runs of the faults profile give the same trajectory, bit for bit.

`dive-soak run faults --sequenced --duration-s 600` (the autopilot killed at 100 s and restarted at
120 s of the profile's time, depth commands at 0 and 300 s), then `dive-soak replay` of that run: the
second run's recorded trajectory (time, the four states, the planes applied; 17 significant digits)
must equal the first's at every step both recorded, and both must span the whole run. Both runs must
also pass the profile's own verdict (detection within 1 s, no lost samples, ...).

  determinism_test.py BIN_DIR CONFIG_DIR OUT_DIR
"""
import json
import os
import shutil
import subprocess
import sys

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
SOAK = os.path.join(ROOT, "tools", "dive-soak")
PROFILE = os.path.join(ROOT, "config", "profiles", "faults.yaml")
DURATION_S = 600.0
T0_S = 20.0      # dive-soak's default --t0-s
STEP_S = 0.02    # services.yaml plant.rate_hz 50


def main(bin_dir, config_dir, out_dir):
    shutil.rmtree(out_dir, ignore_errors=True)  # one run and its replay: nothing of an earlier test
    os.makedirs(out_dir)
    first = subprocess.run([sys.executable, SOAK, "run", PROFILE, "--sequenced", "--duration-s", str(DURATION_S),
                            "--bin-dir", bin_dir, "--config", config_dir, "--out", out_dir, "--no-plots"],
                           capture_output=True, text=True, timeout=600)
    print(first.stdout[-2000:], first.stderr[-2000:])
    assert first.returncode == 0, f"the first run did not pass (exit {first.returncode})"
    run_dir = first.stdout.strip().splitlines()[-1].split()[-1]
    replay = subprocess.run([sys.executable, SOAK, "replay", run_dir], capture_output=True, text=True, timeout=600)
    print(replay.stdout[-2000:], replay.stderr[-2000:])
    replayed = [d for d in os.listdir(out_dir) if os.path.isfile(os.path.join(out_dir, d, "replay.json"))]
    assert len(replayed) == 1, replayed
    result = json.load(open(os.path.join(out_dir, replayed[0], "replay.json")))
    summary = json.load(open(os.path.join(out_dir, replayed[0], "summary.json")))
    print(json.dumps(result))
    assert summary["verdict"] == "PASS", summary["failures"]
    first_step, last_step = result["compared_steps"]
    assert first_step <= round(T0_S / STEP_S) and last_step >= round((T0_S + DURATION_S) / STEP_S), result
    assert result["first_difference"] is None, result["first_difference"]
    assert replay.returncode == 0, replay.returncode


if __name__ == "__main__":
    main(*sys.argv[1:4])
