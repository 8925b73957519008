#!/usr/bin/env python3
"""Issue 11: dive-sim and dive-autopilot run the same DepthAutopilot, dive-plant and dive-sim the same World.

One case flown twice -- Table 3's 10 ft step (a DepthReference of 3.048 m) through the paper's
Case-2 sea (disturbance 1, seed 7), 60 s at the plant's 50 Hz:
  - over DDS: the real dive-plant (lockstep) and dive-autopilot processes, the commands recorded by
    `lockstep_twin record`;
  - in batch: `lockstep_twin batch`, i.e. sim::run_scenario (what dive-sim runs) with every state passed
    through the same wire adapters.
The plane histories (every step's bow and stern command, as hexadecimal floats) must be identical bit
for bit: the same code on the same numbers in the same order leaves no room for a tolerance.

The reference reaches the autopilot before the plant starts (raw_publisher waits for its
acknowledgement), so the mission is set before the first state in both runs. Nothing sleeps: every
wait is a process exit or a log line with a timeout.
"""
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from dive.domain import claim_domain  # noqa: E402
from dive.harness import LogWatcher, argument_parser, service_env  # noqa: E402

STEPS, TARGET_M, DISTURBANCE, SEED = 3000, "3.048", "1", "7"


def main():
    args = argument_parser(required=("--raw-publisher", "--twin")).parse_args()
    env = service_env(args.config, claim_domain(), loopback=True)  # a test-unique domain, loopback only
    exe = lambda name: os.path.join(args.bin_dir, name, name)
    procs = []
    try:
        procs.append(subprocess.Popen([exe("dive-autopilot")], env=env))
        r = subprocess.run([args.raw_publisher, "reference", TARGET_M], env=env, capture_output=True, text=True,
                           timeout=60)
        assert r.returncode == 0, f"raw_publisher reference: rc {r.returncode}: {r.stderr}"
        recorder = subprocess.Popen([args.twin, "record", "--steps", str(STEPS), "--timeout-s", "240"], env=env,
                                    stdout=subprocess.PIPE, text=True)
        procs.append(recorder)
        log = LogWatcher(recorder.stdout, "record")
        assert log.wait_for(r"^ready$", 60), "the recorder never matched the autopilot's command writer"
        plant = subprocess.Popen([exe("dive-plant"), "--mode", "lockstep", "--max-steps", str(STEPS),
                                  "--disturbance", DISTURBANCE, "--seed", SEED], env=env)
        procs.append(plant)
        assert recorder.wait(timeout=300) == 0, f"lockstep_twin record exited with {recorder.returncode}"
        log.join(10)
        assert plant.wait(timeout=60) == 0, f"dive-plant exited with {plant.returncode}"
        dds_run = [l for l in log.lines if l != "ready"]

        b = subprocess.run([args.twin, "--config", args.config, "batch", "--steps", str(STEPS), "--target-m",
                            TARGET_M, "--disturbance", DISTURBANCE, "--seed", SEED], capture_output=True, text=True,
                           timeout=300)
        assert b.returncode == 0, f"lockstep_twin batch: rc {b.returncode}: {b.stderr}"
        batch_run = b.stdout.splitlines()

        assert len(dds_run) == STEPS and len(batch_run) == STEPS, (len(dds_run), len(batch_run))
        diff = [(d, s) for d, s in zip(dds_run, batch_run) if d != s]
        assert not diff, f"{len(diff)} of {STEPS} steps differ, first: DDS {diff[0][0]} vs batch {diff[0][1]}"
        # Not a trivial history: the planes work (in the Case-2 sea the bow peaks above the calm 9.6 deg
        # of Table 3, and stays inside its 30 deg travel).
        max_bow_deg = max(abs(float.fromhex(l.split(",")[1])) for l in batch_run) * 180.0 / 3.141592653589793
        assert 5.0 < max_bow_deg < 30.0, max_bow_deg
        print(f"{STEPS} steps identical bit for bit over DDS and in batch; max |bow| {max_bow_deg:.3f} deg")
    finally:
        for p in procs:
            if p.poll() is None:
                p.terminate()
        for p in procs:
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                p.kill()


if __name__ == "__main__":
    main()
