#!/usr/bin/env python3
"""Draws docs/img/architecture.png: the services and the topics between them (who writes, who reads), from
the table below, which docs/architecture.md prints too. Re-run after adding a topic:

  python3 tools/architecture-picture.py [--out docs/img/architecture.png]
"""
import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import FancyArrowPatch, FancyBboxPatch  # noqa: E402

# (topic, writers, readers): the permissions of tools/dive-keystore role_rules, as the services use them.
TOPICS = [
    ("vehicle_state", ["plant"], ["autopilot", "watchdog", "divectl", "record"]),
    ("hydroplane_command", ["autopilot", "watchdog"], ["plant", "divectl", "record"]),
    ("depth_reference", ["divectl", "watchdog"], ["autopilot", "record"]),
    ("autopilot_status", ["autopilot"], ["watchdog", "divectl", "record"]),
    ("supervisor_event", ["watchdog"], ["autopilot", "divectl", "record"]),
    ("operator_request", ["divectl"], ["watchdog", "record"]),
    ("plant_status", ["plant"], ["divectl", "record"]),
]
SERVICES = ["plant", "autopilot", "watchdog", "divectl", "record"]
COLOURS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#7f7f7f"]
LABEL = {"divectl": "divectl", "record": "dive-record"}


def box(ax, x, y, text, width, fc):
    ax.add_patch(FancyBboxPatch((x - width / 2, y - 0.035), width, 0.07, boxstyle="round,pad=0.008",
                                fc=fc, ec="#333", lw=1.0, zorder=3))
    ax.text(x, y, text, ha="center", va="center", fontsize=10, zorder=4)


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--out", default="docs/img/architecture.png")
    a = p.parse_args()
    fig, ax = plt.subplots(figsize=(11, 6.5))
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    ax.axis("off")
    ys = {s: 0.85 - i * 0.175 for i, s in enumerate(SERVICES)}
    ty = {t[0]: 0.92 - i * 0.14 for i, t in enumerate(TOPICS)}
    x_w, x_t, x_r = 0.1, 0.5, 0.9
    ax.text(x_w, 0.99, "writes", ha="center", fontsize=11, weight="bold")
    ax.text(x_t, 0.99, "topic (dive/...)", ha="center", fontsize=11, weight="bold")
    ax.text(x_r, 0.99, "reads", ha="center", fontsize=11, weight="bold")
    for s in SERVICES:
        name = LABEL.get(s, f"dive-{s}")
        box(ax, x_w, ys[s], name, 0.15, "#eef3f8")
        box(ax, x_r, ys[s], name, 0.15, "#eef3f8")
    for i, (topic, writers, readers) in enumerate(TOPICS):
        box(ax, x_t, ty[topic], topic, 0.24, "#fdf6e3")
        for w in writers:
            ax.add_patch(FancyArrowPatch((x_w + 0.08, ys[w]), (x_t - 0.125, ty[topic]), arrowstyle="-|>",
                                         mutation_scale=11, lw=1.3, color=COLOURS[i], zorder=2))
        for r in readers:
            ax.add_patch(FancyArrowPatch((x_t + 0.125, ty[topic]), (x_r - 0.08, ys[r]), arrowstyle="-|>",
                                         mutation_scale=11, lw=1.3, color=COLOURS[i], zorder=2))
    ax.text(0.5, -0.02, "Every topic is keyed by vehicle_id and runs over DDS Security; the permissions grant "
            "exactly these writers (tools/dive-keystore).", ha="center", fontsize=9)
    fig.savefig(a.out, dpi=110, bbox_inches="tight")
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
