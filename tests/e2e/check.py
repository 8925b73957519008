#!/usr/bin/env python3
"""Number checks for tools/e2e-compose.sh (the shell drives Docker, this reads divectl's JSON).

  check.py status              < `divectl status --json`   -> "MODE REASON SINCE_NS DEPTH_M AUTOPILOT_SEEN"
  check.py table3              < `divectl depth 10 --unit ft --wait --json`  -> report; exit 1 if off
  check.py window FILE T0 T1 TARGET_M BAND
                               `divectl watch --json` lines with stamp_ns in [T0, T1]: samples, max |depth -
                               target|, modes seen, BACKUP entries; exit 1 if the depth left target +- BAND*target
                               or there are no samples.
  check.py entries FILE T0     number of NOMINAL -> BACKUP transitions in that trace from T0 on (the watchdog's
                               fault count for its latch, modes.max_auto_recoveries)
Paper targets (Table 3, h* = 10 ft, au = 1.6): Ts 120.2985 s, max bow 9.6232 deg, max stern 1.2490 deg;
tolerances 0.5 % (Ts), 2 % (bow, stern), as in tests/integration/closed_loop_dds_test.py.
"""
import json
import sys

PAPER = {"settling_time_s": (120.2985, 0.005), "max_bow_deg": (9.6232, 0.02), "max_stern_deg": (1.2490, 0.02)}


def last_json_object(text):
    """The last line of text that parses as a JSON object (divectl may print Cyclone warnings around it)."""
    for line in reversed(text.splitlines()):
        line = line.strip()
        if line.startswith("{"):
            try:
                return json.loads(line)
            except json.JSONDecodeError:
                continue
    return None


def status():
    d = last_json_object(sys.stdin.read())
    if d is None:
        print("NONE NONE 0 nan 0")
        return 0
    wd = d.get("watchdog") or {}
    plant = d.get("plant") or {}
    depth = (plant.get("state") or {}).get("depth_m", float("nan"))
    print(wd.get("mode", "NONE"), wd.get("reason", "NONE"), int(wd.get("since_ns", 0)), f"{depth:.6f}",
          1 if d.get("autopilot") else 0)
    return 0


def table3():
    d = last_json_object(sys.stdin.read())
    if d is None or not d.get("settled"):
        print(f"  no settled result from divectl: {d}")
        return 1
    ok = True
    for key, (paper, tol) in PAPER.items():
        got = d.get(key)
        if got is None:
            print(f"  {key}: missing")
            ok = False
            continue
        dev = (got - paper) / paper
        good = abs(dev) <= tol
        ok &= good
        print(f"  {key:16s} {got:10.4f}   paper {paper:9.4f}   {dev * 100:+7.3f} %  (limit +-{tol * 100:.1f} %)  "
              f"{'ok' if good else 'OUT OF TOLERANCE'}")
    print(f"  final depth {d.get('final_depth_m', float('nan')):.4f} m (target {d.get('target_depth_m')} m), "
          f"max pitch {d.get('max_pitch_deg', float('nan')):.4f} deg")
    return 0 if ok else 1


def window(path, t0, t1, target_m, band):
    t0, t1, target_m, band = int(t0), int(t1), float(target_m), float(band)
    n, worst, modes, entries, prev = 0, 0.0, [], 0, None
    with open(path, encoding="utf-8", errors="replace") as f:
        for line in f:
            line = line.strip()
            if not line.startswith("{"):
                continue
            try:
                s = json.loads(line)
            except json.JSONDecodeError:
                continue
            if not t0 <= s.get("stamp_ns", 0) <= t1:
                continue
            n += 1
            worst = max(worst, abs(s["depth_m"] - target_m))
            mode = s.get("mode", "-")
            if mode != prev:
                modes.append(mode)
                if mode == "BACKUP" and prev == "NOMINAL":  # a fault; the start-up BACKUP is none
                    entries += 1
                prev = mode
    limit = band * target_m
    print(f"samples {n}  max |depth - {target_m:.3f}| = {worst:.4f} m (limit {limit:.4f} m)  "
          f"modes {'>'.join(modes) or '-'}  backup_entries {entries}")
    return 0 if n > 0 and worst <= limit else 1


def entries(path, t0):
    """NOMINAL -> BACKUP transitions with stamp_ns >= t0: the faults the watchdog counts for its latch."""
    t0, n, prev = int(t0), 0, None
    with open(path, encoding="utf-8", errors="replace") as f:
        for line in f:
            try:
                s = json.loads(line)
            except json.JSONDecodeError:
                continue
            if not isinstance(s, dict) or s.get("stamp_ns", 0) < t0:
                continue
            mode = s.get("mode", "-")
            n += mode == "BACKUP" and prev == "NOMINAL"
            prev = mode
    print(n)
    return 0


def main(argv):
    if len(argv) >= 2 and argv[1] == "status":
        return status()
    if len(argv) >= 2 and argv[1] == "table3":
        return table3()
    if len(argv) == 4 and argv[1] == "entries":
        return entries(argv[2], argv[3])
    if len(argv) == 7 and argv[1] == "window":
        return window(*argv[2:])
    print(__doc__, file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
