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
