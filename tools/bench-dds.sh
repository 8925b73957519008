#!/usr/bin/env bash
# DDS bench (issue 3): the project's loop against Cyclone's own ddsperf, on this machine, in one run.
# Not a timed test: it prints figures and exits 0 whether or not the targets are met (non-zero only
# when something could not be run). Builds nothing: expects `cmake --build --preset default`.
#
#   tools/bench-dds.sh
#   SAMPLES=3000 RATE_HZ=100 PERF_S=10 STEPS=20000 tools/bench-dds.sh   # the defaults
#
# 1. state->command latency: dive-autopilot on a private domain, bench/dds_loop_latency playing the
#    plant at RATE_HZ for SAMPLES states (steady_clock in one process at both ends).
# 2. ddsperf roundtrip: `ddsperf ping` / `ddsperf pong` for PERF_S s on another private domain
#    (back-to-back pings: the transport's best case; the target ratio is against its median), then
#    the same at RATE_HZ with waitset triggering (what the services do) for context.
# 3. lockstep throughput: dive-autopilot + `dive-plant --mode lockstep --max-steps STEPS`, wall clock
#    from start to exit of dive-plant; discovery (plant start -> first command, from the plant's log
#    timestamps) is reported separately.
# Every process uses config/cyclonedds.xml on the loopback interface, on four domain ids locked for the
# run (the first free from BENCH_DOMAIN, default 1, up).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/dive/bench.sh"

SAMPLES="${SAMPLES:-3000}"
RATE_HZ="${RATE_HZ:-100}"
PERF_S="${PERF_S:-10}"
STEPS="${STEPS:-20000}"
command -v ddsperf >/dev/null || { echo "bench-dds: ddsperf not found (package cyclonedds-tools)" >&2; exit 2; }
# Four domain ids nobody else holds (the flock directory of tools/dive/domain.py: tests, soaks); $root, $B,
# $tmp and $pids (cleaned up on exit) as tools/dive/bench.sh says.
bench_start bench-dds 4 services/dive-plant/dive-plant services/dive-autopilot/dive-autopilot bench/dds_loop_latency
export DIVE_LOG_LEVEL=info
plant="$B/services/dive-plant/dive-plant"
autopilot="$B/services/dive-autopilot/dive-autopilot"
latency="$B/bench/dds_loop_latency"
domains=("${DIVE_CLAIMED_DOMAINS[@]}")
d_latency=${domains[0]} d_perf=${domains[1]} d_perf_rate=${domains[2]} d_lockstep=${domains[3]}

echo "== machine: $(nproc) vCPU $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(. /etc/os-release && echo "$PRETTY_NAME"), load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "== domains: latency $d_latency, ddsperf $d_perf / $d_perf_rate, lockstep $d_lockstep (loopback)"

# 1. State -> command latency at RATE_HZ.
echo "== 1. state->command latency: dive-autopilot + dds_loop_latency, $SAMPLES samples at $RATE_HZ Hz"
"$autopilot" --domain "$d_latency" >"$tmp/autopilot-latency.log" 2>&1 &
pids+=($!); ap=$!
rc=0
"$latency" --domain "$d_latency" --rate-hz "$RATE_HZ" --samples "$SAMPLES" >"$tmp/latency.out" 2>"$tmp/latency.err" || rc=$?
stop "$ap"
cat "$tmp/latency.out"
if [[ $rc -ne 0 && $rc -ne 1 ]]; then  # 1 = some steps unanswered: reported, not fatal
  echo "bench-dds: dds_loop_latency failed (rc $rc)" >&2; cat "$tmp/latency.err" "$tmp/autopilot-latency.log" >&2; exit 1
fi

# 2. ddsperf ping/pong: back-to-back, then at RATE_HZ with waitsets.
run_ddsperf() {  # domain, output file, extra ping/pong mode words...
  local domain=$1 out=$2 ping_mode=$3 pong_mode=$4
  # shellcheck disable=SC2086
  ddsperf -i "$domain" -D $((PERF_S + 10)) pong $pong_mode >"$out.pong" 2>&1 &
  local pong=$!
  pids+=("$pong")
  # shellcheck disable=SC2086
  ddsperf -i "$domain" -D "$PERF_S" ping $ping_mode >"$out" 2>&1 || {
    echo "bench-dds: ddsperf ping failed" >&2; cat "$out" "$out.pong" >&2; exit 1; }
  stop "$pong"
}
echo "== 2. ddsperf ping/pong, ${PERF_S} s back-to-back, then ${PERF_S} s at $RATE_HZ Hz (waitset)"
run_ddsperf "$d_perf" "$tmp/ddsperf.out" "" ""
run_ddsperf "$d_perf_rate" "$tmp/ddsperf-rate.out" "${RATE_HZ}Hz waitset" "waitset"
grep ' size ' "$tmp/ddsperf.out" | tail -3
grep ' size ' "$tmp/ddsperf-rate.out" | tail -3

# 3. Lockstep throughput.
echo "== 3. lockstep throughput: dive-autopilot + dive-plant --mode lockstep --max-steps $STEPS"
"$autopilot" --domain "$d_lockstep" >"$tmp/autopilot-lockstep.log" 2>&1 &
pids+=($!); ap=$!
t0=$(date +%s.%N)
"$plant" --domain "$d_lockstep" --mode lockstep --max-steps "$STEPS" >"$tmp/plant-lockstep.log" 2>&1 || {
  echo "bench-dds: dive-plant failed" >&2; cat "$tmp/plant-lockstep.log" >&2; exit 1; }
t1=$(date +%s.%N)
stop "$ap"
grep -v 'multicast-capable' "$tmp/plant-lockstep.log"

# Summary.
PYTHONPATH="$root/tools" python3 - "$tmp" "$t0" "$t1" "$STEPS" "$RATE_HZ" "$PERF_S" <<'EOF'
import json, re, statistics, sys
from datetime import datetime

from dive.ddsperf import round_trip_us

tmp, t0, t1, steps, rate_hz, perf_s = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4]), \
    sys.argv[5], sys.argv[6]

lat = next(json.loads(l) for l in open(f"{tmp}/latency.out") if l.startswith("{"))

def ddsperf(path):
    """Per-second ping lines: '... size 12 mean 33us min 9us 50% 33us 90% 49us 99% 80us max 1822us cnt 14948'.
    The run's median is taken as the count-weighted median of the per-second medians; every latency returned
    is a round trip (the printed half round trip doubled); roundtrips_per_s_counted is the busiest second's
    'cnt' (a direct count, independent of the halving)."""
    rows = []
    for line in open(path):
        m = re.search(r" size \d+ .*?50% ([\d.]+)us .*?99% ([\d.]+)us .*?cnt (\d+)", line)
        if m:
            rows.append((float(m.group(1)), float(m.group(2)), int(m.group(3))))
    if not rows:
        sys.exit(f"bench-dds: no roundtrip lines in {path}")
    total = sum(c for _, _, c in rows)
    acc, p50 = 0, rows[0][0]
    for v, _, c in sorted(rows):
        acc += c
        if acc * 2 >= total:
            p50 = v
            break
    # ddsperf prints half the round trip (tools/dive/ddsperf.py): doubled, round trip against round trip.
    return {"p50_us": round_trip_us(p50),
            "p99_us_median_of_seconds": round_trip_us(statistics.median(r[1] for r in rows)),
            "printed_p50_us": p50, "roundtrips": total, "roundtrips_per_s_counted": max(c for _, _, c in rows)}

perf, perf_rate = ddsperf(f"{tmp}/ddsperf.out"), ddsperf(f"{tmp}/ddsperf-rate.out")

def stamp(line):  # spdlog: [2026-12-14 20:43:21.825] [info] ...
    return datetime.strptime(line[1:24], "%Y-%m-%d %H:%M:%S.%f").timestamp()

log = [l for l in open(f"{tmp}/plant-lockstep.log") if l.startswith("[")]
start = next(stamp(l) for l in log if "dive-plant: vehicle" in l)
first = next((stamp(l) for l in log if "commands from 'l1' resumed" in l), start)
stop = next(stamp(l) for l in log if "dive-plant: stopped after" in l)
wall = t1 - t0
lockstep = {"steps": steps, "wall_s": round(wall, 3), "steps_per_s": round(steps / wall),
            "discovery_s": round(first - start, 3),
            "steps_per_s_after_discovery": round(steps / (stop - first)) if stop > first else None}

ratio = lat["latency_us"]["p50"] / perf["p50_us"]
ratio_rate = lat["latency_us"]["p50"] / perf_rate["p50_us"]
ok = lambda b: "ok" if b else "MISS"
print()
print(f"{'metric':<52} {'measured':>12}  {'target':<10}")
print(f"{'state->command latency p50 @ ' + rate_hz + ' Hz (us)':<52} {lat['latency_us']['p50']:>12.1f}")
print(f"{'state->command latency p99 @ ' + rate_hz + ' Hz (us)':<52} {lat['latency_us']['p99']:>12.1f}")
print(f"{'  (min / max, us; missing steps)':<52} {lat['latency_us']['min']:>5.0f} / {lat['latency_us']['max']:<5.0f}"
      f"  {lat['missing']} missing")
print(f"{'  legs p50: to autopilot (incl. law) / back (us)':<52} {lat['leg_to_autopilot_us']['p50']:>5.0f} / "
      f"{lat['leg_back_us']['p50']:<5.0f}")
print(f"{'ddsperf round trip p50, back-to-back, ' + perf_s + ' s (us)':<52} {perf['p50_us']:>12.1f}")
print(f"{'  (printed half round trip p50; busiest second, rt/s)':<52} {perf['printed_p50_us']:>5.1f} / {perf['roundtrips_per_s_counted']:<6}")
print(f"{'ratio loop p50 / ddsperf p50':<52} {ratio:>11.2f}x  <= 1.5x     {ok(ratio <= 1.5)}")
print(f"{'ddsperf round trip p50 @ ' + rate_hz + ' Hz waitset (us), context':<52} {perf_rate['p50_us']:>12.1f}")
print(f"{'ratio loop p50 / ddsperf p50 @ ' + rate_hz + ' Hz, context':<52} {ratio_rate:>11.2f}x")
print(f"{'lockstep throughput, wall start->exit (steps/s)':<52} {lockstep['steps_per_s']:>12}  >= 5000     "
      f"{ok(lockstep['steps_per_s'] >= 5000)}")
print(f"{'  discovery (plant start -> first command, s)':<52} {lockstep['discovery_s']:>12.3f}")
if lockstep["steps_per_s_after_discovery"]:
    print(f"{'  throughput after discovery (steps/s)':<52} {lockstep['steps_per_s_after_discovery']:>12}")
print(json.dumps({"latency": lat, "ddsperf": perf, "ddsperf_at_rate": perf_rate, "ratio": round(ratio, 3),
                  "ratio_at_rate": round(ratio_rate, 3), "lockstep": lockstep}))
EOF
