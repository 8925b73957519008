#!/usr/bin/env python3
"""Lists every skipped ctest of one or more ctest runs, with its reason, and fails when a test skipped
although the prerequisite it skips without is present on this machine.

  tools/ci-skips.py build/ctest-junit/default-soak.xml build/ctest-junit/default.xml ...

Each argument is the JUnit report of one ctest invocation (ctest --output-junit FILE; tools/test.sh writes
one per invocation, as LastTest.log is rewritten by each); the file's name without .xml names the run.
A skip is ctest's "notrun" status: SKIP_RETURN_CODE 77 or a SKIP_REGULAR_EXPRESSION match (gtest's
GTEST_SKIP). The reason is the test's "SKIPPED ..." lines (or gtest's message), else ctest's own.

PREREQUISITES maps each test that may skip to what it needs and a probe of this machine. A skipped test
whose prerequisite is present, or that is in no row (nothing outside the build can excuse it), makes the
exit status 1, as does a test ctest did not start (a fixture failed). Disabled tests are listed and do not
fail. Exit 2: a report is missing or unreadable.
"""
import os
import re
import resource
import shutil
import subprocess
import sys
import urllib.request
import xml.etree.ElementTree as ET

PROBE_TIMEOUT_S = 30  # a Docker Engine or an index that has not answered by then counts as absent
CAP_SYS_NICE, CAP_IPC_LOCK = 23, 14  # linux/capability.h
UNIT_REALTIME_PRIORITY = 10  # tests/unit/realtime_test.cpp asks SCHED_FIFO 10: an RLIMIT_RTPRIO that high also serves
FOREIGN_CLIENT_VERSION = "11.0.1"  # tests/security/foreign_client_test.py PACKAGE
OPERATOR_VERSION = "0.10.2"  # tests/security/foreign_client_test.py OPERATOR_PACKAGE (its sdist)
DEBIAN_LIBDDSC = "/usr/lib/x86_64-linux-gnu/libddsc.so"  # what the operator's sdist binding is built against


def run_ok(argv):
    try:
        return subprocess.run(argv, capture_output=True, text=True, timeout=PROBE_TIMEOUT_S)
    except (OSError, subprocess.TimeoutExpired):
        return None


def docker_answers():
    r = run_ok(["docker", "info"]) if shutil.which("docker") else None
    return bool(r and r.returncode == 0)


_pypi_versions = None


def pypi_versions():
    """The versions of cyclonedds the package index (pip's configuration) offers; empty when unreachable."""
    global _pypi_versions
    if _pypi_versions is None:
        r = run_ok([sys.executable, "-m", "pip", "index", "versions", "cyclonedds"])
        if r and r.returncode == 0:
            m = re.search(r"Available versions: (.*)", r.stdout)
            _pypi_versions = set(m.group(1).replace(" ", "").split(",")) if m else set()
        elif r and "No module named pip" in r.stderr:  # no pip here: ask the index the tests' venvs use
            try:
                with urllib.request.urlopen("https://pypi.org/simple/cyclonedds/", timeout=PROBE_TIMEOUT_S) as page:
                    text = page.read().decode()
                _pypi_versions = set(re.findall(r"cyclonedds-([0-9][0-9.]*[0-9])(?:\.tar|-)", text))
            except OSError:
                _pypi_versions = set()
        else:
            _pypi_versions = set()
    return _pypi_versions


def effective_capability(bit):
    with open("/proc/self/status") as status:
        eff = next(int(line.split()[1], 16) for line in status if line.startswith("CapEff:"))
    return bool(eff >> bit & 1)


def realtime_entry_caps():
    """As tests/integration/realtime_test.py decides: CAP_SYS_NICE, and CAP_IPC_LOCK or no memlock limit."""
    memlock_unlimited = resource.getrlimit(resource.RLIMIT_MEMLOCK)[0] == resource.RLIM_INFINITY
    return effective_capability(CAP_SYS_NICE) and (effective_capability(CAP_IPC_LOCK) or memlock_unlimited)


def sched_fifo_allowed():
    """As enter_realtime succeeds for tests/unit/realtime_test.cpp: CAP_SYS_NICE or a high enough RLIMIT_RTPRIO."""
    rtprio = resource.getrlimit(resource.RLIMIT_RTPRIO)[0]
    return effective_capability(CAP_SYS_NICE) or rtprio == resource.RLIM_INFINITY or rtprio >= UNIT_REALTIME_PRIORITY


def operator_buildable():
    return (OPERATOR_VERSION in pypi_versions() and os.path.exists(DEBIAN_LIBDDSC)
            and any(shutil.which(cc) for cc in ("cc", "gcc", "clang")))


# One row per test that may skip: ctest name (full match), what it skips without, probe (True: present here).
PREREQUISITES = [
    (r"e2e_compose", "a Docker Engine answering `docker info`", docker_answers),
    (r"security_foreign_client_(secured|insecure)", f"PyPI reachable with cyclonedds {FOREIGN_CLIENT_VERSION}",
     lambda: FOREIGN_CLIENT_VERSION in pypi_versions()),
    (r"security_foreign_client_operator",
     f"PyPI reachable with the cyclonedds {OPERATOR_VERSION} sdist, {DEBIAN_LIBDDSC} and a C compiler",
     operator_buildable),
    (r"integration_realtime_entered_with_capability",
     "CAP_SYS_NICE, and CAP_IPC_LOCK or an unlimited memlock limit", realtime_entry_caps),
    (r"RealtimeEnter\..*", f"CAP_SYS_NICE or RLIMIT_RTPRIO >= {UNIT_REALTIME_PRIORITY}", sched_fifo_allowed),
    (r"security_liveliness_replay", "root (a raw AF_PACKET socket on lo)", lambda: os.geteuid() == 0),
]


def prerequisite(test):
    return next(((need, probe) for pattern, need, probe in PREREQUISITES if re.fullmatch(pattern, test)), None)


SKIP_MESSAGES = ("SKIP_RETURN_CODE=77", "SKIP_REGULAR_EXPRESSION_MATCHED")  # ctest's JUnit: the test skipped itself


def skip_reasons(output, fallback):
    """The test's own "SKIPPED ..." lines, else gtest's message (the line after "<file>:<line>: Skipped")."""
    lines = output.splitlines()
    own = [line.strip() for line in lines if line.lstrip().startswith("SKIPPED")]
    # pytest -rs repeats a reason as "SKIPPED [n] file:line: reason": kept only when it is the only one.
    own = [line for line in own if not re.match(r"SKIPPED \[\d+\]", line)] or own
    gtest = [lines[i + 1].strip() for i, line in enumerate(lines[:-1]) if line.endswith(": Skipped")]
    return own or gtest or [fallback]


def read_run(path):
    """(tests, skipped [(name, reasons)], disabled [name], not started [(name, why)]) of one ctest JUnit report."""
    root = ET.parse(path).getroot()
    skipped, disabled, not_started, total = [], [], [], 0
    for case in root.iter("testcase"):
        total += 1
        status = case.get("status")
        if status == "disabled":
            disabled.append(case.get("name"))
        elif status == "notrun":
            message = (case.find("skipped").get("message") if case.find("skipped") is not None else "not run")
            output = case.findtext("system-out") or ""
            if message in SKIP_MESSAGES:
                skipped.append((case.get("name"), skip_reasons(output, message)))
            else:  # ctest did not start it (a fixture failed, ...): a consequence of a failure, not a skip
                not_started.append((case.get("name"), f"{message}: {output.strip()}"))
    return total, skipped, disabled, not_started


def main(paths):
    if not paths:
        print("usage: tools/ci-skips.py CTEST_JUNIT.xml...", file=sys.stderr)
        return 2
    runs = []
    for path in paths:
        try:
            runs.append((os.path.basename(path).removesuffix(".xml"), *read_run(path)))
        except (OSError, ET.ParseError) as e:
            print(f"ci-skips: cannot read the ctest report {path}: {e}", file=sys.stderr)
            return 2
    present = {}
    unexplained = 0
    for name, total, skipped, disabled, not_started in runs:
        print(f"ci-skips: {name}: {total} tests, {len(skipped)} skipped, {len(disabled)} disabled, "
              f"{len(not_started)} not started")
        for test in disabled:
            print(f"  DISABLED {test}")
        for test, why in not_started:
            unexplained += 1
            print(f"  NOT RUN  {test}\n           {why}\n           FAIL: ctest did not start it")
        for test, reasons in skipped:
            print(f"  SKIPPED  {test}")
            for reason in reasons:
                print(f"           {reason}")
            row = prerequisite(test)
            if row is None:
                unexplained += 1
                print("           FAIL: no prerequisite outside the build excuses this skip (tools/ci-skips.py "
                      "PREREQUISITES)")
                continue
            need, probe = row
            if need not in present:
                present[need] = probe()
            if present[need]:
                unexplained += 1
                print(f"           FAIL: it needs {need}, and that is present on this machine")
            else:
                print(f"           needs {need}: absent on this machine")
    for _, need, probe in PREREQUISITES:
        if need not in present:
            present[need] = probe()
    print("ci-skips: prerequisites on this machine:")
    for need, there in present.items():
        print(f"  {'present' if there else 'absent '}  {need}")
    skips = sum(len(run[2]) for run in runs)
    print(f"ci-skips: {skips} skipped in {len(runs)} run(s), {unexplained} not excused by a missing prerequisite")
    return 1 if unexplained else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
