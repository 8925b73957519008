#!/usr/bin/env bash
# The README's test command: install dependencies, configure, build and run ctest.
# Usage: tools/test.sh          both presets: "default" (release with debug info), then "asan" (ASan + UBSan)
#        tools/test.sh PRESET   one preset
# Either way it ends by listing every skipped test with its reason (tools/ci-skips.py), and fails when a
# test skipped although its prerequisite is present here.
# With both, the asan build runs at the lowest priority (SCHED_IDLE, nice 19, its scheduling group at
# nice 19) beside the default preset's tests, so it takes only the CPU the tests leave idle (most of them
# wait on processes and wall time): about 12 minutes off the wall time of a 2-core machine. The asan
# preset compiles with -g1 (line tables: sanitizer reports keep file:line): 20-27 % less compile time than
# -g and objects a quarter to a half the size (two TUs measured, 2026-12-22), as its build ends the run.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
bash tools/install-deps.sh

build() {
  cmake --preset "$1"
  cmake --build --preset "$1"
}

# One JUnit report per ctest invocation (LastTest.log is rewritten by each), read by tools/ci-skips.py.
junit_dir="$root/build/ctest-junit"
rm -rf "$junit_dir"
mkdir -p "$junit_dir"

# ctest_run REPORT ARGS...: ctest ARGS with its JUnit report in $junit_dir/REPORT.xml.
ctest_run() {
  local report=$1
  shift
  ctest "$@" --output-junit "$junit_dir/$report.xml"
}

# Every skipped test of the runs so far with its reason; non-zero when one skipped although its
# prerequisite (Docker Engine, PyPI, capabilities: the table in tools/ci-skips.py) is on this machine.
list_skips() {
  python3 "$root/tools/ci-skips.py" "$junit_dir"/*.xml
}

# Both invocations run even when the first fails, and either failing fails the preset:
# set -e does not act inside a function called from a `||` list, so each status is kept by hand.
run_tests() {
  local status=0
  if [[ "$1" == default ]]; then
    # The lockstep soaks two at a time, one private DDS domain each (a lockstep plant steps only when
    # answered: a shared core slows a soak down; no more than one vehicle per core, as the calm matrix
    # runs its legs, so the watchdog's wall-time status deadline is not starved). Then every other test:
    # the timing-based ones (failover, fleet, e2e, realtime integration) are RUN_SERIAL and run alone.
    ctest_run default-soak --preset default -L soak -j 2 || status=$?
    ctest_run default --preset default -LE soak || status=$?
  else
    ctest_run "$1" --preset "$1" || status=$?
  fi
  return "$status"
}

if (($# > 0)); then
  build "$1"
  status=0
  run_tests "$1" || status=$?
  list_skips || status=$((status ? status : 1))
  exit "$status"
fi

build default
asan_log="$root/build/asan-build.log"
mkdir -p "$root/build"
echo "test.sh: building the asan preset at idle priority beside the default tests (log: $asan_log)"
# setsid gives the build its own process group (to kill it) and, where the kernel groups sessions
# (sched_autogroup_enabled, Debian's default), its own scheduling group: groups share the CPU equally
# whatever their members' nice, so a nice-19 build in a new session took 2.5x the CPU of two nice-0
# spinners here and the plant of fleet_isolation_10 overran twice in CI. Hence the group's own nice
# (/proc/self/autogroup; absent without autogroup) and SCHED_IDLE, which any waking test preempts.
setsid bash -c 'if [[ -w /proc/self/autogroup ]]; then echo 19 >/proc/self/autogroup; fi
  exec chrt --idle 0 nice -n 19 bash -c "cmake --preset asan && cmake --build --preset asan"' >"$asan_log" 2>&1 &
asan_build=$!
status=0
run_tests default || status=$?
if ((status != 0)); then  # as before the overlap: a failing default preset ends the run
  kill -- "-$asan_build" 2>/dev/null || true  # setsid: the build is its own process group
  list_skips || true
  exit "$status"
fi
if ! wait "$asan_build"; then
  tail -n 50 "$asan_log"
  echo "test.sh: the asan build failed (log: $asan_log)" >&2
  list_skips || true
  exit 1
fi
run_tests asan || status=$?
list_skips || status=$((status ? status : 1))
exit "$status"
