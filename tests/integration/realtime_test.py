#!/usr/bin/env python3
"""Integration tests: --realtime on the real services, with and without the capabilities.

Each case runs a service in a test-unique DDS domain (tools/dive/domain.py) and waits for it to exit
(subprocess timeout; nothing sleeps). The capabilities are dropped with util-linux setpriv (as root: from
the bounding set, so the exec'd service has neither the capability nor can regain it) and the rtprio /
memlock limits set in the child; as a non-root user the service has neither to begin with.

  refused_without_sys_nice   dive-autopilot --realtime without CAP_SYS_NICE and rtprio 0: exit 2, the
                             message names CAP_SYS_NICE and the compose lines (cap_add SYS_NICE)
  refused_without_ipc_lock   dive-watchdog --realtime without CAP_IPC_LOCK under a 64 KiB memlock limit:
                             exit 2, the message names CAP_IPC_LOCK and memlock
  entered_with_capability    dive-plant --realtime --max-steps 25 with the capabilities: exit 0, the log
                             says the loop thread runs SCHED_FIFO at services.yaml's plant priority
                             (exit 77, ctest SKIP_RETURN_CODE, with "SKIPPED: <reason>" when this process
                             has no CAP_SYS_NICE to give, or neither CAP_IPC_LOCK nor an unlimited memlock;
                             tools/ci-skips.py fails CI when the capabilities were there)
"""
import os
import resource
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from dive.domain import claim_domain  # noqa: E402
from dive.harness import argument_parser, run_case, service_env  # noqa: E402

DOMAIN = claim_domain()
CAP_SYS_NICE, CAP_IPC_LOCK = 23, 14  # linux/capability.h
SKIP = 77  # ctest SKIP_RETURN_CODE: a case that cannot run here is reported skipped, never passed


def has_effective_capability(bit):
    with open("/proc/self/status") as status:
        eff = next(int(line.split()[1], 16) for line in status if line.startswith("CapEff:"))
    return bool(eff >> bit & 1)


def without(caps, argv):
    """argv run without `caps` (setpriv names: sys_nice, ipc_lock) when we are root; as is otherwise."""
    if os.geteuid() != 0:
        return argv
    setpriv = shutil.which("setpriv")
    assert setpriv, "setpriv (util-linux) is needed to drop capabilities as root"
    drop = ",".join(f"-{c}" for c in caps)
    return [setpriv, f"--inh-caps={drop}", f"--bounding-set={drop}", "--", *argv]


def run(args, argv, limits=(), timeout=60):
    def preexec():
        for which, value in limits:
            resource.setrlimit(which, (value, value))
    r = subprocess.run(argv, env=service_env(args.config, DOMAIN, loopback=True), capture_output=True, text=True,
                       timeout=timeout, preexec_fn=preexec)
    out = r.stdout + r.stderr
    sys.stdout.write(f"$ {' '.join(argv)}\n{out}")
    return r.returncode, out


def exe(args, name):
    return os.path.join(args.bin_dir, name, name)


def refused_without_sys_nice(args):
    rc, out = run(args, without(["sys_nice"], [exe(args, "dive-autopilot"), "--realtime"]),
                  limits=[(resource.RLIMIT_RTPRIO, 0)])
    assert rc == 2, f"exit {rc}, expected 2"
    assert "dive-autopilot: realtime mode refused" in out, out
    assert "realtime mode needs CAP_SYS_NICE" in out and "cap_add SYS_NICE" in out, out


def refused_without_ipc_lock(args):
    rc, out = run(args, without(["ipc_lock"], [exe(args, "dive-watchdog"), "--realtime"]),
                  limits=[(resource.RLIMIT_MEMLOCK, 64 * 1024)])
    assert rc == 2, f"exit {rc}, expected 2"
    assert "dive-watchdog: realtime mode refused: mlockall failed" in out, out
    assert "CAP_IPC_LOCK" in out and "memlock" in out, out


def entered_with_capability(args):
    # The same rule as tools/ci-skips.py's prerequisite "realtime capabilities": keep the two alike.
    if not has_effective_capability(CAP_SYS_NICE):
        print("SKIPPED: entered_with_capability: this process has no CAP_SYS_NICE to give")
        sys.exit(SKIP)
    if not has_effective_capability(CAP_IPC_LOCK) and resource.getrlimit(resource.RLIMIT_MEMLOCK)[0] != resource.RLIM_INFINITY:
        print("SKIPPED: entered_with_capability: no CAP_IPC_LOCK and a finite memlock limit")
        sys.exit(SKIP)
    rc, out = run(args, [exe(args, "dive-plant"), "--realtime", "--max-steps", "25"])
    assert rc == 0, f"exit {rc}, expected 0"
    assert "dive-plant: realtime: loop thread SCHED_FIFO 80, memory locked" in out, out  # services.yaml plant
    assert "stopped after 25 steps" in out, out


CASES = [refused_without_sys_nice, refused_without_ipc_lock, entered_with_capability]

if __name__ == "__main__":
    sys.exit(run_case(argument_parser(CASES).parse_args(), CASES))
