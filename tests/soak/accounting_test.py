"""Sample accounting in lockstep soaks (tools/dive-soak, docs/soak.md "Sample accounting"):
  clean  a short dive: every writer of every reliable topic has recorded = written, the verdict PASSES;
  pause  the same dive with dive-record stopped (SIGSTOP) for 8 s of wall time: the writers go on past
         their history, the recorder comes back to gaps and the verdict FAILS on lost samples;
  restart  the same dive with the autopilot and then the watchdog killed and restarted: as clean, the
         restarted processes' writers included (they wait for the recorder before their first write).
Usage: accounting_test.py {clean,pause,restart} BIN_DIR CONFIG_DIR OUT_DIR"""
import glob
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SOAK = os.path.join(HERE, "..", "..", "tools", "dive-soak")
DURATION_S = 120
# The stalled recorder's run: the plant's lockstep back-pressure waits 0.1 s for it every 256 states, so the
# 8 s stop lets the plant write 80 x 256 = 20,480 states (410 s of vehicle time from the stop at 40 s),
# well past the writers' 4096-sample history (config/qos.yaml, services.yaml plant.lockstep_ack_*).
PAUSE_DURATION_S = 600


def soak(case, bin_dir, config, out):
    profile = os.path.join(HERE, "profiles", f"record-{case}.yaml")
    # Restarts at plant hold points (--sequenced): in plain lockstep a fault lands at the runner's next
    # progress sample, on a loaded machine tens of simulated seconds late, and a kill and its restart can
    # fall on the same sample.
    sequenced = ["--sequenced"] if case == "restart" else []
    r = subprocess.run([sys.executable, SOAK, "run", profile, "--mode", "lockstep", *sequenced,
                        "--duration-s", str(PAUSE_DURATION_S if case == "pause" else DURATION_S), "--out", out, "--no-plots", "--bin-dir", bin_dir,
                        "--config", config],
                       capture_output=True, text=True, timeout=600)
    print(r.stdout[-4000:], r.stderr[-2000:])
    runs = sorted(glob.glob(os.path.join(out, f"record-{case}-lockstep-*", "summary.json")))
    assert runs, f"no summary.json under {out} (exit {r.returncode})"
    with open(runs[-1]) as f:
        return r.returncode, json.load(f)


def main():
    case, bin_dir, config, out = sys.argv[1:5]
    rc, s = soak(case, bin_dir, config, os.path.join(out, case))
    acc = s["sample_accounting"]
    if case in ("clean", "restart"):
        assert rc == 0 and s["verdict"] == "PASS", (rc, s["failures"])
        for topic, a in acc.items():
            if a["reliable"] and not a.get("exclusive"):
                for w in a["writers"]:
                    assert w["recorded"] == w["written"], (topic, w)
        states = acc["dive/vehicle_state"]
        assert states["written"] > DURATION_S and states["missing"] == 0, states
        if case == "restart":  # the restarted processes' writers are in the accounting, and clean (above)
            for topic in ("dive/autopilot_status", "dive/supervisor_event"):
                assert len(acc[topic]["writers"]) >= 2, (topic, acc[topic])
    else:
        assert rc == 1 and s["verdict"] == "FAIL", (rc, s["failures"])
        lost = [f for f in s["failures"] if " missing" in f]
        assert any(f.startswith("dive/vehicle_state:") for f in lost), s["failures"]
        assert s["lost_samples_reliable_topics"] > 0
    print(f"accounting {case}: passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
