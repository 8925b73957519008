"""A Monte-Carlo campaign (issue 13): N seeds per sea state, and what the runs say together. This module is
the pure part: the grid, and the aggregation of the runs into one row per sea state.

Two sources of runs, one report:
- lockstep: each run a `dive-soak run` of one profile against the real services (its summary.json). It
  answers for the DDS system as shipped (deadlines, the pairing of status and state, the mission), at tens
  of seconds a run, and lockstep runs are not yet repeatable seed for seed.
- batch: `dive-sim campaign --json FILE`, the same pure objects (World, DepthAutopilot, the watchdog lane's
  Supervisor, BackupController and envelope) in one process, DDS fixed at "every sample on time"
  (common/sim/batch_watchdog.hpp). Deterministic per seed and thousands of times cheaper: the one to draw
  P(fallback) against the sea state with many seeds (docs/campaign.md). summary_from_batch() turns each of
  its runs into the summary the rows are made of."""
from collections import Counter

from . import stats

MODES = ("NOMINAL", "BACKUP", "SAFE")


def grid(scales, seeds, first_seed=1):
    """[(scale, seed)] for every sea state and seed; seeds first_seed .. first_seed + seeds - 1 at each."""
    return [(scale, first_seed + i) for scale in scales for i in range(seeds)]


def fell_back(summary):
    """A run fell back when the watchdog took the planes (BACKUP or SAFE) at any time after start-up."""
    return bool(summary.get("fallback_entries"))


def summary_from_batch(run):
    """A `dive-sim campaign` run (one entry of its JSON "runs") as the summary a lockstep run writes: the
    keys cell() reads. A batch run has no DDS samples to lose (lost_samples_reliable_topics absent)."""
    entries = []
    if run["fell_back"]:
        entries.append({"sim_time_s": run["first_fallback_s"], "reason": run["first_fallback_reason"]})
    return {"fallback_entries": entries, "simulated_s": run["simulated_s"],
            "max_settled_error_m": run["max_settled_error_m"], "max_pitch_deg": run["max_pitch_deg"],
            "time_in_mode_s": dict(run["time_in_mode_s"]), "final_mode": run["final_mode"],
            "handed_over": run["handed_over"]}


def load_batch(doc):
    """A `dive-sim campaign --json` document -> [(scale, seed, summary)] for aggregate()."""
    return [(r["scale"], r["seed"], summary_from_batch(r)) for r in doc["runs"]]


def cell(scale, summaries):
    """One sea state's row from its runs' summaries."""
    n = len(summaries)
    k = sum(1 for s in summaries if fell_back(s))
    low, high = stats.wilson_interval(k, n)
    simulated = sum(s["simulated_s"] for s in summaries)
    time_in_mode = {m: sum(s["time_in_mode_s"].get(m, 0.0) for s in summaries) for m in MODES}
    # Control lost: a fallback, or a law never handed the planes after start-up (at high seas the hand-over
    # itself comes late or never, and a law that never drives cannot fall back).
    lost = sum(1 for s in summaries if fell_back(s) or s.get("handed_over") is False)
    lost_low, lost_high = stats.wilson_interval(lost, n)
    reasons = Counter(s["fallback_entries"][0]["reason"] for s in summaries if fell_back(s))
    dropped = [s["lost_samples_reliable_topics"] for s in summaries if "lost_samples_reliable_topics" in s]
    return {
        "scale": scale, "runs": n, "fallbacks": k, "p_fallback": k / n, "p_fallback_95": [low, high],
        "settled_error_m": stats.spread([s["max_settled_error_m"] for s in summaries]),
        "settled_error_p50_95_m": stats.quantile_interval([s["max_settled_error_m"] for s in summaries], 50),
        "max_pitch_deg": stats.spread([s["max_pitch_deg"] for s in summaries]),
        "time_in_mode_fraction": {m: (v / simulated if simulated else 0.0) for m, v in time_in_mode.items()},
        "lost_samples": sum(dropped) if dropped else None,  # None: batch runs, no DDS samples to lose
        "first_fallback_reasons": dict(sorted(reasons.items())),
        "never_handed_over": sum(1 for s in summaries if s.get("handed_over") is False),
        "control_lost": lost, "p_control_lost": lost / n, "p_control_lost_95": [lost_low, lost_high],
    }


def aggregate(results):
    """results: [(scale, seed, summary)] -> rows by ascending scale, and where P(fallback) crosses 50 %."""
    by_scale = {}
    for scale, _seed, summary in results:
        by_scale.setdefault(scale, []).append(summary)
    rows = [cell(scale, by_scale[scale]) for scale in sorted(by_scale)]
    scales = [r["scale"] for r in rows]
    crossing = {}
    for prefix, key in (("", "p_fallback"), ("lost_", "p_control_lost")):
        crossing[prefix + "p50"] = stats.crossing(scales, [r[key] for r in rows])
        crossing[prefix + "p50_low"] = stats.crossing(scales, [r[key + "_95"][1] for r in rows])
        crossing[prefix + "p50_high"] = stats.crossing(scales, [r[key + "_95"][0] for r in rows])
    return rows, crossing


def markdown(rows, crossing):
    lines = ["| sea state (x Table 5) | runs | fallbacks | P(fallback) | 95 % Wilson | settled error p50 / p95 / p99 (m) "
             "| max pitch p50 / p95 / p99 (deg) | time NOMINAL / BACKUP / SAFE | lost samples |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        e, p, t = r["settled_error_m"], r["max_pitch_deg"], r["time_in_mode_fraction"]
        lines.append(f"| {r['scale']:g} | {r['runs']} | {r['fallbacks']} | {r['p_fallback']:.2f} | "
                     f"{r['p_fallback_95'][0]:.2f}-{r['p_fallback_95'][1]:.2f} | "
                     f"{e['p50']:.3f} / {e['p95']:.3f} / {e['p99']:.3f} | {p['p50']:.2f} / {p['p95']:.2f} / {p['p99']:.2f} | "
                     f"{t['NOMINAL']:.3f} / {t['BACKUP']:.3f} / {t['SAFE']:.3f} | "
                     f"{'-' if r['lost_samples'] is None else r['lost_samples']} |")

    def fmt(x):
        return "not within the grid" if x is None else f"{x:.2f}x"
    lines.append("")
    lines.append(f"P(fallback) reaches 50 % at {fmt(crossing['p50'])} (from the intervals: between "
                 f"{fmt(crossing['p50_low'])} and {fmt(crossing['p50_high'])}).")
    if any(r.get("never_handed_over") for r in rows) and crossing.get("lost_p50", crossing["p50"]) is not None:
        lines.append("")
        lines.append("Control lost (a fallback, or the law never handed the planes): per sea state " + ", ".join(
            f"{r['scale']:g}x {r['control_lost']}/{r['runs']} ({r['p_control_lost_95'][0]:.2f}-{r['p_control_lost_95'][1]:.2f})"
            for r in rows if r["control_lost"]) + f"; 50 % at {fmt(crossing.get('lost_p50'))} (between "
            f"{fmt(crossing.get('lost_p50_low'))} and {fmt(crossing.get('lost_p50_high'))}).")
    reasons = [(r["scale"], r["first_fallback_reasons"]) for r in rows if r.get("first_fallback_reasons")]
    if reasons:
        lines.append("")
        lines.append("First fallback reason per sea state: " + "; ".join(
            f"{scale:g}x " + ", ".join(f"{name} {n}" for name, n in found.items()) for scale, found in reasons) + ".")
    never = [(r["scale"], r["never_handed_over"]) for r in rows if r.get("never_handed_over")]
    if never:
        lines.append("")
        lines.append("Runs where the watchdog never handed the planes to the law after start-up (not counted as "
                     "fallbacks): " + ", ".join(f"{scale:g}x {n}" for scale, n in never) + ".")
    return "\n".join(lines)
