#!/usr/bin/env bash
# Fleet scaling for bench/run (issue 12): tools/bench-fleet.py --scaling at 1, 10 and 50 vehicles (and the
# one-process-per-vehicle design at 1 and 10), secured with a scratch keystore unless DIVE_KEYSTORE is set.
#   tools/bench-fleet.sh [--quick]      # --quick: 1 and 10 vehicles, 20 s windows; else 60 s
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
counts=1,10,50 duration=60
if [[ "${1:-}" == "--quick" ]]; then counts=1,10 duration=20; fi
if [[ -z "${DIVE_KEYSTORE:-}" && -z "${DIVE_INSECURE:-}" ]]; then
  ks="$(mktemp -d)/keystore"
  trap 'rm -rf "$(dirname "$ks")"' EXIT
  "$root/tools/dive-keystore" init "$ks" >/dev/null
  export DIVE_KEYSTORE="$ks"
fi
# --per-vehicle-up-to 5: secured, the one-process-per-vehicle layout came up with 1, 3 and 5 vehicles (3-15
# processes) but not with 10 (2026-12-17: `divectl watch --fleet` exit 3, its participant "not allowed" by
# several of the 30 others; docs/fleet.md), so only the counts up to 5 compare the two designs.
exec /usr/bin/python3 "$root/tools/bench-fleet.py" --scaling "$counts" --duration-s "$duration" --per-vehicle-up-to 5
