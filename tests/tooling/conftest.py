"""tests/tooling: pytest for the pure functions of the tooling package (tools/dive/)."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
