"""Soak profiles: expansion of periodic sections, merge of config overrides, validation."""
import glob
import os

import pytest

from dive import ROOT
from dive import profile as pr

RANGE = (0.0, 299.0)


def test_expand_once_when_period_is_zero():
    section = {"sequence": [{"at_s": 30, "depth_m": 10}, {"at_s": 10, "depth_m": 5}]}
    assert pr.expand(section, "sequence", 100) == [{"at_s": 10, "depth_m": 5}, {"at_s": 30, "depth_m": 10}]


def test_expand_repeats_every_period_up_to_the_duration():
    section = {"period_s": 600, "sequence": [{"at_s": 0, "depth_m": 20}, {"at_s": 300, "depth_m": 0}]}
    got = pr.expand(section, "sequence", 1500)
    assert [(c["at_s"], c["depth_m"]) for c in got] == [(0, 20), (300, 0), (600, 20), (900, 0), (1200, 20)]


def test_expand_drops_items_at_or_after_the_end_and_handles_empty():
    assert pr.expand({"sequence": [{"at_s": 100, "depth_m": 1}]}, "sequence", 100) == []
    assert pr.expand({}, "sequence", 100) == []


def test_merged_goes_key_by_key_into_nested_mappings():
    base = {"detectors": {"a": 1, "b": 2}, "modes": {"x": 1}}
    got = pr.merged(base, {"detectors": {"b": 3, "c": 4}, "new": 5})
    assert got == {"detectors": {"a": 1, "b": 3, "c": 4}, "modes": {"x": 1}, "new": 5}
    assert base == {"detectors": {"a": 1, "b": 2}, "modes": {"x": 1}}  # not modified


def test_merged_replaces_a_scalar_with_a_mapping_and_back():
    assert pr.merged({"k": 1}, {"k": {"a": 1}}) == {"k": {"a": 1}}
    assert pr.merged({"k": {"a": 1}}, {"k": 2}) == {"k": 2}
    assert pr.merged(None, {"k": 2}) == {"k": 2}


def good():
    return {"name": "t", "commands": {"sequence": [{"at_s": 0, "depth_m": 10}]}}


@pytest.mark.parametrize("change, key", [
    (lambda p: p.update(bogus=1), "'bogus' is not a known key"),
    (lambda p: p.update({"pass": {"max_nothing": 1}}), "'pass.max_nothing'"),
    (lambda p: p["commands"].update(sequence=[]), "'commands.sequence'"),
    (lambda p: p["commands"]["sequence"][0].update(depth_m=float("nan")), "'commands.sequence[0].depth_m'"),
    (lambda p: p["commands"]["sequence"][0].update(depth_m=300.0), "[0.0, 299.0] m"),
    (lambda p: p["commands"]["sequence"][0].update(depth_m=-1.0), "'commands.sequence[0].depth_m'"),
    (lambda p: p.update(gusts={"steps": [{"at_s": 1}]}), "'gusts.steps[0]'"),
    (lambda p: p.update(gusts={"steps": [{"at_s": 1, "duration_s": 2, "force_z": 8000}]}),
     "'gusts.steps[0].force_z' was removed: profiles are in SI: use force_z_n"),
    (lambda p: p.update(gusts={"steps": [{"at_s": 1, "duration_s": 2, "moment_m": 2e5}]}), "use moment_m_nm"),
    (lambda p: p.update(faults={"events": [{"at_s": 1, "action": "kill", "target": "dive-plant", "for_s": 1}]}),
     "'faults.events[0]' on dive-plant"),
    (lambda p: p.update(faults={"events": [{"at_s": 1, "action": "explode", "target": "dive-autopilot", "for_s": 1}]}),
     "'faults.events[0]'"),
    (lambda p: p.update(config={"cyclonedds.xml": {}}), "'config.cyclonedds.xml'"),
    (lambda p: p.update(disturbance={"scale": -1}), "'disturbance.scale'"),
])
def test_a_bad_entry_names_the_file_and_the_key(change, key):
    p = good()
    change(p)
    with pytest.raises(pr.ProfileError) as e:
        pr.validate_profile(p, "x.yaml", RANGE)
    assert str(e.value).startswith("x.yaml: ") and key in str(e.value)


def test_good_profile_and_open_bounds():
    assert pr.validate_profile(good(), "x.yaml", RANGE)["name"] == "t"
    deep = good()
    deep["commands"]["sequence"][0]["depth_m"] = 1000.0
    assert pr.validate_profile(deep, "x.yaml", (None, None))  # bounds left to the autopilot's defaults


def test_depth_range_is_the_autopilots(tmp_path):
    (tmp_path / "services.yaml").write_text("autopilot:\n  min_depth_m: 2.0\n  max_depth_m: 50.0\n")
    assert pr.accepted_depth_range_m(str(tmp_path)) == (2.0, 50.0)
    (tmp_path / "services.yaml").write_text("plant: {}\n")
    assert pr.accepted_depth_range_m(str(tmp_path)) == (None, None)


@pytest.mark.parametrize("path", sorted(glob.glob(os.path.join(ROOT, "config", "profiles", "*.yaml"))))
def test_every_shipped_profile_loads(path):
    assert pr.load_profile(path)["commands"]["sequence"]


def test_run_config_merges_overrides_into_a_copy(tmp_path):
    cfg = tmp_path / "config"
    cfg.mkdir()
    (cfg / "watchdog.yaml").write_text("detectors:\n  a: 1\n  b: 2\n")
    run = tmp_path / "run"
    run.mkdir()
    assert pr.run_config(str(cfg), None, str(run)) == str(cfg)
    out = pr.run_config(str(cfg), {"watchdog.yaml": {"detectors": {"b": 5}}}, str(run))
    import yaml
    assert yaml.safe_load(open(os.path.join(out, "watchdog.yaml"))) == {"detectors": {"a": 1, "b": 5}}
    assert yaml.safe_load(open(cfg / "watchdog.yaml")) == {"detectors": {"a": 1, "b": 2}}


def test_environment_file_passes_the_gusts_in_si(tmp_path):
    # The shipped gusts profile: the paper-scale 8000 slug ft/s^2 (= lbf) and 2e5 slug ft^2/s^2 (= lbf ft)
    # written as N and N m for the plant's --environment file (1 lbf = 4.4482216152605 N, 1 ft = 0.3048 m).
    profile = pr.load_profile(os.path.join(ROOT, "config", "profiles", "gusts.yaml"))
    out = pr.environment_file(profile, 600, str(tmp_path / "environment.yaml"))
    import yaml
    steps = yaml.safe_load(open(out))["gusts"]
    assert [s["start_s"] for s in steps][:2] == [150, 450]
    assert steps[0]["force_z_n"] == pytest.approx(8000 * 4.4482216152605, rel=1e-12)
    assert steps[0]["moment_m_nm"] == pytest.approx(2e5 * 4.4482216152605 * 0.3048, rel=1e-12)
    assert steps[1]["force_z_n"] == pytest.approx(-8000 * 4.4482216152605, rel=1e-12)
    assert not {"force_z", "moment_m"} & set(steps[0])
