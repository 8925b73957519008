"""The e2e module's last line, as tools/e2e-compose.sh printed it: "e2e: N passed, M failed"; or, when the
module skipped (no usable Docker Engine) and nothing failed, exit 77 with the skips listed
(tools/dive/pytest_skip_exit.py)."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))

from dive.pytest_skip_exit import pytest_sessionfinish, write_skips  # noqa: E402,F401 (a hook, found by name)


def pytest_terminal_summary(terminalreporter):
    stats = terminalreporter.stats
    if write_skips(terminalreporter) and not stats.get("passed"):
        return
    failed = len(stats.get("failed", [])) + len(stats.get("error", []))
    terminalreporter.write_line(f"e2e: {len(stats.get('passed', []))} passed, {failed} failed")
