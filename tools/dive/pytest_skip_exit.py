"""Skips that count, for a pytest run that is one ctest (tests/tooling, tests/e2e): a run with no failure and
at least one skip exits 77 (ctest SKIP_RETURN_CODE: reported skipped, not passed), after one
"SKIPPED <test>: <reason>" line per skip for tools/ci-skips.py. Failures still fail. A conftest imports
pytest_sessionfinish from here (pytest finds hooks by name in the conftest's namespace) and calls
write_skips from its pytest_terminal_summary."""
import pytest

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


def write_skips(terminalreporter):
    """The SKIPPED lines; returns the skips."""
    skipped = skips(terminalreporter.stats)
    for test, reason in skipped:
        terminalreporter.write_line(f"SKIPPED {test}: {reason}")
    return skipped
