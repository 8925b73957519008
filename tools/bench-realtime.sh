#!/usr/bin/env bash
# Real-time bench (issue 12): the plant's period jitter and the state -> command loop latency, idle and with
# every core busy, with and without --realtime, side by side. Not a timed test: prints figures, exits 0
# whether or not they are good (2 when something needed is missing: a build, SCHED_FIFO, free domains).
# Builds nothing: expects `cmake --build --preset default`.
#
#   tools/bench-realtime.sh
#   REPS=3 PLANT_SAMPLES=1000 LATENCY_SAMPLES=2000 RATE_HZ=100 MODES="off rt rt+dds" LOADS="idle loaded" \
#     tools/bench-realtime.sh                                            # the defaults
#
# Modes (each service and each bench client alike):
#   off     SCHED_OTHER, nothing locked: the services as shipped;
#   rt      --realtime: the loop thread SCHED_FIFO at services.yaml realtime.<service>.priority, memory
#           locked; Cyclone's threads SCHED_OTHER (a config copy with dds_threads_priority: 0);
#   rt+dds  rt with Cyclone's threads SCHED_FIFO too (a config copy with dds_threads_priority: 60, as shipped).
# Loads: idle (whatever else runs on the machine: the load average is printed), loaded (one busy loop per
# core, `sha256sum /dev/zero` at nice 0; stress-ng if installed).
# Measurements, REPS repetitions of each mode x load, interleaved (rep 1 of every mode, then rep 2, ...):
#   plant jitter   dive-plant (realtime clock, 50 Hz from services.yaml) and bench/dds_state_jitter taking
#                  PLANT_SAMPLES states: |period error| of the plant's own publish stamps (its loop's
#                  wake-up jitter) and of the arrivals at the reader, p50 / p99 / p99.9 / max;
#   loop latency   dive-autopilot and bench/dds_loop_latency playing the plant at RATE_HZ for
#                  LATENCY_SAMPLES states: state written -> command taken, p50 / p99 / p99.9 / max.
# The table gives, per figure, min / median / max over the repetitions. DDS Security is off (DIVE_INSECURE=1):
# its cost is tools/bench-security.sh's subject and it is the same in every mode here.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/dive/bench.sh"

REPS="${REPS:-3}"
PLANT_SAMPLES="${PLANT_SAMPLES:-1000}"
LATENCY_SAMPLES="${LATENCY_SAMPLES:-2000}"
RATE_HZ="${RATE_HZ:-100}"
MODES="${MODES:-off rt rt+dds}"
LOADS="${LOADS:-idle loaded}"
RT_DDS_PRIORITY=60  # rt+dds: below every loop thread (70..80), above everything SCHED_OTHER

bench_start bench-realtime 2 services/dive-plant/dive-plant services/dive-autopilot/dive-autopilot \
  bench/dds_loop_latency bench/dds_state_jitter
chrt -f 1 true 2>/dev/null || {
  echo "bench-realtime: SCHED_FIFO not permitted here (needs CAP_SYS_NICE or ulimit -r): nothing to compare" >&2; exit 2; }
export DIVE_INSECURE=1 DIVE_LOG_LEVEL=info
plant="$B/services/dive-plant/dive-plant"
autopilot="$B/services/dive-autopilot/dive-autopilot"
latency="$B/bench/dds_loop_latency"
jitter="$B/bench/dds_state_jitter"
d_plant=${DIVE_CLAIMED_DOMAINS[0]} d_loop=${DIVE_CLAIMED_DOMAINS[1]}
for copy in rt:0 rt-dds:$RT_DDS_PRIORITY; do
  cp -r "$root/config" "$tmp/config-${copy%%:*}"
  sed -i -E "s/dds_threads_priority: [0-9]+/dds_threads_priority: ${copy##*:}/" "$tmp/config-${copy%%:*}/services.yaml"
done

mode_args() {  # mode -> the options every process of that mode gets
  case $1 in
    off) echo "--config $root/config" ;;
    rt) echo "--config $tmp/config-rt --realtime" ;;
    rt+dds) echo "--config $tmp/config-rt-dds --realtime" ;;
    *) echo "bench-realtime: unknown mode '$1' (off, rt, rt+dds)" >&2; exit 2 ;;
  esac
}

load_pids=()
load_start() {
  local n
  n=$(nproc)
  if command -v stress-ng >/dev/null; then
    nice -n 0 stress-ng --cpu "$n" --quiet >/dev/null 2>&1 &
    load_pids+=($!); pids+=($!)
  else
    for ((i = 0; i < n; i++)); do
      nice -n 0 sha256sum /dev/zero >/dev/null &
      load_pids+=($!); pids+=($!)
    done
  fi
}
load_stop() { for p in "${load_pids[@]}"; do stop "$p"; done; load_pids=(); }

run_one() {  # mode load rep: one plant-jitter and one loop-latency measurement
  local mode=$1 load=$2 rep=$3 args tag rc
  args=$(mode_args "$mode")
  tag="$mode.$load.$rep"
  # shellcheck disable=SC2086
  "$plant" --domain "$d_plant" $args >"$tmp/plant.$tag.log" 2>&1 &
  local pl=$!; pids+=($pl)
  rc=0
  # shellcheck disable=SC2086
  "$jitter" --domain "$d_plant" $args --samples "$PLANT_SAMPLES" >"$tmp/jitter.$tag.out" 2>"$tmp/jitter.$tag.err" || rc=$?
  stop "$pl"
  if [[ $rc -ne 0 ]]; then
    echo "bench-realtime: dds_state_jitter failed ($tag, rc $rc)" >&2; cat "$tmp/jitter.$tag.err" "$tmp/plant.$tag.log" >&2; exit 1
  fi
  # shellcheck disable=SC2086
  "$autopilot" --domain "$d_loop" $args >"$tmp/autopilot.$tag.log" 2>&1 &
  local ap=$!; pids+=($ap)
  rc=0
  # shellcheck disable=SC2086
  "$latency" --domain "$d_loop" $args --rate-hz "$RATE_HZ" --samples "$LATENCY_SAMPLES" \
    >"$tmp/latency.$tag.out" 2>"$tmp/latency.$tag.err" || rc=$?
  stop "$ap"
  if [[ $rc -ne 0 && $rc -ne 1 ]]; then  # 1 = some steps unanswered: counted in the table
    echo "bench-realtime: dds_loop_latency failed ($tag, rc $rc)" >&2; cat "$tmp/latency.$tag.err" "$tmp/autopilot.$tag.log" >&2
    exit 1
  fi
  grep -h "realtime: loop thread" "$tmp/plant.$tag.log" "$tmp/autopilot.$tag.log" | sed 's/^/    /' | head -2 || true
}

echo "== machine: $(nproc) vCPU $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(uname -r), load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "== domains: plant $d_plant, loop $d_loop; modes: $MODES; loads: $LOADS; $REPS reps"
for load in $LOADS; do
  [[ $load == idle || $load == loaded ]] || { echo "bench-realtime: unknown load '$load' (idle, loaded)" >&2; exit 2; }
  [[ $load == loaded ]] && load_start
  for ((rep = 1; rep <= REPS; rep++)); do
    for mode in $MODES; do
      echo "-- $load, $mode, rep $rep (load average $(cut -d' ' -f1 /proc/loadavg))"
      run_one "$mode" "$load" "$rep"
    done
  done
  [[ $load == loaded ]] && load_stop
done

python3 - "$tmp" "$REPS" "$MODES" "$LOADS" <<'PY'
import json, statistics, sys

tmp, reps, modes, loads = sys.argv[1], int(sys.argv[2]), sys.argv[3].split(), sys.argv[4].split()

def last_json(path):
    return next(json.loads(l) for l in reversed(open(path).readlines()) if l.startswith("{"))

figures = [("plant stamp period error", "jitter", "writer_period_error_us"),
           ("state arrival period error", "jitter", "arrival_period_error_us"),
           ("state->command latency", "latency", "latency_us")]
result = {}
print()
print(f"{'figure (us), min / median / max of ' + str(reps) + ' reps':<40} {'load':<7} {'mode':<7} "
      f"{'p50':>21} {'p99':>21} {'p99.9':>21} {'max':>21}")
for title, kind, key in figures:
    for load in loads:
        for mode in modes:
            runs = [last_json(f"{tmp}/{kind}.{mode}.{load}.{r}.out") for r in range(1, reps + 1)]
            row = {}
            cells = []
            for p in ("p50", "p99", "p99_9", "max"):
                vals = [run[key][p] for run in runs]
                row[p] = {"min": min(vals), "median": statistics.median(vals), "max": max(vals)}
                cells.append(f"{min(vals):6.0f} /{statistics.median(vals):6.0f} /{max(vals):6.0f}")
            if kind == "latency":
                row["missing"] = [run["missing"] for run in runs]
            result.setdefault(key, {}).setdefault(load, {})[mode] = row
            print(f"{title:<40} {load:<7} {mode:<7} " + " ".join(f"{c:>21}" for c in cells))
missing = {f"{l}/{m}": result["latency_us"][l][m]["missing"] for l in loads for m in modes}
print(f"unanswered states per latency run: {missing}")
print(json.dumps(result))
PY
