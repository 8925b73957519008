#!/usr/bin/env bash
# The cost of DDS Security (issue 10), secure against plain, in one run on this machine. Not a timed
# test: prints figures and exits 0 whether or not the target is met (non-zero only when something
# could not be run). Builds nothing: expects `cmake --build --preset default`.
#
#   tools/bench-security.sh
#   RUNS=3 SAMPLES=3000 RATE_HZ=100 SYSTEM_S=20 tools/bench-security.sh   # the defaults
#
# Each run, plain then secure (interleaved, so drift in the machine's load hits both alike):
# 1. state->command latency: dive-autopilot + bench/dds_loop_latency playing the plant (enclave
#    `plant`) at RATE_HZ for SAMPLES states; p50/p99, and the CPU time the autopilot used per sample.
# 2. the whole vehicle in real time for SYSTEM_S wall seconds (dive-plant, dive-autopilot,
#    dive-watchdog, dive-record, each with its own enclave): CPU % of each service from /proc.
# Secure = a fresh keystore from tools/dive-keystore, governance as shipped (discovery and every dive topic
# encrypted, every RTPS message and the liveliness messages signed). Unsigned = payloads encrypted only (what
# signing costs). sign-encrypt = each submessage signed instead of each message. Plain = DIVE_INSECURE=1.
#   BENCH_SECURITY_MODES="plain unsigned secure sign-encrypt" tools/bench-security.sh
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/dive/bench.sh"

RUNS="${RUNS:-3}"
SAMPLES="${SAMPLES:-3000}"
RATE_HZ="${RATE_HZ:-100}"
SYSTEM_S="${SYSTEM_S:-20}"
# One domain id (the flock directory of tools/dive/domain.py); $root, $B, $tmp and $pids (cleaned up on
# exit) as tools/dive/bench.sh says.
bench_start bench-security 1 services/dive-plant/dive-plant services/dive-autopilot/dive-autopilot \
  services/dive-watchdog/dive-watchdog services/dive-record/dive-record bench/dds_loop_latency
export DIVE_LOG_LEVEL=warn DIVE_DOMAIN="${DIVE_CLAIMED_DOMAINS[0]}"
svc="$B/services"
latency="$B/bench/dds_loop_latency"
# Each secured mode's keystore: the dive-keystore init options of its governance.
declare -A MODE_GOVERNANCE=(
  [secure]=""
  [unsigned]="--rtps-protection NONE --liveliness-protection NONE --metadata-protection NONE --data-protection ENCRYPT"
  [sign-encrypt]="--rtps-protection NONE --metadata-protection SIGN --data-protection ENCRYPT"
)
read -ra MODES <<<"${BENCH_SECURITY_MODES:-plain unsigned secure}"   # plain and any of MODE_GOVERNANCE
for mode in "${MODES[@]}"; do
  [[ $mode == plain ]] && continue
  [[ -v MODE_GOVERNANCE[$mode] ]] || { echo "bench-security: unknown mode $mode" >&2; exit 1; }
  # shellcheck disable=SC2086  # the options are words
  bash tools/dive-keystore init "$tmp/keystore-$mode" ${MODE_GOVERNANCE[$mode]} >/dev/null
done
ticks=$(getconf CLK_TCK)
cpu_ticks() { awk '{print $14 + $15}' "/proc/$1/stat"; }  # utime + stime of a live process
rss_kib() { awk '/^VmRSS:/ {print $2}' "/proc/$1/status"; }  # resident set of a live process

# mode_env MODE ENCLAVE: the environment a process of that mode runs with.
mode_env() {
  if [[ $1 == plain ]]; then echo "DIVE_INSECURE=1"; else echo "DIVE_KEYSTORE=$tmp/keystore-$1 DIVE_ENCLAVE=$2"; fi
}

echo "== machine: $(nproc) vCPU $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(. /etc/os-release && echo "$PRETTY_NAME"), load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "== commit $(git rev-parse --short HEAD 2>/dev/null || echo unknown), domain $DIVE_DOMAIN, $RUNS runs"
results="$tmp/results.jsonl"
for ((run = 1; run <= RUNS; run++)); do
  for mode in "${MODES[@]}"; do
    # 1. latency
    env $(mode_env $mode autopilot) "$svc/dive-autopilot/dive-autopilot" >"$tmp/ap.log" 2>&1 &
    ap=$!; pids+=("$ap")
    rc=0
    env $(mode_env $mode plant) "$latency" --rate-hz "$RATE_HZ" --samples "$SAMPLES" --discovery-timeout-s 30 \
      >"$tmp/lat.out" 2>"$tmp/lat.err" || rc=$?
    ap_ticks=$(cpu_ticks "$ap")
    stop "$ap"
    if [[ $rc -ne 0 && $rc -ne 1 ]]; then
      echo "bench-security: dds_loop_latency ($mode) failed rc $rc" >&2; cat "$tmp/lat.err" "$tmp/ap.log" >&2; exit 1
    fi
    lat=$(grep '^{' "$tmp/lat.out")
    # 2. the whole vehicle, real time
    declare -A spids=()
    for s in plant autopilot watchdog record; do
      enclave=$s; [[ $s == record ]] && enclave=recorder
      extra=(); [[ $s == record ]] && extra=(--out "$tmp/rec-$mode-$run")
      env $(mode_env $mode $enclave) "$svc/dive-$s/dive-$s" "${extra[@]}" >"$tmp/$s.log" 2>&1 &
      spids[$s]=$!; pids+=("$!")
    done
    t0=$(date +%s.%N); declare -A c0=()
    for s in "${!spids[@]}"; do c0[$s]=$(cpu_ticks "${spids[$s]}"); done
    # Wall time is the measurement window here, not a synchronisation: the services run meanwhile.
    sleep "$SYSTEM_S"
    t1=$(date +%s.%N); cpu_json="{"
    for s in plant autopilot watchdog record; do
      c1=$(cpu_ticks "${spids[$s]}")
      cpu_json+="\"$s\": $(python3 -c "print(round(100.0 * ($c1 - ${c0[$s]}) / $ticks / ($t1 - $t0), 2))"),"
    done
    cpu_json="${cpu_json%,}}"
    rss_json="{"
    for s in plant autopilot watchdog record; do rss_json+="\"$s\": $(rss_kib "${spids[$s]}"),"; done
    rss_json="${rss_json%,}}"
    for s in "${!spids[@]}"; do stop "${spids[$s]}"; done
    unset spids c0
    echo "{\"run\": $run, \"mode\": \"$mode\", \"latency\": $lat, \"autopilot_cpu_us_per_sample\": $(python3 -c "print(round(1e6 * $ap_ticks / $ticks / ($SAMPLES), 1))"), \"cpu_percent\": $cpu_json, \"rss_kib\": $rss_json}" >>"$results"
    echo "run $run $mode: $(grep -v '^{' "$tmp/lat.out" | head -1)"
    echo "              CPU %: $cpu_json  RSS KiB: $rss_json"
  done
done

python3 - "$results" <<'EOF'
import json, statistics, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
def stats(xs):
    return f"{min(xs):.1f} | {statistics.median(xs):.1f} | {max(xs):.1f}"
modes = list(dict.fromkeys(r["mode"] for r in rows))  # in the order run
by = {m: [r for r in rows if r["mode"] == m] for m in modes}
print("\n| metric | " + " | ".join(f"{m} min | median | max" for m in modes) + " |")
print("|---|" + "---|---|---|" * len(modes))
def row(label, value):
    print(f"| {label} | " + " | ".join(stats([value(r) for r in by[m]]) for m in modes) + " |")
for key, label in (("p50", "state->command p50 (us)"), ("p99", "state->command p99 (us)")):
    row(label, lambda r, key=key: r["latency"]["latency_us"][key])
row("autopilot CPU per sample (us)", lambda r: r["autopilot_cpu_us_per_sample"])
for s in ("plant", "autopilot", "watchdog", "record"):
    row(f"CPU % dive-{s}, whole vehicle real time", lambda r, s=s: r["cpu_percent"][s])
for s in ("plant", "autopilot", "watchdog", "record"):
    row(f"RSS dive-{s} at the window's end (MiB)", lambda r, s=s: r["rss_kib"][s] / 1024)
def p50(m):
    return statistics.median(r["latency"]["latency_us"]["p50"] for r in by[m])
for m in modes[1:]:
    ratio = p50(m) / p50("plain")
    print(f"ratio {m}/plain p50 (medians): {ratio:.2f}x (target <= 1.5x: {'met' if ratio <= 1.5 else 'MISSED'})")
print(json.dumps({"runs": rows}))  # the per-run figures, for bench/run
EOF
