#!/usr/bin/env python3
"""Watchdog failover tests with the real processes (issue 4). Thresholds come from config/watchdog.yaml:
status deadline 0.25 s, recovery 10 s, bumpless step 2 deg; the plant runs at 50 Hz x5 (4 ms wall period)."""
import math
import os
import signal
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from dive import config, envelope  # noqa: E402
from dive.harness import Vehicle, argument_parser, run_case  # noqa: E402

FT = 0.3048
DEADLINE_S, PERIOD_WALL_S, BUMPLESS_RAD = 0.25, 0.02 / 5, math.radians(2.0)


def finite(s):
    return all(math.isfinite(s[k]) for k in ("depth_m", "pitch_deg", "bow_deg", "stern_deg"))


def manoeuvre_then_fault(v, fault_sig):
    v.wait_mode("NOMINAL", 60)
    r = v.divectl("depth", "10", "--unit", "ft", "--wait", "--json", "--timeout-s", "120")
    assert r.returncode == 0, r.stderr
    # The autopilot takes the command somewhere between divectl's start and its return (discovery and
    # the acknowledgement can take a second of wall time on a loaded machine, five at x5): bracket it.
    t_before = v.samples[-1][1]["sim_time_s"]
    assert v.divectl("depth", "30", "--unit", "ft").returncode == 0
    t_after = v.samples[-1][1]["sim_time_s"]
    v.wait_for(lambda s: s["depth_m"] >= 15 * FT, 60, "depth 15 ft")
    fault_ns = time.time_ns()
    v.signal("dive-autopilot", fault_sig)
    v.wait_mode("BACKUP", 10)
    ev = v.status()["watchdog"]
    detection_s = (ev["since_ns"] - fault_ns) * 1e-9
    print(f"fault -> BACKUP in {detection_s:.3f} s ({ev['reason']}: {ev['detail']})")
    assert ev["mode"] == "BACKUP", ev
    assert detection_s <= DEADLINE_S + PERIOD_WALL_S + 0.02, detection_s
    # Take-over: from the fault until 2 s (wall) after detection the vehicle stays within 2 ft of the
    # reference-model response to the 10 -> 30 ft command, and nothing is NaN.
    v.wait_for(lambda s: True, 5, "samples")
    end_ns = ev["since_ns"] + 2_000_000_000
    v.wait_for(lambda s: time.time_ns() > end_ns, 10, "2 s after detection")
    window = v.samples_between(fault_ns, end_ns)
    assert window, "no samples during take-over"
    # The ideal response to the 10 -> 30 ft step (command generator, then reference model: (s + w)^-6 at
    # zeta 1), computed by the C++ classes themselves (tools/envelope-replay), in ft.
    model = config.section("autopilot.yaml", "autopilot", v.config)["reference_model"]
    response = envelope.ideal_response(10, 30, max(s["sim_time_s"] for s in window) - t_before + 1,
                                       model["omega1_radps"], model["zeta1"], envelope.find_tool(v.bin))

    def worst_for(t_cmd):
        return max(abs(s["depth_m"] / FT - response(s["sim_time_s"] - t_cmd)) for s in window)
    # The command time in the bracket that the vehicle's response fits best (0.02 s = one plant step).
    n = max(1, round((t_after - t_before) / 0.02))
    worst, t_cmd = min((worst_for(t_before + (t_after - t_before) * k / n), t_before + (t_after - t_before) * k / n)
                       for k in range(n + 1))
    print(f"take-over: {len(window)} samples, max |h - h_ref| = {worst:.3f} ft "
          f"(command at sim {t_cmd:.2f} s, bracket {t_before:.2f}..{t_after:.2f} s)")
    assert worst <= 2.0, worst
    assert all(finite(s) for s in window)
    return ev


def recover(v, restart):
    t0 = time.time_ns()
    restart()
    v.wait_mode("NOMINAL", 60)
    ev = v.status()["watchdog"]
    back_s = (ev["since_ns"] - t0) * 1e-9
    print(f"back to NOMINAL {back_s:.1f} s after restart ({ev['reason']}: {ev['detail']})")
    assert ev["reason"] == "RECOVERED", ev
    # recovery_s = 10 s of vehicle time = 2 s of wall time at the x5 multiplier.
    assert back_s >= 10.0 / 5, "recovery must wait for the autopilot to be healthy for recovery_s"
    # The bump, from independent evidence: the applied planes the plant reports (not the supervisor's
    # own gap) across the step where the applied command's source goes from the backup back to the
    # autopilot. The watch samples are a few plant steps apart, so the change also holds the planes'
    # own motion over those steps; it still must stay within the bumpless bound.
    v.wait_for(lambda s: s.get("command_source") not in (None, "backup", "safe"), 30, "the autopilot's planes applied")
    with v.cond:
        samples = [s for (_, s) in v.samples]
    k = max(i for i in range(1, len(samples)) if samples[i - 1].get("command_source") == "backup"
            and samples[i].get("command_source") not in ("backup", "safe"))
    before, after = samples[k - 1], samples[k]
    bump_deg = max(abs(after["bow_deg"] - before["bow_deg"]), abs(after["stern_deg"] - before["stern_deg"]))
    print(f"hand-back: applied planes {before['bow_deg']:.3f}/{before['stern_deg']:.3f} deg (backup, step "
          f"{before['step']}) -> {after['bow_deg']:.3f}/{after['stern_deg']:.3f} deg ({after['command_source']}, "
          f"step {after['step']}): change {bump_deg:.3f} deg")
    assert bump_deg <= math.degrees(BUMPLESS_RAD), bump_deg
    # No plane jump at the hand-back beyond the bumpless bound between consecutive samples.
    around = v.samples_between(ev["since_ns"] - 500_000_000, ev["since_ns"] + 1_000_000_000)
    jumps = [max(abs(a["bow_deg"] - b["bow_deg"]), abs(a["stern_deg"] - b["stern_deg"])) for a, b in zip(around, around[1:])]
    print(f"largest plane change between samples around the hand-back: {max(jumps):.3f} deg")
    assert max(jumps) <= 2.0
    v.wait_for(lambda s: abs(s["depth_m"] - 30 * FT) <= 0.02 * 30 * FT, 120, "settled at 30 ft")


def kill_and_restart(a):
    v = Vehicle(a.bin_dir, a.config)
    try:
        manoeuvre_then_fault(v, signal.SIGKILL)
        recover(v, lambda: v.start("dive-autopilot"))
    finally:
        v.close()


def freeze_and_thaw(a):
    v = Vehicle(a.bin_dir, a.config)
    try:
        manoeuvre_then_fault(v, signal.SIGSTOP)
        recover(v, lambda: v.signal("dive-autopilot", signal.SIGCONT))
    finally:
        v.close()


def disturbance_10x(a):
    # Paper Table 5: at 10x the L1 loop is not controlled. Start deep so the waves cannot lift the
    # vehicle through the surface limit, and dive 30 ft up and down until the watchdog takes over. At the
    # honest 10x sea (issue 9) one dive is not enough evidence: the calm-matrix sea legs fell back on 3 of
    # 4 dives and one CI run flew a whole seed-2 dive NOMINAL (docs/soak.md, "Honest seas"), because where
    # in the sea the command lands decides the dive, and in realtime that is wall-clock timing. The hour
    # soak at 10x falls back several times an hour, so up to max_dives dives, each held for dive_hold_s of
    # simulated time, must see a take-over (about 0.25^8 odds against, if dives were independent).
    start_m, dive_m, max_dives, dive_hold_s = 20.0, 30 * FT, 8, 120.0
    v = Vehicle(a.bin_dir, a.config, ["--disturbance", "10", "--seed", "2", "--initial-depth-m", str(start_m)])
    try:
        v.wait_mode("NOMINAL", 60)
        for dive in range(max_dives):
            target_m = start_m + dive_m if dive % 2 == 0 else start_m
            assert v.divectl("depth", f"{target_m:.4f}").returncode == 0
            t_hold_end = v.latest["sim_time_s"] + dive_hold_s
            # 120 s of simulated time is 24 s of wall time at x5; 60 s of wall time leaves room for load.
            last = v.wait_for(lambda s: s.get("mode") != "NOMINAL" or s["sim_time_s"] >= t_hold_end, 60,
                              f"dive {dive + 1} held or a take-over")
            state = last[1]
            print(f"10x: dive {dive + 1} to {target_m:.2f} m: mode {state['mode']} at sim {state['sim_time_s']:.1f} s")
            if state["mode"] != "NOMINAL":
                break
        v.wait_mode("BACKUP", 10)
        ev = v.status()["watchdog"]
        print(f"10x: fallback {ev['reason']}: {ev['detail']}")
        assert ev["reason"] in ("TRACKING_ERROR", "PREDICTION_ERROR", "SATURATION", "ESTIMATE_PINNED"), ev
        t_end = v.samples[-1][1]["sim_time_s"] + 150
        v.wait_for(lambda s: s["sim_time_s"] >= t_end, 120, "150 s more under the fallback")
        samples = [s for (_, s) in v.samples]
        assert all(finite(s) for s in samples)
        worst_pitch = max(abs(s["pitch_deg"]) for s in samples)
        depths = [s["depth_m"] for s in samples]
        entries = sum(1 for p, q in zip(samples, samples[1:]) if p["mode"] == "NOMINAL" and q["mode"] == "BACKUP")
        print(f"10x: max |pitch| {worst_pitch:.3f} deg, depth {min(depths):.2f}..{max(depths):.2f} m, "
              f"{entries} entries into BACKUP, final mode {samples[-1]['mode']}")
        assert worst_pitch < 20.0 and 0.0 <= min(depths) and max(depths) <= 300.0
        assert entries <= 3, "the latch stops the autopilot being handed the planes back again and again"
    finally:
        v.close()


def malformed_commands(a):
    # Bad requests are refused before publication and never move the mode.
    v = Vehicle(a.bin_dir, a.config)
    try:
        v.wait_mode("NOMINAL", 60)
        n = len(v.samples)
        for bad in (["nan"], ["inf"], ["-1"], ["1e6"]):
            assert v.divectl("depth", *bad).returncode == 2
        v.wait_for(lambda s: len(v.samples) > n + 200, 30, "200 more samples")
        modes = {s["mode"] for (_, s) in v.samples[n:]}
        assert modes == {"NOMINAL"}, modes
        assert all(abs(s["depth_m"]) < 1e-6 for (_, s) in v.samples[n:])
    finally:
        v.close()


CASES = [kill_and_restart, freeze_and_thaw, disturbance_10x, malformed_commands]

if __name__ == "__main__":
    sys.exit(run_case(argument_parser(CASES).parse_args(), CASES))
