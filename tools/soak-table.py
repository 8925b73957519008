#!/usr/bin/python3
"""Markdown table of soak runs for docs/soak.md, one row per run folder's summary.json.

  tools/soak-table.py build/default/tests/soak/runs/*/     (or any run folders from tools/dive-soak)
"""
import json
import os
import sys


def row(run_dir):
    with open(os.path.join(run_dir, "summary.json")) as f:
        s = json.load(f)
    modes = s["time_in_mode_s"]
    entries = s["fallback_entries"]
    reasons = sorted({e["reason"] for e in entries})
    res = s["resources"]
    rates = s.get("plane_rate_rms_degps", {})
    plane = f"{rates['bow']:.1f} / {rates['stern']:.1f}" if rates else "-"
    rss = ", ".join(f"{n.removeprefix('dive-')} {v['start']['rss_mib']}→{v['end']['rss_mib']}"
                    for n, v in res.items() if v.get("start") and v.get("end"))
    return (f"| {s['profile']} | {s['mode']} | {s['verdict']} | {s['simulated_s']:.0f} | {s['wall_s']:.0f} | "
            f"{s['max_settled_error_m']} | {s['max_pitch_deg']} | {plane} | "
            f"{modes['NOMINAL']:.0f}/{modes['BACKUP']:.0f}/{modes['SAFE']:.0f} | "
            f"{len(entries)}{' (' + ', '.join(reasons) + ')' if reasons else ''} | {len(s.get('faults', []))} | "
            f"{s['lost_samples_reliable_topics']} | {s['missed_deadlines']} | {s['plant_overruns']} | {rss} |")


def main():
    print("| profile | mode | verdict | simulated (s) | wall (s) | settled error (m) | max pitch (deg) | "
          "bow / stern RMS rate (deg/s) | "
          "NOMINAL/BACKUP/SAFE (s) | fallbacks | faults injected | lost samples | missed deadlines | "
          "plant overruns | RSS start→end (MiB) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for d in sys.argv[1:]:
        if os.path.exists(os.path.join(d, "summary.json")):
            print(row(d))


if __name__ == "__main__":
    main()
