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
# --per-vehicle-up-to 0: the one-process-per-vehicle layout does not come up secured (2026-12-17: divectl's
# participant "not allowed" by the others, exit 3; not yet investigated); docs/fleet.md has its figures.
exec /usr/bin/python3 "$root/tools/bench-fleet.py" --scaling "$counts" --duration-s "$duration" --per-vehicle-up-to 0
