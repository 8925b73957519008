"""Data handling of `dive-sim robustness --json` for tools/plot-robustness (pure; matplotlib only in plot())."""
import json


def load(path):
    with open(path) as f:
        return json.load(f)


def curve_series(report, quantity):
    """{controller: (x, Ts or None where control is lost, held flags)} of the curves of `quantity`
    ("actuator delay", "sensor delay", "plane rate"), x ascending."""
    out = {}
    for c in report.get("curves", []):
        if c["quantity"] != quantity:
            continue
        pts = sorted(c["points"], key=lambda p: p["x"])
        xs = [p["x"] for p in pts]
        held = [bool(p["stats"]["held"]) for p in pts]
        ts = [p["stats"]["settling_time_s"] if h else None for p, h in zip(pts, held)]
        out[c["controller"]] = (xs, ts, held)
    return out


def margins(report, case, channel):
    """{controller: margin_s} for one case and delay channel (None where the search found no loss)."""
    return {d["controller"]: (d["margin_s"] if d["bounded"] else None)
            for d in report.get("delay_margin", []) if d["case"] == case and d["channel"] == channel}


def unlimited_ts(report, case):
    """{controller: Ts without a rate limit} for one case."""
    return {r["controller"]: r["unlimited"]["settling_time_s"]
            for r in report.get("rate_limit", []) if r["case"] == case and r["unlimited"]["held"]}


def noise_series(report):
    """{controller: {"multiple": [...], "rms_ft": [...], "max_ft": [...], "bow_rate": [...], "stern_rate": [...]}},
    multiples ascending."""
    out = {}
    for n in sorted(report.get("noise", []), key=lambda n: n["multiple"]):
        s = out.setdefault(n["controller"], {"multiple": [], "rms_ft": [], "max_ft": [], "bow_rate": [],
                                             "stern_rate": [], "held": []})
        st = n["stats"]
        s["multiple"].append(n["multiple"])
        s["rms_ft"].append(st["settled_rms_ft"])
        s["max_ft"].append(st["settled_max_ft"])
        s["bow_rate"].append(st["rms_bow_rate_degps"])
        s["stern_rate"].append(st["rms_stern_rate_degps"])
        s["held"].append(bool(st["held"]))
    return out


def plot(report, out_dir):
    """Writes robustness-delay.png, robustness-rate.png and robustness-noise.png into out_dir; returns the paths."""
    import os
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    case = report["cases"][0]["label"]
    paths = []

    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
    for ax, channel in zip(axes, ["actuator", "sensor"]):
        for name, (xs, ts, held) in curve_series(report, channel + " delay").items():
            line, = ax.plot(xs, [t if t is not None else float("nan") for t in ts], "o-", ms=3, label=name)
            lost = [x for x, h in zip(xs, held) if not h]
            top = max([t for t in ts if t is not None] or [0.0])
            ax.plot(lost, [top * 1.05] * len(lost), "x", color=line.get_color())
            m = margins(report, case, channel).get(name)
            if m is not None:
                ax.axvline(m, color=line.get_color(), ls=":", lw=1)
        ax.set_xlabel(f"{channel} delay (s)")
        ax.set_ylabel("Ts (s); x = control lost")
        ax.set_title(f"{case}: {channel} delay (dotted: margin)")
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
    fig.tight_layout()
    paths.append(os.path.join(out_dir, "robustness-delay.png"))
    fig.savefig(paths[-1], dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(7, 4.5))
    tol = report["options"]["ts_tolerance"]
    for name, (xs, ts, held) in curve_series(report, "plane rate").items():
        line, = ax.semilogx(xs, [t if t is not None else float("nan") for t in ts], "o-", ms=3, label=name)
        t0 = unlimited_ts(report, case).get(name)
        if t0 is not None:
            ax.axhspan(t0 * (1 - tol), t0 * (1 + tol), color=line.get_color(), alpha=0.12)
    ax.set_xlabel("plane rate limit (deg/s)")
    ax.set_ylabel("Ts (s)")
    ax.set_title(f"{case}: Ts against the plane rate (band: +-{tol * 100:g} % of unlimited)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, which="both")
    fig.tight_layout()
    paths.append(os.path.join(out_dir, "robustness-rate.png"))
    fig.savefig(paths[-1], dpi=110)
    plt.close(fig)

    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
    for name, s in noise_series(report).items():
        axes[0].plot(s["multiple"], s["rms_ft"], "o-", label=name)
        axes[1].plot(s["multiple"], s["stern_rate"], "o-", label=name + " stern")
        axes[1].plot(s["multiple"], s["bow_rate"], "s--", label=name + " bow")
    axes[0].set_xlabel("sensor noise (x sensor-noise profile sigmas)")
    axes[0].set_ylabel("settled RMS |h - h*| (ft)")
    axes[1].set_xlabel("sensor noise (x sensor-noise profile sigmas)")
    axes[1].set_ylabel("RMS applied plane rate (deg/s)")
    axes[1].set_yscale("symlog", linthresh=0.01)
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    axes[0].set_title(f"{report['noise_case']}: settled error")
    axes[1].set_title("plane activity")
    fig.tight_layout()
    paths.append(os.path.join(out_dir, "robustness-noise.png"))
    fig.savefig(paths[-1], dpi=110)
    plt.close(fig)
    return paths
