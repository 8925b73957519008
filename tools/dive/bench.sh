# Shell side of tools/dive/ for the bench scripts (source it).
#   bench_start NAME N EXE...  the start every bench shares: cd to the source tree $root; $B the build
#                     tree (build/default; the benches build nothing); exit 2 naming any EXE (a path under
#                     $B) not built; the loopback Cyclone configuration and config/ exported to every
#                     process; N domain ids claimed (claim_domains, exit 2 when fewer are free); then
#                     bench_processes. NAME prefixes its messages.
#   claim_domains N   sets DIVE_CLAIMED_DOMAINS (array) to N DDS domain ids nobody else holds (the flock
#                     directory of tools/dive/domain.py), locked on fds 20.. for as long as this shell runs
#                     (a shell must hold the flock itself); returns 1 when fewer are free. First id:
#                     BENCH_DOMAIN (default 1), last 230.
#   bench_processes   a scratch directory $tmp and the list $pids of started processes, both cleaned up on
#                     exit (SIGTERM, then wait); stop PID: SIGTERM (the services exit cleanly on it), wait.
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"

bench_start() {
  local name=$1 domains=$2 exe
  shift 2
  cd "$root"
  B="$root/build/default"
  for exe in "$@"; do
    [[ -x "$B/$exe" ]] || { echo "$name: $B/$exe not built (cmake --preset default && cmake --build --preset default)" >&2; exit 2; }
  done
  export CYCLONEDDS_URI="file://$root/config/cyclonedds.xml" DIVE_DDS_AUTODETERMINE=false DIVE_DDS_INTERFACE=lo
  export DIVE_CONFIG="$root/config"
  claim_domains "$domains" || {
    echo "$name: no $domains free DDS domain id(s) in ${DIVE_DOMAIN_LOCK_DIR:-/tmp/dive-dds-domains}" >&2; exit 2; }
  bench_processes
}

claim_domains() {
  local want=$1 lock_dir="${DIVE_DOMAIN_LOCK_DIR:-/tmp/dive-dds-domains}" id fd=20
  mkdir -p "$lock_dir"
  DIVE_CLAIMED_DOMAINS=()
  for ((id = ${BENCH_DOMAIN:-1}; id <= 230 && ${#DIVE_CLAIMED_DOMAINS[@]} < want; id++)); do
    eval "exec $fd>\"$lock_dir/$id.lock\""
    if flock -n "$fd"; then DIVE_CLAIMED_DOMAINS+=("$id"); fd=$((fd + 1)); else eval "exec $fd>&-"; fi
  done
  ((${#DIVE_CLAIMED_DOMAINS[@]} == want))
}

bench_processes() {
  tmp="$(mktemp -d)"
  pids=()
  trap bench_cleanup EXIT
}
bench_cleanup() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  rm -rf "$tmp"
}
stop() { kill -TERM "$1" 2>/dev/null || true; wait "$1" 2>/dev/null || true; }
