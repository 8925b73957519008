#!/usr/bin/env bash
# The README's test command: install dependencies, configure, build and run ctest for one preset.
# Usage: tools/test.sh [preset]   (default: "default"; "asan" for the sanitizer build)
set -euo pipefail
preset="${1:-default}"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
bash tools/install-deps.sh
cmake --preset "$preset"
cmake --build --preset "$preset"
ctest --preset "$preset"
