#!/usr/bin/env bash
# End-to-end test of the compose stack (issue 5): images built here, the real services on a Docker bridge
# network, driven and observed with divectl from a container on that network.
#
#   1 build     tools/build-base-image.sh (debian:bookworm-slim from the apt mirror, a no-op when present), then
#               the service image via `docker-compose build`
#   2 up        `compose up -d`: plant (realtime, time multiplier), autopilot, watchdog healthy; watchdog NOMINAL
#   3 table3    `divectl depth 10 --unit ft --wait --json` through the compose network (`compose run cli`):
#               settling time within 0.5 % of 120.2985 s, max bow within 2 % of 9.6232 deg, stern 2 % of 1.2490
#   4 kill      `docker kill` the autopilot -> watchdog BACKUP; restart (restart policy, else `docker start`) ->
#               NOMINAL
#   4b pause    `docker pause` the autopilot (cgroup freezer: a hung process) -> BACKUP; held; `docker unpause` ->
#               NOMINAL
#   5 netcut    `docker network disconnect` the autopilot -> BACKUP; held; `docker network connect` (same aliases)
#               -> NOMINAL
#   6 loss      20 % packet loss on the autopilot's interface for 60 s (netem in its network namespace; nftables
#               netdev egress drop where the kernel has no netem) -> the watchdog ends NOMINAL, the depth stays
#               within 2 % of the target throughout, no container restarted
#   7 down      `compose down -v` leaves no container, network or volume of the project
# Prints the timing of every step and a last line "e2e: N passed, M failed"; exits 1 on any failure.
# Without a usable Docker Engine it prints "e2e: SKIPPED ..." and exits 0. Cleans up on any exit (trap).
#
# Usage: tools/e2e-compose.sh [--from-scratch]
#   --from-scratch  first remove the service image and the base image and prune the build cache
#                   (docker image prune -f, docker builder prune -f): proves the build works on a fresh machine
# Environment:
#   DIVE_E2E_PROJECT          compose project name                    (default dive-e2e)
#   DIVE_E2E_TIME_MULTIPLIER  plant simulated s per wall s            (default 5)
#   DIVE_E2E_LOSS_PCT         packet loss in %                        (default 20)
#   DIVE_E2E_LOSS_S           how long the loss lasts, wall s         (default 60)
#   DIVE_E2E_CUT_S            how long the network cut lasts, wall s  (default 5)
#   DIVE_E2E_PAUSE_S          how long the autopilot is paused, wall s (default 5)
#   DIVE_E2E_TABLE3_ATTEMPTS  Table 3 attempts when one is invalidated by a watchdog BACKUP episode (default 2)
#   DIVE_E2E_ARTIFACTS        directory for logs (default: a new /tmp/dive-e2e.XXXXXX, kept)
#   DIVE_CONFIG_DIR           config mounted on /etc/dive in the services (default config/)
# Needs root (or passwordless sudo) for nsenter/tc/nft into the container's network namespace.
set -uo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
COMPOSE_FILE="$ROOT/docker/docker-compose.yml"
CHECK="$ROOT/tests/e2e/check.py"
PROJECT="${DIVE_E2E_PROJECT:-dive-e2e}"
MULT="${DIVE_E2E_TIME_MULTIPLIER:-5}"
LOSS_PCT="${DIVE_E2E_LOSS_PCT:-20}"
LOSS_S="${DIVE_E2E_LOSS_S:-60}"
CUT_S="${DIVE_E2E_CUT_S:-5}"
IMAGE="${DIVE_IMAGE:-dive-autopilot:latest}"
BASE_IMAGE="${DIVE_BASE_IMAGE:-debian:bookworm-slim}"
TARGET_FT=10
TARGET_M=3.048
BAND=0.02
FROM_SCRATCH=0
for arg in "$@"; do
  case "$arg" in
    --from-scratch) FROM_SCRATCH=1 ;;
    -h|--help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; exit 0 ;;
    *) echo "e2e-compose: unknown argument: $arg" >&2; exit 2 ;;
  esac
done

# ---------------------------------------------------------------------------------------------------- basics
now_ns() { date +%s%N; }
T0_NS=$(now_ns)
secs() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.1f", (b - a) / 1e9 }'; }  # secs FROM_NS TO_NS
stamp() { printf '[e2e +%6ss]' "$(secs "$T0_NS" "$(now_ns)")"; }
say() { echo "$(stamp) $*"; }
PASSED=0
FAILED=0
declare -a SUMMARY=()
pass() { PASSED=$((PASSED + 1)); SUMMARY+=("PASS  $1  ($(secs "$STEP_T0" "$(now_ns)") s)  $2"); say "PASS $1: $2"; }
fail() { FAILED=$((FAILED + 1)); SUMMARY+=("FAIL  $1  ($(secs "$STEP_T0" "$(now_ns)") s)  $2"); say "FAIL $1: $2"; }
STEP_T0=$T0_NS
step() { STEP_T0=$(now_ns); echo; say "==== $1"; }

if ! command -v docker >/dev/null 2>&1; then
  echo "e2e: SKIPPED: no docker CLI on this machine (the compose e2e test needs a Docker Engine)"
  exit 0
fi
if ! info_err="$(docker info 2>&1 >/dev/null)"; then
  echo "e2e: SKIPPED: no usable Docker Engine (docker info failed: $(tail -n1 <<<"$info_err"))"
  exit 0
fi
if docker-compose version >/dev/null 2>&1; then
  COMPOSE=(docker-compose)
elif docker compose version >/dev/null 2>&1; then
  COMPOSE=(docker compose)
else
  echo "e2e-compose: a Docker Engine is present but neither docker-compose nor 'docker compose' is installed" >&2
  echo "e2e: 0 passed, 1 failed"
  exit 1
fi
SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo -n"; fi

# One run per project at a time: the project name is fixed, so a second run (another shell, ctest) would tear
# down this one's stack in its first `down`. Wait for the lock instead.
LOCK="${TMPDIR:-/tmp}/dive-e2e-$PROJECT.lock"
exec 9>>"$LOCK"
if ! flock -n 9; then
  echo "e2e-compose: another e2e run holds $LOCK (project '$PROJECT'); waiting up to ${DIVE_E2E_LOCK_WAIT_S:-1200} s"
  if ! flock -w "${DIVE_E2E_LOCK_WAIT_S:-1200}" 9; then
    echo "e2e-compose: still locked; giving up"
    echo "e2e: 0 passed, 1 failed"
    exit 1
  fi
fi

ART="${DIVE_E2E_ARTIFACTS:-$(mktemp -d /tmp/dive-e2e.XXXXXX)}"
mkdir -p "$ART"
# A reused directory (ctest sets one): drop this script's files from the last run, nothing else.
for f in predown scratch base-image build up status depth depth.attempt1 depth.attempt2 table3 netem nft resume watch \
         compose stop down; do
  rm -f "$ART/$f".{log,json,jsonl,txt,err}
done
export DIVE_TIME_MULTIPLIER="$MULT"
# The config the services mount (docker-compose.yml: ${DIVE_CONFIG_DIR:-../config}); absolute for compose.
CONFIG_DIR="$(cd "$ROOT/docker" && cd "${DIVE_CONFIG_DIR:-../config}" && pwd)" || { echo "e2e-compose: no config dir" >&2; exit 2; }
export DIVE_CONFIG_DIR="$CONFIG_DIR"
dc() { "${COMPOSE[@]}" -p "$PROJECT" -f "$COMPOSE_FILE" "$@"; }

say "project '$PROJECT', compose file docker/docker-compose.yml, ${COMPOSE[*]} ($("${COMPOSE[@]}" version --short 2>/dev/null || echo '?')),"
say "engine $(docker version -f '{{.Server.Version}}' 2>/dev/null), time multiplier ${MULT}x, loss ${LOSS_PCT}% for ${LOSS_S} s, artifacts $ART"
say "load average $(cut -d' ' -f1-3 /proc/loadavg) on $(nproc) CPUs (a realtime test: heavy load can make the watchdog miss deadlines)"

# ---------------------------------------------------------------------------------------------------- cleanup
CLI_NAME="${PROJECT}_e2e_cli"
CLI_ID=""
AP_ID=""
PLANT_ID=""
WD_ID=""
WATCH_PID=""
LOSS_KIND=""
LOSS_IF=""
LOSS_NSPID=""
DOWN_DONE=0
loss_off() {
  [[ -n $LOSS_KIND ]] || return 0
  case "$LOSS_KIND" in
    netem) $SUDO nsenter -t "$LOSS_NSPID" -n tc qdisc del dev "$LOSS_IF" root 2>/dev/null ;;
    nft) $SUDO nsenter -t "$LOSS_NSPID" -n nft delete table netdev dive_e2e_loss 2>/dev/null ;;
  esac
  LOSS_KIND=""
}
cleanup() {
  local rc=$?
  set +e
  trap - EXIT INT TERM
  if [[ -n $WATCH_PID ]]; then kill "$WATCH_PID" 2>/dev/null; wait "$WATCH_PID" 2>/dev/null; fi
  loss_off
  [[ -n ${AP_ID:-} ]] && docker unpause "$AP_ID" >/dev/null 2>&1  # a paused container would block down
  if [[ $DOWN_DONE -ne 1 ]]; then
    say "cleanup: ${COMPOSE[*]} -p $PROJECT down -v --remove-orphans"
    dc logs --no-color --timestamps >"$ART/compose.log" 2>&1
    dc down -v --remove-orphans --timeout 5 >>"$ART/down.log" 2>&1
  fi
  exit "$rc"
}
trap cleanup EXIT
trap 'say "interrupted"; exit 130' INT
trap 'say "terminated"; exit 143' TERM

# ---------------------------------------------------------------------------------------------------- helpers
# Poll `divectl status --json` in the helper cli container; sets S_MODE S_REASON S_SINCE S_DEPTH S_AP.
# S_MODE is GONE when the cli container no longer runs (the stack was removed under the test).
poll_status() {
  local line
  line="$(docker exec "$CLI_ID" divectl status --json 2>/dev/null | python3 "$CHECK" status)"
  read -r S_MODE S_REASON S_SINCE S_DEPTH S_AP <<<"$line"
  if [[ $S_MODE == NONE && $(docker inspect -f '{{.State.Running}}' "$CLI_ID" 2>/dev/null) != true ]]; then
    S_MODE=GONE
    S_REASON=cli_container_not_running
  fi
  echo "$(now_ns) $line" >>"$ART/status.log"
}
# wait_mode MODE AFTER_NS TIMEOUT_S: until the watchdog reports MODE entered at or after AFTER_NS.
wait_mode() {
  local want=$1 after=$2 deadline=$(( $(now_ns) + $3 * 1000000000 )) last=""
  while (( $(now_ns) < deadline )); do
    poll_status
    if [[ "$S_MODE/$S_REASON" != "$last" ]]; then
      say "  watchdog $S_MODE ($S_REASON), depth $S_DEPTH m, autopilot seen $S_AP"
      last="$S_MODE/$S_REASON"
    fi
    if [[ $S_MODE == "$want" ]] && (( S_SINCE >= after )); then return 0; fi
    [[ $S_MODE == GONE ]] && return 1
  done
  return 1
}
# hold_backup FROM_NS SECONDS: keeps polling until FROM_NS + SECONDS; HELD_OK=1 if the watchdog stayed in BACKUP
# the whole time (a fault held open must not be handed back to the autopilot).
hold_backup() {
  HELD_OK=1
  while (( $(now_ns) < $1 + $2 * 1000000000 )); do
    poll_status
    [[ $S_MODE == BACKUP ]] || { HELD_OK=0; [[ $S_MODE == GONE ]] && break; }
  done
}
health() { docker inspect -f '{{if .State.Health}}{{.State.Health.Status}}{{else}}{{.State.Status}}{{end}}' "$1" 2>/dev/null; }
# wait_healthy TIMEOUT_S ID...
wait_healthy() {
  local deadline=$(( $(now_ns) + $1 * 1000000000 )) id all
  shift
  while (( $(now_ns) < deadline )); do
    all=1
    for id in "$@"; do [[ $(health "$id") == healthy ]] || all=0; done
    ((all)) && return 0
    sleep 0.5  # poll interval
  done
  return 1
}
depth_ok() { awk -v d="$1" -v t="$TARGET_M" -v b="$BAND" 'BEGIN { e = d - t; if (e < 0) e = -e; exit !(e <= b * t) }'; }
plant_takeover_after() {  # first "command source X -> 'backup'" logged by the plant after NS: prints seconds
  docker logs "$PLANT_ID" 2>&1 | awk -v t="$1" '/command source .* -> .backup./ {
      if (match($0, /wall [0-9]+ ns/)) { w = substr($0, RSTART + 5, RLENGTH - 8) + 0; if (w >= t) { printf "%.3f", (w - t) / 1e9; exit } } }'
}
# The watchdog latches BACKUP after more than modes.max_auto_recoveries faults (NOMINAL -> BACKUP entries) within
# modes.recovery_window_s, until an operator resume (issue 4); with modes.require_operator_ack every recovery needs
# one. recover_nominal AFTER_NS TIMEOUT_S waits for NOMINAL entered at/after AFTER_NS, and first sends
# `divectl resume` (as the operator would, and says so in RESUME_NOTE) only when the latch is engaged.
MAX_REC=$(awk '$1 == "max_auto_recoveries:" { print $2 }' "$CONFIG_DIR/watchdog.yaml" 2>/dev/null)
NEED_ACK=$(awk '$1 == "require_operator_ack:" { print $2 }' "$CONFIG_DIR/watchdog.yaml" 2>/dev/null)
LAST_RESUME_NS=0
RESUME_NOTE=""
recover_nominal() {
  local after=$1 timeout=$2 n
  RESUME_NOTE=""
  n=$(python3 "$CHECK" entries "$ART/watch.jsonl" "$LAST_RESUME_NS" 2>/dev/null || echo 0)
  if [[ $NEED_ACK == true ]] || { [[ -n $MAX_REC ]] && (( n > MAX_REC )); }; then
    RESUME_NOTE=" (latched after $n faults > modes.max_auto_recoveries ${MAX_REC:-?}: operator divectl resume)"
    [[ $NEED_ACK == true ]] && RESUME_NOTE=" (modes.require_operator_ack: operator divectl resume)"
    say "watchdog latched BACKUP$RESUME_NOTE"
    docker exec "$CLI_ID" divectl resume >>"$ART/resume.log" 2>&1
    LAST_RESUME_NS=$(now_ns)
  fi
  wait_mode NOMINAL "$after" "$timeout"
}
# " [crashed and restarted by the policy: plant x1]" when a service process died on its own (RestartCount).
crash_note() {
  local name id n out=""
  for name in plant autopilot watchdog; do
    case $name in plant) id=$PLANT_ID ;; autopilot) id=$AP_ID ;; watchdog) id=$WD_ID ;; esac
    n=$(docker inspect -f '{{.RestartCount}}' "$id" 2>/dev/null || echo 0)
    ((n > 0)) && out+=" $name x$n"
  done
  [[ -n $out ]] && echo " [crashed and restarted by the policy:$out; see $ART/compose.log]"
}
started() { docker inspect -f '{{.State.StartedAt}} restarts={{.RestartCount}} running={{.State.Running}}' "$1"; }

# ==================================================================================================== 1 build
step "1 build: base image + service image$( ((FROM_SCRATCH)) && echo ' (from scratch)')"
dc down -v --remove-orphans --timeout 5 >"$ART/predown.log" 2>&1  # leftovers of an interrupted run
if ((FROM_SCRATCH)); then
  say "removing $IMAGE and $BASE_IMAGE, pruning dangling images and the build cache"
  docker image rm -f "$IMAGE" "$BASE_IMAGE" >"$ART/scratch.log" 2>&1
  docker image prune -f >>"$ART/scratch.log" 2>&1
  docker builder prune -f >>"$ART/scratch.log" 2>&1
  say "  $(grep -h 'Total reclaimed space' "$ART/scratch.log" | paste -sd' ' - || true)"
  for img in "$IMAGE" "$BASE_IMAGE"; do
    if docker image inspect "$img" >/dev/null 2>&1; then say "  WARNING: $img is still present (in use?), not a build from scratch"; fi
  done
fi
build_ok=1
t=$(now_ns)
if bash "$ROOT/tools/build-base-image.sh" >"$ART/base-image.log" 2>&1; then
  say "base image: $(tail -n1 "$ART/base-image.log") [$(secs "$t" "$(now_ns)") s]"
else
  tail -n 20 "$ART/base-image.log"; build_ok=0
fi
T_BASE=$(secs "$t" "$(now_ns)")
t=$(now_ns)
if ((build_ok)); then
  # One build: every service uses the same image; building "plant" tags it.
  # --force-rm: a failed step leaves no intermediate container behind.
  if dc build --force-rm plant >"$ART/build.log" 2>&1; then
    say "service image: $IMAGE $(docker image inspect -f '{{.Id}}' "$IMAGE" | cut -c8-19)," \
        "$(docker image inspect -f '{{.Size}}' "$IMAGE" | awk '{ printf "%.0f MB", $1 / 1e6 }')" \
        "[$(secs "$t" "$(now_ns)") s, $(grep -c '^Step ' "$ART/build.log") Dockerfile steps, $(grep -c 'Using cache' "$ART/build.log") cached]"
  else
    tail -n 30 "$ART/build.log"; build_ok=0
  fi
fi
T_IMAGE=$(secs "$t" "$(now_ns)")
if ((build_ok)); then pass build "base ${T_BASE} s, service image ${T_IMAGE} s"; else fail build "see $ART/base-image.log, $ART/build.log"; fi

# ==================================================================================================== 2 up
step "2 up: plant (realtime, ${MULT}x), autopilot, watchdog"
up_ok=0
if ((build_ok)) && dc up -d --no-build >"$ART/up.log" 2>&1; then
  PLANT_ID=$(dc ps -q plant); AP_ID=$(dc ps -q autopilot); WD_ID=$(dc ps -q watchdog)
  if [[ -n $PLANT_ID && -n $AP_ID && -n $WD_ID ]] && wait_healthy 60 "$PLANT_ID" "$AP_ID" "$WD_ID"; then
    say "healthy: plant $(health "$PLANT_ID"), autopilot $(health "$AP_ID"), watchdog $(health "$WD_ID")"
    # A long-lived divectl container on the network: status polls by `docker exec`, and a state/mode log.
    if dc run -d --name "$CLI_NAME" --entrypoint sleep cli infinity >>"$ART/up.log" 2>&1; then
      CLI_ID=$(docker inspect -f '{{.Id}}' "$CLI_NAME")
      docker exec "$CLI_ID" divectl watch --json --rate-hz 10 >"$ART/watch.jsonl" 2>"$ART/watch.err" 9>&- &
      WATCH_PID=$!
      t_up=$(now_ns)
      if wait_mode NOMINAL 0 60; then
        up_ok=1
        pass up "all healthy, watchdog NOMINAL ($S_REASON) $(secs "$t_up" "$(now_ns)") s after the cli came up"
      else
        fail up "watchdog not NOMINAL within 60 s (mode $S_MODE $S_REASON)"
      fi
    else
      fail up "cannot start the cli container (see $ART/up.log)"
    fi
  else
    fail up "services not healthy within 60 s: plant $(health "$PLANT_ID") autopilot $(health "$AP_ID") watchdog $(health "$WD_ID")"
  fi
elif ((build_ok)); then
  tail -n 20 "$ART/up.log"
  fail up "compose up failed (see $ART/up.log)"
else
  fail up "not run: no image"
fi
if ((!up_ok)); then
  STEP_T0=$(now_ns)
  for name in table3 kill pause netcut loss; do fail "$name" "not run: the stack did not come up"; done
fi

# ==================================================================================================== 3 table3
# require_nominal NAME: the phase starts from NOMINAL (30 s grace), else it fails.
require_nominal() {
  poll_status
  [[ $S_MODE == NOMINAL ]] && return 0
  if ! recover_nominal 0 30; then fail "$1" "not NOMINAL at the start (mode $S_MODE $S_REASON)"; return 1; fi
  [[ -z $RESUME_NOTE ]] || say "phase starts after an operator resume$RESUME_NOTE"
}
if ((up_ok)); then
  step "3 table3: divectl depth $TARGET_FT --unit ft --wait --json (compose run cli)"
  # The figures are the L1 law's only if it drove the planes throughout: a watchdog BACKUP episode during the
  # manoeuvre (on a loaded machine the 0.25 s status deadline can be missed) invalidates the attempt, which is
  # then repeated once from a fresh stack (plant at rest at the surface, watchdog fault count reset). Figures
  # out of tolerance without such an episode fail at once.
  timeout_s=$(awk -v m="$MULT" 'BEGIN { printf "%d", 280 / m + 60 }')
  attempts=${DIVE_E2E_TABLE3_ATTEMPTS:-2}
  for ((attempt = 1; attempt <= attempts; attempt++)); do
    t=$(now_ns)
    dc run --rm -T cli depth "$TARGET_FT" --unit ft --wait --json --timeout-s "$timeout_s" \
      >"$ART/depth.json" 2>"$ART/depth.err"
    rc=$?
    t_end=$(now_ns)
    wall=$(secs "$t" "$t_end")
    episodes=$(python3 "$CHECK" entries "$ART/watch.jsonl" "$t" 2>/dev/null || echo 0)
    say "divectl exit $rc after $wall s wall, watchdog BACKUP episodes during it: $episodes, load average" \
        "$(cut -d' ' -f1-3 /proc/loadavg) on $(nproc) CPUs: $(cat "$ART/depth.json")"
    if ((rc == 0)) && python3 "$CHECK" table3 <"$ART/depth.json" | tee "$ART/table3.txt"; then
      pass table3 "$(python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); print("Ts %.4f s, bow %.4f deg, stern %.4f deg" % (d["settling_time_s"], d["max_bow_deg"], d["max_stern_deg"]))' "$ART/depth.json"), $wall s wall at ${MULT}x$( ((attempt > 1)) && echo ", attempt $attempt")"
      break
    fi
    [[ -s $ART/table3.txt ]] || tail -n 5 "$ART/depth.err"
    cp "$ART/depth.json" "$ART/depth.attempt$attempt.json" 2>/dev/null
    if ((episodes == 0 || attempt == attempts)); then
      fail table3 "divectl exit $rc, BACKUP episodes $episodes; $(paste -sd';' "$ART/table3.txt" 2>/dev/null)$(crash_note)"
      break
    fi
    say "attempt $attempt invalidated by $episodes watchdog BACKUP episode(s): restarting plant, autopilot, watchdog"
    t_rs=$(now_ns)
    dc restart --timeout 5 plant autopilot watchdog >>"$ART/up.log" 2>&1
    if ! { wait_healthy 60 "$PLANT_ID" "$AP_ID" "$WD_ID" && wait_mode NOMINAL "$t_rs" 60; }; then
      fail table3 "stack not NOMINAL again after the restart (mode $S_MODE $S_REASON)$(crash_note)"
      break
    fi
    LAST_RESUME_NS=$S_SINCE  # a new watchdog process: its fault count starts at its first NOMINAL
  done

  # ================================================================================================== 4 kill
  step "4 kill: docker kill the autopilot -> BACKUP -> restart -> NOMINAL"
  if require_nominal kill; then
    t_kill=$(now_ns)
    docker kill "$AP_ID" >/dev/null
    say "killed autopilot container $(cut -c1-12 <<<"$AP_ID")"
    if wait_mode BACKUP "$t_kill" 15; then
      det=$(secs "$t_kill" "$S_SINCE")
      reason_kill="$S_REASON"
      takeover=$(plant_takeover_after "$t_kill")
      say "BACKUP ($S_REASON) $det s after docker kill${takeover:+; plant on the backup commands $takeover s after it}"
      # Restart policy first (unless-stopped does not restart a container stopped by `docker kill`), else start.
      how="docker start"
      deadline=$(( $(now_ns) + 3000000000 ))
      while (( $(now_ns) < deadline )); do
        if [[ $(docker inspect -f '{{.State.Running}}' "$AP_ID") == true ]]; then how="restart policy"; break; fi
        sleep 0.2  # poll interval
      done
      t_start=$(now_ns)
      [[ $how == "docker start" ]] && docker start "$AP_ID" >/dev/null
      say "autopilot restarted by $how"
      if wait_healthy 30 "$AP_ID" && recover_nominal "$t_start" 60; then
        rec=$(secs "$t_start" "$S_SINCE")
        if depth_ok "$S_DEPTH"; then
          pass kill "BACKUP ($reason_kill) after $det s; restarted by $how; NOMINAL ($S_REASON) $rec s after the restart$RESUME_NOTE; depth $S_DEPTH m"
        else
          fail kill "NOMINAL again but depth $S_DEPTH m is outside ${BAND} of $TARGET_M m$(crash_note)"
        fi
      else
        fail kill "not NOMINAL within 60 s of the restart (health $(health "$AP_ID"), mode $S_MODE $S_REASON)$(crash_note)"
      fi
    else
      fail kill "watchdog did not enter BACKUP within 15 s of docker kill (mode $S_MODE $S_REASON)$(crash_note)"
      docker start "$AP_ID" >/dev/null 2>&1
    fi
  fi

  # ================================================================================================== 4b pause
  PAUSE_S=${DIVE_E2E_PAUSE_S:-5}
  step "4b pause: docker pause/unpause the autopilot (${PAUSE_S} s frozen)"
  if require_nominal pause; then
    t_pause=$(now_ns)
    docker pause "$AP_ID" >/dev/null
    if wait_mode BACKUP "$t_pause" 15; then
      det=$(secs "$t_pause" "$S_SINCE")
      reason_pause="$S_REASON"
      say "BACKUP ($S_REASON) $det s after docker pause"
      hold_backup "$t_pause" "$PAUSE_S"
      t_un=$(now_ns)
      docker unpause "$AP_ID" >/dev/null
      if recover_nominal "$t_un" 60; then
        rec=$(secs "$t_un" "$S_SINCE")
        if ((HELD_OK)) && depth_ok "$S_DEPTH"; then
          pass pause "BACKUP ($reason_pause) after $det s; unpaused at $(secs "$t_pause" "$t_un") s; NOMINAL ($S_REASON) $rec s after unpause$RESUME_NOTE; depth $S_DEPTH m"
        else
          fail pause "held BACKUP while paused: $HELD_OK; depth $S_DEPTH m$(crash_note)"
        fi
      else
        fail pause "not NOMINAL within 60 s of the unpause (mode $S_MODE $S_REASON)$(crash_note)"
      fi
    else
      fail pause "watchdog did not enter BACKUP within 15 s of docker pause (mode $S_MODE $S_REASON)$(crash_note)"
      docker unpause "$AP_ID" >/dev/null 2>&1
    fi
  fi

  # ================================================================================================== 5 netcut
  step "5 netcut: docker network disconnect/connect the autopilot (${CUT_S} s cut)"
  if require_nominal netcut; then
    net=$(docker inspect -f '{{range $k, $v := .NetworkSettings.Networks}}{{$k}} {{end}}' "$AP_ID" | awk '{ print $1 }')
    aliases=$(docker inspect -f "{{with index .NetworkSettings.Networks \"$net\"}}{{join .Aliases \" \"}}{{end}}" "$AP_ID")
    ip_before=$(docker inspect -f "{{with index .NetworkSettings.Networks \"$net\"}}{{.IPAddress}}{{end}}" "$AP_ID")
    say "autopilot on $net at $ip_before, aliases: $aliases"
    t_cut=$(now_ns)
    docker network disconnect "$net" "$AP_ID"
    if wait_mode BACKUP "$t_cut" 15; then
      det=$(secs "$t_cut" "$S_SINCE")
      reason_cut="$S_REASON"
      say "BACKUP ($S_REASON) $det s after the disconnect"
      hold_backup "$t_cut" "$CUT_S"
      alias_args=()
      for a in $aliases; do alias_args+=(--alias "$a"); done
      t_re=$(now_ns)
      docker network connect "${alias_args[@]}" "$net" "$AP_ID"
      ip_after=$(docker inspect -f "{{with index .NetworkSettings.Networks \"$net\"}}{{.IPAddress}}{{end}}" "$AP_ID")
      say "reconnected after $(secs "$t_cut" "$t_re") s at $ip_after$([[ $ip_after != "$ip_before" ]] && echo " (WAS $ip_before)")"
      if recover_nominal "$t_re" 60; then
        rec=$(secs "$t_re" "$S_SINCE")
        if ((HELD_OK)) && depth_ok "$S_DEPTH"; then
          pass netcut "BACKUP ($reason_cut) after $det s; reconnected at $(secs "$t_cut" "$t_re") s; NOMINAL ($S_REASON) $rec s after reconnect$RESUME_NOTE; depth $S_DEPTH m"
        else
          fail netcut "held BACKUP during the cut: $HELD_OK; depth $S_DEPTH m$(crash_note)"
        fi
      else
        fail netcut "not NOMINAL within 60 s of the reconnect (mode $S_MODE $S_REASON, autopilot seen $S_AP)$(crash_note)"
      fi
    else
      fail netcut "watchdog did not enter BACKUP within 15 s of the disconnect (mode $S_MODE $S_REASON)$(crash_note)"
      docker network connect "$net" "$AP_ID" 2>/dev/null
    fi
  fi

  # ================================================================================================== 6 loss
  step "6 loss: ${LOSS_PCT}% packet loss on the autopilot for ${LOSS_S} s"
  if require_nominal loss; then
    before="$(started "$PLANT_ID") | $(started "$AP_ID") | $(started "$WD_ID")"
    LOSS_NSPID=$(docker inspect -f '{{.State.Pid}}' "$AP_ID")
    LOSS_IF=$($SUDO nsenter -t "$LOSS_NSPID" -n ip -o -4 route show default | awk '{ for (i = 1; i < NF; i++) if ($i == "dev") { print $(i + 1); exit } }')
    loss_ok=1
    t_on=$(now_ns)
    if $SUDO nsenter -t "$LOSS_NSPID" -n tc qdisc add dev "$LOSS_IF" root netem loss "${LOSS_PCT}%" 2>"$ART/netem.err"; then
      LOSS_KIND=netem
      LOSS_USED="netem"
      say "tc qdisc add dev $LOSS_IF root netem loss ${LOSS_PCT}% (autopilot netns, pid $LOSS_NSPID)"
    else
      say "netem unavailable ($(head -n1 "$ART/netem.err")): same loss with an nftables netdev egress rule on $LOSS_IF"
      if $SUDO nsenter -t "$LOSS_NSPID" -n nft -f - <<EOF 2>"$ART/nft.err"
table netdev dive_e2e_loss {
  chain egress {
    type filter hook egress device "$LOSS_IF" priority 0; policy accept;
    numgen random mod 100 < $LOSS_PCT counter drop
  }
}
EOF
      then
        LOSS_KIND=nft
        LOSS_USED="nftables netdev egress drop, no netem in this kernel"
        say "nft: table netdev dive_e2e_loss, egress $LOSS_IF: numgen random mod 100 < $LOSS_PCT drop"
      else
        loss_ok=0
        fail loss "cannot inject packet loss: $(head -n1 "$ART/netem.err"); $(head -n1 "$ART/nft.err")$(crash_note)"
      fi
    fi
    if ((loss_ok)); then
      backup_seen=0
      next_report=$(( t_on + 10000000000 ))
      while (( $(now_ns) < t_on + LOSS_S * 1000000000 )); do
        poll_status
        [[ $S_MODE == GONE ]] && break
        [[ $S_MODE == NOMINAL ]] || backup_seen=$((backup_seen + 1))
        if (( $(now_ns) >= next_report )); then
          say "  +$(secs "$t_on" "$(now_ns)") s under loss: watchdog $S_MODE ($S_REASON), depth $S_DEPTH m, autopilot seen $S_AP"
          next_report=$(( next_report + 10000000000 ))
        fi
      done
      if [[ $LOSS_KIND == nft ]]; then
        say "dropped: $($SUDO nsenter -t "$LOSS_NSPID" -n nft list table netdev dive_e2e_loss | grep -o 'packets [0-9]* bytes [0-9]*')"
      fi
      loss_off
      t_off=$(now_ns)
      say "loss removed after $(secs "$t_on" "$t_off") s; status samples not NOMINAL during the loss: $backup_seen"
      poll_status
      RESUME_NOTE=""
      [[ $S_MODE == NOMINAL ]] || recover_nominal "$t_off" 60
      note="$RESUME_NOTE"
      win=$(python3 "$CHECK" window "$ART/watch.jsonl" "$t_on" "$(now_ns)" "$TARGET_M" "$BAND")
      win_rc=$?
      after="$(started "$PLANT_ID") | $(started "$AP_ID") | $(started "$WD_ID")"
      say "depth during and after the loss: $win"
      if [[ $S_MODE != NOMINAL ]]; then
        fail loss "watchdog ends $S_MODE ($S_REASON), not NOMINAL$(crash_note)"
      elif ((win_rc != 0)) || ! depth_ok "$S_DEPTH"; then
        fail loss "depth left ${BAND} of target: $win; now $S_DEPTH m$(crash_note)"
      elif [[ $before != "$after" || $after == *running=false* ]]; then
        fail loss "a container restarted or stopped: before [$before] after [$after]$(crash_note)"
      else
        pass loss "${LOSS_PCT}% loss ($LOSS_USED) for ${LOSS_S} s: ends NOMINAL ($S_REASON)$note, non-NOMINAL samples $backup_seen; $win; no restarts"
      fi
    fi
  fi
fi

# ==================================================================================================== 7 down
step "7 down: compose down -v leaves nothing of project '$PROJECT'"
if [[ -n $WATCH_PID ]]; then kill "$WATCH_PID" 2>/dev/null; wait "$WATCH_PID" 2>/dev/null; WATCH_PID=""; fi
dc stop --timeout 10 >"$ART/stop.log" 2>&1
dc logs --no-color --timestamps >"$ART/compose.log" 2>&1
overruns=$(grep -h 'dive-plant: stopped after' "$ART/compose.log" | tail -n1 | sed 's/.*dive-plant: //')
[[ -n $overruns ]] && say "plant: $overruns"
if [[ -n $PLANT_ID ]]; then
  say "restarts by the policy (a service died on its own):" \
      "plant $(docker inspect -f '{{.RestartCount}}' "$PLANT_ID" 2>/dev/null)," \
      "autopilot $(docker inspect -f '{{.RestartCount}}' "$AP_ID" 2>/dev/null)," \
      "watchdog $(docker inspect -f '{{.RestartCount}}' "$WD_ID" 2>/dev/null)"
fi
errors=$(grep -E '\[(error|critical)\]' "$ART/compose.log" | grep -v 'e2e_cli' | head -n 5)
[[ -n $errors ]] && { say "errors logged by the services (first 5):"; sed 's/^/    /' <<<"$errors"; }
t=$(now_ns)
dc down -v --remove-orphans --timeout 10 >"$ART/down.log" 2>&1
down_rc=$?
DOWN_DONE=1
label="label=com.docker.compose.project=$PROJECT"
left_c=$(docker ps -aq --filter "$label" | wc -l)
left_n=$(docker network ls -q --filter "$label" | wc -l)
left_v=$(docker volume ls -q --filter "$label" | wc -l)
if ((down_rc == 0 && left_c == 0 && left_n == 0 && left_v == 0)); then
  pass down "down in $(secs "$t" "$(now_ns)") s; 0 containers, 0 networks, 0 volumes left"
else
  fail down "down exit $down_rc; left: $left_c containers, $left_n networks, $left_v volumes"
fi

# ==================================================================================================== summary
echo
say "summary (artifacts in $ART):"
for line in "${SUMMARY[@]}"; do echo "  $line"; done
echo "  total $(secs "$T0_NS" "$(now_ns)") s"
echo "e2e: $PASSED passed, $FAILED failed"
((FAILED == 0))
