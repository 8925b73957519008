"""tests/tooling: pytest for the pure functions of the tooling package (tools/dive/).

The whole directory is one ctest (tooling_pytest), so a pytest skip would vanish into its pass: a run with
no failure and at least one skip exits 77 instead (ctest SKIP_RETURN_CODE, reported skipped), after
printing one "SKIPPED <test>: <reason>" line per skip for tools/ci-skips.py. Failures still fail."""
import os
import sys

import pytest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))

SKIP = 77


def skips(stats):
    """(test, reason) of each skip when nothing failed, else none (a failure is the run's result)."""
    if stats.get("failed") or stats.get("error"):
        return []
    found = {}
    for report in stats.get("skipped", []):  # a module skipped at collection is reported twice
        longrepr = report.longrepr  # (path, line, "Skipped: reason") for pytest.skip
        reason = longrepr[2].removeprefix("Skipped: ") if isinstance(longrepr, tuple) else str(longrepr)
        found[(report.nodeid, reason)] = None
    return list(found)


@pytest.hookimpl(trylast=True)
def pytest_sessionfinish(session, exitstatus):
    reporter = session.config.pluginmanager.get_plugin("terminalreporter")
    # OK, or NO_TESTS_COLLECTED when every test was skipped at collection.
    if reporter and skips(reporter.stats) and exitstatus in (pytest.ExitCode.OK, pytest.ExitCode.NO_TESTS_COLLECTED):
        session.exitstatus = SKIP


def pytest_terminal_summary(terminalreporter):
    for test, reason in skips(terminalreporter.stats):
        terminalreporter.write_line(f"SKIPPED {test}: {reason}")
