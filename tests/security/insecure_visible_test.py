#!/usr/bin/env python3
"""An insecure stack says so on the wire, not only in its logs. The vehicle (realtime 5x) runs with
DIVE_INSECURE=1; then:

  - `divectl status --json` lists every party that runs without DDS Security, itself included, and each
    component's object says `secured: false` (PlantStatus, AutopilotStatus, SupervisorEvent carry it);
  - `divectl watch` prints an INSECURE line for the plant and the watchdog, and its JSON says plant_secured
    and watchdog_secured false.

The secured counterpart ("insecure": [], secured true) is asserted by security_remote_rejection.

  insecure_visible_test.py --bin-dir B --config C
"""
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from dive.harness import Vehicle, argument_parser  # noqa: E402

WATCH_LINES = 400  # lines of `divectl watch` read at most: the transient-local mode and plant status come first


def main(a):
    v = Vehicle(a.bin_dir, a.config, mode="realtime", multiplier=5, extra_env={"DIVE_INSECURE": "1"})
    try:
        v.wait_mode("NOMINAL", 90)
        s = v.status()
        print(f"divectl status: insecure {s['insecure']}; plant secured {s['plant_status']['secured']}, autopilot "
              f"secured {s['autopilot']['secured']}, watchdog secured {s['watchdog']['secured']}")
        assert s["insecure"] == ["divectl", "plant", "autopilot", "watchdog"], s["insecure"]
        assert s["plant_status"]["secured"] is False and s["autopilot"]["secured"] is False
        assert s["watchdog"]["secured"] is False and s["identity"]["insecure"] is True

        watch = subprocess.Popen([v.exe("divectl"), "watch"], env=v.env, stdout=subprocess.PIPE,
                                 stderr=subprocess.DEVNULL, text=True)
        wanted = ("this divectl runs without", "the plant runs without", "the watchdog runs without")
        lines = []
        try:
            for n, line in enumerate(watch.stdout):
                if "INSECURE" in line:
                    lines.append(line.strip())
                if all(any(w in seen for seen in lines) for w in wanted) or n >= WATCH_LINES:
                    break
        finally:
            watch.kill()
            watch.wait()
        print("divectl watch:", *lines, sep="\n  ")
        for w in wanted:
            assert any(w in seen for seen in lines), f"no INSECURE line '{w} ...': {lines}"
        latest = v.latest
        print(f"divectl watch --json: plant_secured {latest.get('plant_secured')}, watchdog_secured "
              f"{latest.get('watchdog_secured')}, secured {latest.get('secured')}")
        assert latest.get("plant_secured") is False and latest.get("watchdog_secured") is False
        assert latest.get("secured") is False
        print("insecure_visible_test: PASS")
    finally:
        v.close()


if __name__ == "__main__":
    sys.exit(main(argument_parser().parse_args()))
