"""`divectl watch --json` / `divectl status --json` output as data: the last JSON object of a command's
output, the watchdog's fault entries in a trace, and the depth inside a band over a window."""
import json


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


def read_jsonl(path):
    """The JSON objects of a file of JSON lines (a line cut by a killed writer is skipped)."""
    out = []
    with open(path, encoding="utf-8", errors="replace") as f:
        for line in f:
            line = line.strip()
            if line.startswith("{"):
                try:
                    out.append(json.loads(line))
                except json.JSONDecodeError:
                    continue
    return out


def backup_entries(samples, t0_ns=0):
    """NOMINAL -> BACKUP transitions among the samples stamped at or after t0_ns: the faults the watchdog
    counts for its latch (modes.max_auto_recoveries); the start-up BACKUP is none."""
    n, prev = 0, None
    for s in samples:
        if s.get("stamp_ns", 0) < t0_ns:
            continue
        mode = s.get("mode", "-")
        n += mode == "BACKUP" and prev == "NOMINAL"
        prev = mode
    return n


def within_band(depth_m, target_m, band):
    """|depth - target| <= band * target: divectl's settle band (services.yaml cli.settle_band)."""
    return abs(depth_m - target_m) <= band * target_m


def depth_window(samples, t0_ns, t1_ns, target_m, band):
    """(ok, text): samples stamped in [t0, t1], max |depth - target|, modes seen, BACKUP entries; ok when
    there are samples and the depth never left the band."""
    window = [s for s in samples if t0_ns <= s.get("stamp_ns", 0) <= t1_ns]
    worst = max((abs(s["depth_m"] - target_m) for s in window), default=0.0)
    modes = []
    for s in window:
        if not modes or modes[-1] != s.get("mode", "-"):
            modes.append(s.get("mode", "-"))
    limit = band * target_m
    text = (f"samples {len(window)}  max |depth - {target_m:.3f}| = {worst:.4f} m (limit {limit:.4f} m)  "
            f"modes {'>'.join(modes) or '-'}  backup_entries {backup_entries(window)}")
    return bool(window) and worst <= limit, text
