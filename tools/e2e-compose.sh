#!/usr/bin/env bash
# End-to-end test of the compose stack: tests/e2e/test_compose.py (pytest; what it does and its
# environment knobs are in that file's docstring). This wrapper keeps the old command line.
# Usage: tools/e2e-compose.sh [--from-scratch] [pytest options]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
args=()
for arg in "$@"; do
  case "$arg" in
    --from-scratch) export DIVE_E2E_FROM_SCRATCH=1 ;;  # remove the images and prune the build cache first
    *) args+=("$arg") ;;
  esac
done
# The image's --version revision (docker-compose.yml build arg): the same text a host build prints.
if [[ -z ${DIVE_GIT_REVISION:-} ]]; then
  DIVE_GIT_REVISION="$(git -C "$root" describe --always --dirty --abbrev=12 --exclude='*' 2>/dev/null || true)"
  export DIVE_GIT_REVISION
fi
exec /usr/bin/python3 -m pytest -q -s -rs -p no:cacheprovider "$root/tests/e2e/test_compose.py" "${args[@]}"
