"""Soak profiles (config/profiles/*.yaml): load and validate, expand periodic sections, merge config
overrides. Pure functions except load_profile/run_config, which read and write files."""
import math
import os
import shutil

import yaml

from . import config as project_config

# kill: SIGKILL, restarted for_s later; pause: SIGSTOP, SIGCONT for_s later (simulated seconds).
# The plant and the recorder are paused for for_wall_s of wall time instead: a paused plant stops the
# simulated clock, and one recording cannot span a recorder restart. Their kills are in the restart
# matrix (tests/failover/restart_test.py), which does not need one continuous recording.
FAULT_ACTIONS = {"kill", "pause"}
FAULT_TARGETS = {"dive-autopilot", "dive-watchdog"}
WALL_PAUSE_TARGETS = {"dive-plant", "dive-record"}
# Files of the config directory a profile may override (the services validate the result).
CONFIG_FILES = {"plant.yaml", "autopilot.yaml", "services.yaml", "watchdog.yaml"}
PASS_KEYS = {"max_detection_s", "max_settled_error_m", "max_beyond_target_m", "max_pitch_deg", "final_mode", "max_backup_fraction", "max_fallbacks", "max_lost_samples",
             "expect_fallback", "min_depth_m", "max_depth_m", "settle_after_s",
             "max_plane_rate_rms_degps", "max_plant_overruns", "max_state_write_errors"}
# A gust step's heave force (N) and pitch moment (N m), as the plant's --environment file takes them.
GUST_FORCE_KEYS = ("force_z_n", "moment_m_nm")
# The imperial keys they replaced (slug ft/s^2, slug ft^2/s^2), refused with the new name.
RETIRED_GUST_KEYS = {"force_z": "force_z_n", "moment_m": "moment_m_nm"}
KNOWN_KEYS = {"name", "initial_depth_m", "disturbance", "commands", "pass", "nonlinear", "gusts", "sensor", "faults",
              "config"}


class ProfileError(Exception):
    pass


def merged(base, overrides):
    """base with overrides merged in, key by key into nested mappings."""
    out = dict(base or {})
    for k, v in overrides.items():
        out[k] = merged(out.get(k), v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


def expand(section, items_key, duration_s):
    """The items of a periodic profile section ({period_s, <items_key>: [{at_s, ...}]}) repeated
    every period_s (0 = once) over duration_s, each with its absolute at_s, in time order."""
    items, period, out, k = section.get(items_key, []), section.get("period_s", 0), [], 0
    while items:
        batch = [dict(c, at_s=k * period + c["at_s"]) for c in items if k * period + c["at_s"] < duration_s]
        if not batch:
            break
        out += batch
        k += 1
        if period <= 0:
            break
    return sorted(out, key=lambda c: c["at_s"])


def accepted_depth_range_m(config_dir):
    """(min, max) depth the autopilot accepts as a reference, from services.yaml autopilot.min/max_depth_m:
    the depth range has one home, the autopilot's config. A bound the file leaves to the autopilot's
    default is None (not checked here; the autopilot refuses such a command and the soak fails)."""
    ap = project_config.load("services.yaml", config_dir).get("autopilot", {})
    return ap.get("min_depth_m"), ap.get("max_depth_m")


def validate_profile(p, path, depth_range_m):
    """Raises ProfileError naming path and key for the first bad entry of the parsed profile p."""
    if not isinstance(p, dict):
        raise ProfileError(f"{path}: must be a mapping")
    for k in p:
        if k not in KNOWN_KEYS:
            raise ProfileError(f"{path}: '{k}' is not a known key ({', '.join(sorted(KNOWN_KEYS))})")
    for k in p.get("pass", {}):
        if k not in PASS_KEYS:
            raise ProfileError(f"{path}: 'pass.{k}' is not a known key ({', '.join(sorted(PASS_KEYS))})")
    seq = p.get("commands", {}).get("sequence", [])
    if not seq or not all(isinstance(c, dict) and {"at_s", "depth_m"} <= set(c) for c in seq):
        raise ProfileError(f"{path}: 'commands.sequence' needs items {{at_s, depth_m}}")
    lo, hi = depth_range_m
    for i, c in enumerate(seq):
        d = c["depth_m"]
        if not (isinstance(d, (int, float)) and math.isfinite(d) and (lo is None or d >= lo)
                and (hi is None or d <= hi)):
            raise ProfileError(f"{path}: 'commands.sequence[{i}].depth_m' must be in [{lo}, {hi}] m "
                               f"(services.yaml autopilot.min/max_depth_m)")
    for i, g in enumerate(p.get("gusts", {}).get("steps", [])):
        for old, new in RETIRED_GUST_KEYS.items():
            if isinstance(g, dict) and old in g:
                raise ProfileError(f"{path}: 'gusts.steps[{i}].{old}' was removed: profiles are in SI: use {new}")
        if not (isinstance(g, dict) and {"at_s", "duration_s"} <= set(g) <= {"at_s", "duration_s", *GUST_FORCE_KEYS}):
            raise ProfileError(f"{path}: 'gusts.steps[{i}]' needs {{at_s, duration_s}} and optional "
                               f"{', '.join(GUST_FORCE_KEYS)}")
    for i, f in enumerate(p.get("faults", {}).get("events", [])):
        if isinstance(f, dict) and f.get("target") in WALL_PAUSE_TARGETS:
            if not (f.get("action") == "pause" and isinstance(f.get("at_s"), (int, float))
                    and isinstance(f.get("for_wall_s"), (int, float)) and 0 < f["for_wall_s"] <= 60
                    and set(f) <= {"at_s", "action", "target", "for_wall_s"}):
                raise ProfileError(f"{path}: 'faults.events[{i}]' on {f['target']} needs action pause, at_s and "
                                   f"for_wall_s in (0, 60]")
            continue
        if not (isinstance(f, dict) and f.get("action") in FAULT_ACTIONS and f.get("target") in FAULT_TARGETS
                and isinstance(f.get("at_s"), (int, float)) and isinstance(f.get("for_s"), (int, float))
                and f["for_s"] > 0 and set(f) <= {"at_s", "action", "target", "for_s"}):
            raise ProfileError(f"{path}: 'faults.events[{i}]' needs at_s, for_s > 0, action in {sorted(FAULT_ACTIONS)}, "
                               f"target in {sorted(FAULT_TARGETS)}")
    for name, overrides in p.get("config", {}).items():
        if name not in CONFIG_FILES or not isinstance(overrides, dict):
            raise ProfileError(f"{path}: 'config.{name}' must be one of {sorted(CONFIG_FILES)} with a mapping of keys")
    scale = p.get("disturbance", {}).get("scale", 0)
    if not (isinstance(scale, (int, float)) and scale >= 0):
        raise ProfileError(f"{path}: 'disturbance.scale' must be >= 0")
    return p


def load_profile(path, config_dir=project_config.CONFIG_DIR):
    try:
        with open(path) as f:
            p = yaml.safe_load(f)
    except (OSError, yaml.YAMLError) as e:
        raise ProfileError(f"{path}: {e}")
    return validate_profile(p, path, accepted_depth_range_m(config_dir))


def run_config(config_dir, overrides, run_dir):
    """The config directory the services use: config_dir itself, or, when the profile overrides keys,
    a copy in the run folder with them merged in (so the run records exactly what it flew)."""
    if not overrides:
        return config_dir
    target = os.path.join(run_dir, "config")
    shutil.copytree(config_dir, target)
    for name, values in overrides.items():
        path = os.path.join(target, name)
        with open(path) as f:
            base = yaml.safe_load(f) or {}
        with open(path, "w") as f:
            f.write(f"# {name} with the overrides of the soak profile merged in\n")
            yaml.safe_dump(merged(base, values), f, sort_keys=False)
    return target


def environment_file(profile, duration_s, path):
    """Writes the plant's --environment file (gusts from the plant's start, sensor model) for a profile
    that has gusts or a sensor section; returns path, or None when it has neither."""
    if "gusts" not in profile and "sensor" not in profile:
        return None
    # Gust times count from the plant's start (the first command follows within seconds).
    steps = [{k: g[k] for k in ("duration_s", *GUST_FORCE_KEYS) if k in g} | {"start_s": g["at_s"]}
             for g in expand(profile.get("gusts", {}), "steps", duration_s + 600)]
    with open(path, "w") as f:
        yaml.safe_dump({"gusts": steps, "sensor": profile.get("sensor", {})}, f)
    return path
