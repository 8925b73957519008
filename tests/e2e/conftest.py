"""The e2e module's last line, as tools/e2e-compose.sh printed it: "e2e: N passed, M failed"; or, when the
module skipped (no usable Docker Engine) and nothing failed, exit 77 (ctest SKIP_RETURN_CODE: reported
skipped, not passed) after a "SKIPPED <test>: <reason>" line per skip for tools/ci-skips.py."""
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
    # OK, or NO_TESTS_COLLECTED when the module skipped at collection.
    if reporter and skips(reporter.stats) and exitstatus in (pytest.ExitCode.OK, pytest.ExitCode.NO_TESTS_COLLECTED):
        session.exitstatus = SKIP


def pytest_terminal_summary(terminalreporter):
    stats = terminalreporter.stats
    skipped = skips(stats)
    for test, reason in skipped:
        terminalreporter.write_line(f"SKIPPED {test}: {reason}")
    if skipped and not stats.get("passed"):
        return
    failed = len(stats.get("failed", [])) + len(stats.get("error", []))
    terminalreporter.write_line(f"e2e: {len(stats.get('passed', []))} passed, {failed} failed")
