"""The e2e module's last line, as tools/e2e-compose.sh printed it: "e2e: N passed, M failed"."""


def pytest_terminal_summary(terminalreporter):
    stats = terminalreporter.stats
    if "skipped" in stats and not stats.get("passed") and not stats.get("failed"):
        return  # "e2e: SKIPPED ..." is in the skip reason (pytest -rs)
    failed = len(stats.get("failed", [])) + len(stats.get("error", []))
    terminalreporter.write_line(f"e2e: {len(stats.get('passed', []))} passed, {failed} failed")
