"""The project's YAML config (config/*.yaml) as the tooling needs it: read with yaml, never scraped."""
import os

import yaml

from . import ROOT

CONFIG_DIR = os.path.join(ROOT, "config")


def load(name, config_dir=CONFIG_DIR):
    """config_dir/name parsed (a mapping; {} for an empty file)."""
    with open(os.path.join(config_dir, name)) as f:
        return yaml.safe_load(f) or {}


def section(name, key, config_dir=CONFIG_DIR):
    """One top-level section of a config file; KeyError naming the file when it is missing."""
    data = load(name, config_dir)
    if key not in data:
        raise KeyError(f"{os.path.join(config_dir, name)}: no '{key}' section")
    return data[key]
