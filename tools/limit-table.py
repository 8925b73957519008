#!/usr/bin/env python3
"""Each soak profile's pass limits beside what its runs measured: one markdown table per campaign folder.

  tools/dive-soak campaign config/profiles/calm.yaml --scales 0 --seeds 20 --duration-s 600 --out runs
  tools/limit-table.py runs/campaign-calm-<time> [more campaign folders ...] [--also RUN_DIR ...]

--also adds single runs (a `dive-soak run` folder with its summary.json, e.g. the CI hours under
build/default/tests/soak/runs) to the campaign of the same profile: the worst is then over both.

For every limit in the profile's `pass:` section, the row gives the limit, the best, median and worst value
over the runs, and limit / worst. A limit more than RATIO_FLAG times the worst measured value is marked:
it would let through a run twice as bad as any seen, so docs/soak.md gives its physical reason or it comes
down. Limits that are not magnitudes (final_mode, expect_fallback, max_lost_samples 0) show the count of runs
that met them instead."""
import argparse
import glob
import json
import os
import statistics
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__))))
from dive.verdict import DETECTION_SLACK_S, PLANT_COUNTER_LIMITS, THRESHOLDS  # noqa: E402
from dive.recording import NON_CONVERGENCE_REASONS  # noqa: E402
from dive.profile import load_profile  # noqa: E402

RATIO_FLAG = 2.0
# Checks that are not a magnitude against a bound: the table counts the runs that met them.
COUNTED = {"final_mode", "expect_fallback"}


def detection_delays_s(summary):
    """Simulated seconds from each injected autopilot fault to the fallback that caught it (the verdict's rule)."""
    delays = []
    for f in summary.get("faults", []):
        if f["target"] != "dive-autopilot":
            continue
        t = f["sim_time_s"]
        after = [e["sim_time_s"] - t for e in summary["fallback_entries"] if e["sim_time_s"] >= t - DETECTION_SLACK_S]
        delays.append(max(0.0, min(after)) if after else float("inf"))
    return delays


def figures(key, summary):
    """The run's values for one pass key (a list: detection has one per fault)."""
    if key == "max_detection_s":
        return detection_delays_s(summary)
    for k, counter in PLANT_COUNTER_LIMITS:
        if k == key:
            return [summary["plant_counters"][counter]]
    for k, figure, _ in THRESHOLDS:
        if k == key:
            return [figure(summary)]
    raise KeyError(key)


def met(key, limit, summary):
    if key == "final_mode":
        return summary["final_mode"] == limit
    if key == "expect_fallback":
        return bool({e["reason"] for e in summary["fallback_entries"]} & NON_CONVERGENCE_REASONS) == bool(limit)
    raise KeyError(key)


def table(campaign_dir, config_dir, extra_summaries=()):
    meta = json.load(open(os.path.join(campaign_dir, "campaign.json")))
    profile_path = os.path.join(config_dir, "profiles", f"{meta['profile']}.yaml")
    limits = load_profile(profile_path, config_dir).get("pass", {})
    summaries = [json.load(open(p)) for p in sorted(glob.glob(os.path.join(campaign_dir, "scale-*", "**", "summary.json"),
                                                            recursive=True))]
    extra = [x for x in extra_summaries if x.get("profile") == meta["profile"]]
    passed = sum(1 for s in summaries if s["verdict"] == "PASS")
    also = "".join(f"; and {x['simulated_s']:g} s at the profile's own seed, {x['verdict']}" for x in extra)
    summaries = summaries + extra
    lines = [f"**{meta['profile']}**: {len(summaries) - len(extra)} runs of {meta['duration_s']:g} s (seeds "
             f"{meta['first_seed']}-{meta['first_seed'] + meta['seeds'] - 1}, scale "
             f"{', '.join(f'{x:g}' for x in meta['scales'])}), {passed} PASS, {meta['wall_s']:.0f} s of wall time{also}",
             "", "| limit | value | best | median | worst | limit / worst |", "|---|---|---|---|---|---|"]
    for key, limit in limits.items():
        if key in COUNTED:
            n = sum(1 for s in summaries if met(key, limit, s))
            lines.append(f"| {key} | {limit} | | | {n}/{len(summaries)} runs met it | |")
            continue
        values = [v for s in summaries for v in figures(key, s)]
        lower_bound = key.startswith("min_")
        ordered = sorted(values, reverse=lower_bound)
        best, worst, median = ordered[0], ordered[-1], statistics.median(ordered)
        if lower_bound:
            ratio = ""  # a floor (min_depth_m): the margin is worst - limit, in metres
            margin = f"{worst - limit:+.3g} m above"
        elif worst > 0:
            ratio = limit / worst
            margin = f"{ratio:.1f}{' **> 2x**' if ratio > RATIO_FLAG else ''}"
        else:
            margin = "worst is 0" if limit == 0 else "worst is 0: **no power**"
        lines.append(f"| {key} | {limit:g} | {best:.4g} | {median:.4g} | {worst:.4g} | {margin} |")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("campaigns", nargs="+", help="campaign folders written by `dive-soak campaign`")
    ap.add_argument("--config", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "config"))
    ap.add_argument("--also", nargs="*", default=[], help="single run folders (summary.json) to count as well")
    a = ap.parse_args()
    extra = [json.load(open(p)) for d in a.also for p in glob.glob(os.path.join(d, "**", "summary.json"), recursive=True)]
    print("\n\n".join(table(d, a.config, extra) for d in a.campaigns))
    return 0


if __name__ == "__main__":
    sys.exit(main())
