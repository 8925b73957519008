"""dive tooling: everything around the C++ services that the soak runner, the failover, integration,
security and e2e tests and the benches share, in one place.

  domain     a DDS domain id nobody else on this machine holds (flock per id)
  names      Mode and Reason names, read from the IDL enums (no hand-kept lists)
  harness    start the services (secured with DIVE_KEYSTORE), watch divectl, wait on conditions, logs
  profile    soak profiles: load and validate, periodic expansion, config overrides merged
  recording  dive-record's CSVs and record_summary.json read into a run's figures
  verdict    a soak run judged against its profile's pass thresholds
  envelope   the watchdog's reference-model envelope over a recording, replayed by the real C++ class
  plots      plots.png of a soak run
  config     the project's YAML config read with yaml, not awk

Import it with tools/ on sys.path: `sys.path.insert(0, ".../tools"); from dive import harness`.
"""
import os

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
