"""dive.harness's shared test command line (argument_parser, run_case) and the liveness check (assert_alive)
on real child processes: a stand-in "service" that runs until its stdin closes, and one that exits 3."""
import os
import stat
import subprocess

import pytest

from dive.harness import Services, argument_parser, run_case

EXIT_CODE_OF_THE_DYING_SERVICE = 3


def passing(args):
    args.ran.append("passing")


def failing(args):
    raise AssertionError("the case's own failure")


CASES = [passing, failing]


def test_parser_requires_bin_dir_config_and_the_named_options():
    p = argument_parser(required=("--raw-publisher",))
    a = p.parse_args(["--bin-dir", "b", "--config", "c", "--raw-publisher", "r"])
    assert (a.bin_dir, a.config, a.raw_publisher) == ("b", "c", "r")
    for missing in (["--config", "c", "--raw-publisher", "r"], ["--bin-dir", "b", "--raw-publisher", "r"],
                    ["--bin-dir", "b", "--config", "c"]):
        with pytest.raises(SystemExit) as e:
            p.parse_args(missing)
        assert e.value.code == 2, missing


def test_parser_case_names_are_the_functions_names():
    p = argument_parser(CASES)
    assert p.parse_args(["failing", "--bin-dir", "b", "--config", "c"]).case == "failing"
    with pytest.raises(SystemExit):
        p.parse_args(["no_such_case", "--bin-dir", "b", "--config", "c"])


def test_run_case_runs_only_the_named_case_and_passes_its_failure_on(capsys):
    args = argument_parser(CASES).parse_args(["passing", "--bin-dir", "b", "--config", "c"])
    args.ran = []
    assert run_case(args, CASES) == 0
    assert args.ran == ["passing"]
    assert capsys.readouterr().out == "passing: passed\n"
    args.case = "failing"
    with pytest.raises(AssertionError, match="the case's own failure"):
        run_case(args, CASES)
    assert "passed" not in capsys.readouterr().out


def fake_service(bin_dir, name, body):
    """bin_dir/name/name, the layout Services.exe() expects."""
    os.makedirs(os.path.join(bin_dir, name))
    path = os.path.join(bin_dir, name, name)
    with open(path, "w") as f:
        f.write(f"#!/bin/sh\n{body}\n")
    os.chmod(path, os.stat(path).st_mode | stat.S_IXUSR)


def test_assert_alive_names_the_dead_service_its_exit_code_and_log(tmp_path):
    bin_dir = str(tmp_path / "bin")
    fake_service(bin_dir, "runner", "exec cat")  # runs until its stdin closes
    fake_service(bin_dir, "dier", f"exit {EXIT_CODE_OF_THE_DYING_SERVICE}")
    s = Services(bin_dir, dict(os.environ, DIVE_INSECURE="1", DIVE_DOMAIN="0"), log_dir=str(tmp_path))
    runner = s.start("runner", stdin=subprocess.PIPE)
    try:
        assert s.assert_alive("with one service") == {"runner": True}
        s.start("dier").wait(timeout=10)
        assert s.alive() == {"runner": True, "dier": False}
        with pytest.raises(AssertionError) as e:
            s.assert_alive("after the attack")
        message = str(e.value)
        assert message.startswith("after the attack: a service died: dier ")
        assert f"exit {EXIT_CODE_OF_THE_DYING_SERVICE}" in message
        assert str(tmp_path / "dier.log") in message
        assert "runner" not in message
    finally:
        runner.stdin.close()
        runner.wait(timeout=10)


def test_fly_to_asks_divectl_to_wait_and_fails_naming_the_manoeuvre(tmp_path):
    bin_dir = str(tmp_path / "bin")
    fake_service(bin_dir, "divectl", 'echo "$@"; [ "$2" = 10 ]')  # settles only at 10 m
    s = Services(bin_dir, dict(os.environ, DIVE_INSECURE="1", DIVE_DOMAIN="0"))
    assert s.fly_to(10, 200).stdout == "depth 10 --wait --json --timeout-s 200\n"
    with pytest.raises(AssertionError, match=r"^first manoeuvre: divectl depth 4\.5 exit 1: depth 4\.5 --wait"):
        s.fly_to(4.5, 150, "first manoeuvre")
