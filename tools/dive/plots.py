"""plots.png of a soak run: depth and reference, pitch, heave, pitch rate, planes, estimates, mode."""
import math
import os

from .names import MODES


def plot(run_dir, states, status, timeline, t0, schedule):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    step = max(1, len(states) // 20000)
    st = states[::step]
    t = [float(r["sim_time_s"]) - t0 for r in st]
    wanted = {r["step"] for r in st}
    by_step = {r["step"]: r for r in status if r["step"] in wanted}  # the status answering each plotted state
    fig, ax = plt.subplots(7, 1, figsize=(11, 17), sharex=True)
    ax[0].plot(t, [float(r["depth_m"]) for r in st], label="depth h")
    ts = [float(s["sim_time_s"]) - t0 for s in st if s["step"] in by_step]
    ax[0].plot(ts, [float(by_step[s["step"]]["reference_depth_m"]) for s in st if s["step"] in by_step], "--",
               label="reference h_r")
    ax[0].step([a - t0 for a, _ in schedule], [d for _, d in schedule], where="post", alpha=0.4, label="target h*")
    ax[0].set_ylabel("depth (m)")
    ax[0].invert_yaxis()
    ax[0].legend(loc="best", fontsize=8)
    ax[1].plot(t, [math.degrees(float(r["pitch_rad"])) for r in st])
    ax[1].set_ylabel("pitch θ (deg)")
    ax[2].plot(t, [float(r["heave_velocity_mps"]) for r in st])
    ax[2].set_ylabel("heave w (m/s)")
    ax[3].plot(t, [math.degrees(float(r["pitch_rate_radps"])) for r in st])
    ax[3].set_ylabel("pitch rate Q (deg/s)")
    ax[4].plot(t, [math.degrees(float(r["bow_applied_rad"])) for r in st], label="δB bow")
    ax[4].plot(t, [math.degrees(float(r["stern_applied_rad"])) for r in st], label="δS stern")
    ax[4].set_ylabel("planes (deg)")
    ax[4].legend(loc="best", fontsize=8)
    for key in ("omega1", "omega2", "mu1", "mu2", "sigma1", "sigma2"):
        ax[5].plot(ts, [float(by_step[s["step"]][key]) for s in st if s["step"] in by_step], label=key, lw=0.8)
    ax[5].set_ylabel("estimates")
    ax[5].legend(loc="best", fontsize=7, ncol=3)
    level = {m: i for i, m in enumerate(MODES)}
    mt = [max(0.0, a - t0) for a, _, _, _ in timeline] + [t[-1] if t else 0]
    mv = [level[m] for _, m, _, _ in timeline]
    if mv:
        ax[6].step(mt, mv + [mv[-1]], where="post")
    ax[6].set_yticks(range(len(MODES)), MODES)
    ax[6].set_ylabel("watchdog mode")
    ax[6].set_xlabel("simulated time (s)")
    fig.tight_layout()
    fig.savefig(os.path.join(run_dir, "plots.png"), dpi=80)


def plot_campaign(path, rows, crossing):
    """P(fallback) with its 95 % Wilson interval, and the settled-error and max-pitch percentiles, against
    the sea state: the campaign's figure (docs/campaign.md)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    x = [r["scale"] for r in rows]
    fig, ax = plt.subplots(3, 1, figsize=(8, 10), sharex=True)
    p = [r["p_fallback"] for r in rows]
    # max(0, ...): at 0 or n of n the Wilson end can sit a rounding error beyond the point estimate.
    low = [max(0.0, r["p_fallback"] - r["p_fallback_95"][0]) for r in rows]
    high = [max(0.0, r["p_fallback_95"][1] - r["p_fallback"]) for r in rows]
    ax[0].errorbar(x, p, yerr=[low, high], fmt="o-", capsize=4, label="P(fallback), 95 % Wilson interval")
    if any(r.get("never_handed_over") for r in rows):
        lost = [r["p_control_lost"] for r in rows]
        ax[0].errorbar(x, lost, yerr=[[max(0.0, v - r["p_control_lost_95"][0]) for v, r in zip(lost, rows)],
                                      [max(0.0, r["p_control_lost_95"][1] - v) for v, r in zip(lost, rows)]],
                       fmt="s--", capsize=3, alpha=0.7, label="P(control lost): fallback or never handed over")
    if crossing.get("p50") is not None:
        ax[0].axvline(crossing["p50"], color="grey", ls="--", label=f"50 % at {crossing['p50']:.2f}x")
    ax[0].set_ylim(-0.02, 1.02)
    ax[0].set_ylabel("P(watchdog takes over)")
    ax[0].legend(loc="upper left")
    for axis, key, unit in ((ax[1], "settled_error_m", "settled error (m)"), (ax[2], "max_pitch_deg", "max |pitch| (deg)")):
        for q, style in (("p50", "o-"), ("p95", "s--"), ("p99", "^:")):
            axis.plot(x, [r[key][q] for r in rows], style, label=q)
        interval = [r.get(key.replace("_m", "_p50_95_m")) for r in rows] if key == "settled_error_m" else []
        if interval and all(interval):
            mid = [r[key]["p50"] for r in rows]
            axis.errorbar(x, mid, yerr=[[max(0.0, m - i["low"]) for m, i in zip(mid, interval)],
                                        [max(0.0, i["high"] - m) for m, i in zip(mid, interval)]],
                          fmt="none", capsize=3, color="C0", label="p50, 95 % order-statistic interval")
        axis.set_ylabel(unit)
        axis.legend(loc="upper left")
    ax[2].set_xlabel("sea state (multiple of the paper's Table 5 disturbance)")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path
