"""tests/tooling: pytest for the pure functions of the tooling package (tools/dive/).

The whole directory is one ctest (tooling_pytest), so a pytest skip would vanish into its pass: skips exit
77 instead (tools/dive/pytest_skip_exit.py)."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))

from dive.pytest_skip_exit import pytest_sessionfinish, write_skips  # noqa: E402,F401 (a hook, found by name)


def pytest_terminal_summary(terminalreporter):
    write_skips(terminalreporter)
