#!/usr/bin/env python3
"""Process-level tests of the command-line habits every program shares (issue 11).

  version               --version of each program: "<name> <project version> (git <rev>) Cyclone DDS <version>",
                        the revision a commit of this repository (or "unknown" without git), exit 0.
  help_lists_env        --help of each program names the environment variables of its options and CYCLONEDDS_URI.
  global_options_anywhere  `divectl depth 10 --domain N` == `divectl --domain N depth 10` (no autopilot on N:
                        both exit 3 naming domain N), and `divectl watch --once --json --domain N` reads the
                        plant on N as the flag-first form does (DIVE_DOMAIN unset: only the flag names N).
  watch_from_any_cwd    `divectl watch --once` started in / without DIVE_CONFIG finds the config (the source
                        tree's, baked into a build-tree binary) and prints a state of the plant.
  installed_tree        `cmake --install` into a temporary prefix: the binaries, share/dive/config (with the
                        profiles) and the compose file; the installed divectl, started in / without DIVE_CONFIG,
                        reads <prefix>/share/dive/config (a bad value planted there is reported with that path,
                        exit 2) and, with the file restored, watches the plant.

Every wait is a process exit with a timeout (divectl watch --once returns at the first state).
"""
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import closed_loop_dds_test as cl  # noqa: E402  (claims this process's DDS domain)
from dive.harness import argument_parser, run_case  # noqa: E402  (tools/ is on sys.path through cl)

PROGRAMS = ["divectl", "dive-record", "dive-health", "dive-plant", "dive-autopilot", "dive-watchdog"]
# Every program built on node::add_common_options; dive-health takes only its heartbeat file.
COMMON_ENV = ["DIVE_DOMAIN", "DIVE_VEHICLE_ID", "DIVE_CONFIG", "DIVE_LOG_LEVEL", "DIVE_HEARTBEAT_FILE",
              "DIVE_HEARTBEAT_INTERVAL_MS", "DIVE_KEYSTORE", "DIVE_ENCLAVE", "DIVE_INSECURE", "CYCLONEDDS_URI"]


def exe(args, name):
    return os.path.join(args.bin_dir, name, name)


def run(argv, env=None, cwd=None, timeout=60):
    r = subprocess.run(argv, env=env, cwd=cwd, capture_output=True, text=True, timeout=timeout)
    print(f"$ {' '.join(argv)} (cwd {cwd or os.getcwd()}) -> rc {r.returncode}\n{r.stdout}{r.stderr}", end="")
    return r


def without(env, *names):
    return {k: v for k, v in env.items() if k not in names}


def check_version(args, path, name):
    r = run([path, "--version"])
    assert r.returncode == 0, (name, r.returncode, r.stderr)
    m = re.fullmatch(rf"{re.escape(name)} (\S+) \(git (\S+)\) Cyclone DDS (\S+)\n", r.stdout)
    assert m, (name, r.stdout)
    assert m.group(1) == args.project_version, (m.group(1), args.project_version)
    assert m.group(3) == args.dds_version, (m.group(3), args.dds_version)
    rev = m.group(2)
    if rev != "unknown":
        commit = rev.removesuffix("-dirty")
        assert re.fullmatch(r"[0-9a-f]{12,40}", commit), rev
        known = subprocess.run(["git", "-C", args.source_dir, "cat-file", "-e", commit + "^{commit}"])
        assert known.returncode == 0, f"{name}: revision {rev} is not a commit of {args.source_dir}"


def version(args):
    for name in PROGRAMS:
        check_version(args, exe(args, name), name)


def help_lists_env(args):
    for name in PROGRAMS:
        r = run([exe(args, name), "--help"])
        assert r.returncode == 0, (name, r.returncode)
        wanted = ["DIVE_HEARTBEAT_FILE"] if name == "dive-health" else COMMON_ENV
        missing = [e for e in wanted if e not in r.stdout]
        assert not missing, (name, missing)


def watch_once(divectl, env, *argv, cwd=None):
    r = run([divectl, *argv], env=env, cwd=cwd)
    assert r.returncode == 0, (argv, r.returncode, r.stderr)
    state = json.loads(r.stdout.strip().splitlines()[-1])
    assert state["vehicle_id"] == "sub1" and "depth_m" in state, state
    return state


def global_options_anywhere(args):
    divectl = exe(args, "divectl")
    domain = str(cl.DOMAIN)
    env = without(cl.case_env(args), "DIVE_DOMAIN")
    # No autopilot on this domain yet: each order waits for discovery on N and names N.
    for argv in (["depth", "10", "--domain", domain], ["--domain", domain, "depth", "10"]):
        r = run([divectl, *argv], env=env)
        assert r.returncode == 3, (argv, r.returncode, r.stderr)
        assert f"no autopilot discovered on domain {domain} " in r.stderr, r.stderr
    s = cl.System(args, ["--mode", "realtime"], autopilot=False)
    try:
        watch_once(divectl, env, "watch", "--once", "--json", "--domain", domain)
        watch_once(divectl, env, "--domain", domain, "watch", "--once", "--json")
    finally:
        s.close()


def watch_from_any_cwd(args):
    s = cl.System(args, ["--mode", "realtime"], autopilot=False)
    try:
        env = without(s.env, "DIVE_CONFIG")
        watch_once(s.exe("divectl"), env, "watch", "--once", "--json", cwd="/")
    finally:
        s.close()


def installed_tree(args):
    prefix = tempfile.mkdtemp(prefix="cli_test.install.")
    try:
        r = run([args.cmake, "--install", args.build_dir, "--prefix", prefix], timeout=120)
        assert r.returncode == 0, r.stderr
        share = os.path.join(prefix, "share", "dive")
        for f in ["config/qos.yaml", "config/services.yaml", "config/cyclonedds.xml", "config/profiles/calm.yaml",
                  "docker/docker-compose.yml", "docker/cyclonedds.compose.xml"]:
            assert os.path.isfile(os.path.join(share, f)), f"{f} not installed under {share}"
        for name in PROGRAMS:
            assert os.access(os.path.join(prefix, "bin", name), os.X_OK), f"bin/{name} not installed"
        divectl = os.path.join(prefix, "bin", "divectl")
        check_version(args, divectl, "divectl")
        # A value only the installed copy holds: the error names that copy, so that is the one read.
        services = os.path.join(share, "config", "services.yaml")
        shutil.copy(services, services + ".orig")
        text = open(services).read()
        assert "discovery_timeout_s: 5.0" in text, "services.yaml changed: plant another bad value"
        open(services, "w").write(text.replace("discovery_timeout_s: 5.0", "discovery_timeout_s: -1.0"))
        env = without(cl.case_env(args), "DIVE_CONFIG")
        r = run([divectl, "depth", "10"], env=env, cwd="/")
        assert r.returncode == 2, (r.returncode, r.stderr)
        assert services in r.stderr and "discovery_timeout_s" in r.stderr, r.stderr
        shutil.move(services + ".orig", services)
        s = cl.System(args, ["--mode", "realtime"], autopilot=False)
        try:
            watch_once(divectl, env, "watch", "--once", "--json", cwd="/")
        finally:
            s.close()
    finally:
        shutil.rmtree(prefix)


CASES = [version, help_lists_env, global_options_anywhere, watch_from_any_cwd, installed_tree]

if __name__ == "__main__":
    p = argument_parser(CASES, required=("--build-dir", "--source-dir", "--cmake", "--project-version", "--dds-version"))
    sys.exit(run_case(p.parse_args(), CASES))
