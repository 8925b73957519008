# Dive-plane autopilot stack: plant emulator, L1 autopilot, watchdog, and an on-demand divectl.
#
#   docker-compose -p dive -f docker/docker-compose.yml up -d --build     # Debian's docker-compose 1.29
#   docker compose -p dive -f docker/docker-compose.yml up -d --build     # Compose v2, same file
#   docker-compose -p dive -f docker/docker-compose.yml run --rm cli depth 10 --unit ft --wait
#   docker-compose -p dive -f docker/docker-compose.yml down -v
#
# `-p dive` fixes the project name (containers dive_<service>_1 with 1.29, dive-<service>-1 with v2;
# network dive_dive), so `down` always finds what `up` made. Without it the project is named after this
# directory ("docker"). tools/e2e-compose.sh uses its own fixed name, dive-e2e.
#
# Format "3.8" (+ profiles) is read by both docker-compose 1.29 and Compose v2 (v2 only warns that
# "version" is obsolete). Without a registry, build the base image first: tools/build-base-image.sh.
#
# DDS discovery: all services join the user-defined bridge network "dive" and find each other by UNICAST to
# their service names (docker/cyclonedds.compose.xml on top of config/cyclonedds.xml: no multicast, Peers
# plant/autopilot/watchdog resolved by Docker's DNS). Multicast SPDP would work on the bridge, but a container
# whose network is cut and restored comes back on a new interface and Cyclone DDS 0.10 then never hears or
# sends multicast again; see that file. Across hosts, list the hosts as Peers instead.
# DIVE_DOMAIN must be equal for all services.
#
# DDS Security is on (issue 10, docs/security.md). The one-shot service `keystore` runs `dive-keystore init` on
# every `up`: the first time it makes the CAs, governance and enclaves in the volumes below, later it leaves
# them as they are. The other services start only after it succeeded (service_completed_successfully). The
# CA keys live in the volume keystore-ca, which only `keystore` mounts; each service mounts only its own
# enclave volume, read-only, and gets DIVE_KEYSTORE / DIVE_ENCLAVE. Rotate an identity:
#   docker-compose -p dive -f docker/docker-compose.yml run --rm keystore rotate /var/lib/dive/keystore plant
#   docker-compose -p dive -f docker/docker-compose.yml restart plant
# New credentials from scratch: `down -v` (also deletes recordings) or `run --rm keystore init --force ...`.
#
# Environment (shell or docker/.env): DIVE_DOMAIN (0), DIVE_VEHICLE_ID (1), DIVE_TIME_MULTIPLIER (1: the
# plant in real time; 5 runs the simulation 5x faster than the wall clock), DIVE_LOG_LEVEL (info),
# DIVE_IMAGE (dive-autopilot:latest), DIVE_CONFIG_DIR (../config, relative to this file: mounted on /etc/dive),
# DIVE_CYCLONEDDS_URI (see below), DIVE_REALTIME (0; real-time mode, with docker/docker-compose.realtime.yml).

version: "3.8"

x-dive-build: &dive-build
  context: ..
  dockerfile: docker/Dockerfile
  network: host              # builds reach the apt mirror through the host network
  args:
    # --version's git revision (the build context has no .git); empty: "(git unknown)".
    # DIVE_GIT_REVISION=$(git describe --always --dirty --abbrev=12 --exclude='*') docker-compose ... build
    DIVE_GIT_REVISION: ${DIVE_GIT_REVISION:-}

# Where the keystore is inside every container; each enclave directory below it is its own volume.
x-keystore-env: &keystore-env
  DIVE_KEYSTORE: /var/lib/dive/keystore

x-dive-service: &dive-service
  image: ${DIVE_IMAGE:-dive-autopilot:latest}
  build: *dive-build
  init: true                 # tini as PID 1: forwards SIGTERM, reaps children; exits when the service does
  networks:
    - dive
  # volumes: per service (config, compose DDS config, its own enclave): YAML merge keys do not merge lists.
  environment: &dive-env
    DIVE_DOMAIN: ${DIVE_DOMAIN:-0}
    DIVE_VEHICLE_ID: ${DIVE_VEHICLE_ID:-1}
    # A fleet: DIVE_VEHICLES=sub1..sub50 docker-compose up  -- plant, autopilot and watchdog each serve every
    # vehicle listed (one keyed instance each, docs/fleet.md); divectl --vehicle sub7 ... addresses one and
    # divectl watch --fleet shows them all. Empty = the one vehicle DIVE_VEHICLE_ID.
    DIVE_VEHICLES: ${DIVE_VEHICLES:-}
    DIVE_CONFIG: /etc/dive   # every program's --config default; divectl's is "config", relative to its cwd
    DIVE_LOG_LEVEL: ${DIVE_LOG_LEVEL:-info}
    DIVE_HEARTBEAT_FILE: /tmp/dive-heartbeat   # renewed by the service loop; read by the healthcheck
    # Real-time mode (docs/realtime.md): off unless docker/docker-compose.realtime.yml is layered on, which grants
    # what it needs. DIVE_REALTIME=1 with this file alone is refused by plant, autopilot and watchdog: exit 2,
    # "realtime mode needs CAP_SYS_NICE (docker: cap_add SYS_NICE, ulimit rtprio) ..." in their logs.
    DIVE_REALTIME: ${DIVE_REALTIME:-0}
    # A bad or expired credential: the service says which file and why, leaves that in its heartbeat file and
    # waits, so the container stays up and unhealthy with the reason (docker ps; docker inspect shows it)
    # instead of being restarted forever by the policy below. Renew (docs/security.md), then restart it.
    DIVE_HOLD_ON_CREDENTIAL_ERROR: "1"
    # config/cyclonedds.xml, then docker/cyclonedds.compose.xml on top: unicast discovery by service name, so a
    # container whose network is cut and restored (new interface) is found again; see that file. The first must
    # exist (the mount hides the image's copy). Without it, use the image's default:
    # DIVE_CYCLONEDDS_URI=file:///opt/dive/share/cyclonedds.default.xml,file:///etc/dive-compose/cyclonedds.xml
    CYCLONEDDS_URI: ${DIVE_CYCLONEDDS_URI:-file:///etc/dive/cyclonedds.xml,file:///etc/dive-compose/cyclonedds.xml}
    <<: *keystore-env
  depends_on:
    keystore:
      condition: service_completed_successfully
  restart: unless-stopped
  stop_grace_period: 10s

# Healthy only while the service loop works: each service rewrites its heartbeat file (DIVE_HEARTBEAT_FILE,
# common/node/heartbeat.hpp) at most every 250 ms, and only after doing its job (the plant after a successful
# state write, the recorder after recording samples, autopilot and watchdog after answering a state), so a
# frozen (SIGSTOP, `docker pause`), deadlocked or state-blind service goes stale and `dive-health` (exit 1 when
# the last beat is older than --max-age-s) reports it, where `pgrep` saw only a process. 2 s = 8 beat
# intervals, well above a loaded machine's scheduling jitter; with interval 3 s and 2 retries a dead loop shows
# unhealthy within about 8 s. /tmp is the container's own. The process is PID 1's only child; when it exits,
# tini exits and so does the container. The restart policy brings a crashed service back (not one stopped
# with `docker stop`/`kill`).
x-healthcheck: &healthcheck
  interval: 3s
  timeout: 2s
  retries: 2
  start_period: 10s          # DDS discovery and the first state: a heartbeat exists only after them
  test: ["CMD", "dive-health", "/tmp/dive-heartbeat", "--max-age-s", "2"]

services:
  # One-shot: credentials into the keystore volumes if they hold none yet (dive-keystore init is a no-op on an
  # existing keystore), then exits 0. Runs as the image's user dive, so the services (same uid) can read the
  # keys (mode 600). No network: it talks to nobody.
  keystore:
    image: ${DIVE_IMAGE:-dive-autopilot:latest}
    build: *dive-build
    entrypoint: ["dive-keystore"]
    command: ["init", "/var/lib/dive/keystore"]
    network_mode: none
    restart: "no"
    volumes:
      - keystore-ca:/var/lib/dive/keystore
      - keystore-plant:/var/lib/dive/keystore/enclaves/plant
      - keystore-autopilot:/var/lib/dive/keystore/enclaves/autopilot
      - keystore-watchdog:/var/lib/dive/keystore/enclaves/watchdog
      - keystore-recorder:/var/lib/dive/keystore/enclaves/recorder
      - keystore-operator:/var/lib/dive/keystore/enclaves/operator

  plant:
    <<: *dive-service
    command: ["dive-plant", "--config", "/etc/dive", "--mode", "realtime",
              "--time-multiplier", "${DIVE_TIME_MULTIPLIER:-1}"]
    environment:
      <<: *dive-env
      DIVE_ENCLAVE: plant
    volumes:
      - ${DIVE_CONFIG_DIR:-../config}:/etc/dive:ro
      - ./cyclonedds.compose.xml:/etc/dive-compose/cyclonedds.xml:ro
      - keystore-plant:/var/lib/dive/keystore/enclaves/plant:ro
    healthcheck: *healthcheck

  autopilot:
    <<: *dive-service
    command: ["dive-autopilot", "--config", "/etc/dive"]
    environment:
      <<: *dive-env
      DIVE_ENCLAVE: autopilot
    volumes:
      - ${DIVE_CONFIG_DIR:-../config}:/etc/dive:ro
      - ./cyclonedds.compose.xml:/etc/dive-compose/cyclonedds.xml:ro
      - keystore-autopilot:/var/lib/dive/keystore/enclaves/autopilot:ro
    depends_on:
      keystore:
        condition: service_completed_successfully
      plant:
        condition: service_started
    healthcheck: *healthcheck

  watchdog:
    <<: *dive-service
    command: ["dive-watchdog", "--config", "/etc/dive"]
    environment:
      <<: *dive-env
      DIVE_ENCLAVE: watchdog
    volumes:
      - ${DIVE_CONFIG_DIR:-../config}:/etc/dive:ro
      - ./cyclonedds.compose.xml:/etc/dive-compose/cyclonedds.xml:ro
      - keystore-watchdog:/var/lib/dive/keystore/enclaves/watchdog:ro
    depends_on:
      keystore:
        condition: service_completed_successfully
      plant:
        condition: service_started
      autopilot:
        condition: service_started
    healthcheck: *healthcheck

  # dive-record: CSV of every topic into the volume "recordings". Opt-in (profile), so a plain `up` and the e2e
  # test run without it:  docker-compose -p dive -f docker/docker-compose.yml --profile recorder up -d
  recorder:
    <<: *dive-service
    command: ["dive-record", "--config", "/etc/dive", "--out", "/var/lib/dive/runs"]
    profiles: ["recorder"]
    working_dir: /var/lib/dive/runs
    environment:
      <<: *dive-env
      DIVE_ENCLAVE: recorder
    volumes:
      - ${DIVE_CONFIG_DIR:-../config}:/etc/dive:ro
      - ./cyclonedds.compose.xml:/etc/dive-compose/cyclonedds.xml:ro
      - keystore-recorder:/var/lib/dive/keystore/enclaves/recorder:ro
      - recordings:/var/lib/dive/runs
    healthcheck: *healthcheck

  # On demand only (profile "cli" keeps it out of `up`):  docker-compose run --rm cli depth 30 --wait
  cli:
    <<: *dive-service
    entrypoint: ["divectl"]
    command: ["--help"]
    profiles: ["cli"]
    restart: "no"
    environment:
      DIVE_DOMAIN: ${DIVE_DOMAIN:-0}
      DIVE_VEHICLE_ID: ${DIVE_VEHICLE_ID:-1}
      DIVE_CONFIG: /etc/dive
      DIVE_LOG_LEVEL: ${DIVE_CLI_LOG_LEVEL:-warn}
      CYCLONEDDS_URI: ${DIVE_CYCLONEDDS_URI:-file:///etc/dive/cyclonedds.xml,file:///etc/dive-compose/cyclonedds.xml}
      <<: *keystore-env
      DIVE_ENCLAVE: operator     # divectl's identity: may write depth references and operator requests
    volumes:
      - ${DIVE_CONFIG_DIR:-../config}:/etc/dive:ro
      - ./cyclonedds.compose.xml:/etc/dive-compose/cyclonedds.xml:ro
      - keystore-operator:/var/lib/dive/keystore/enclaves/operator:ro
    healthcheck:
      disable: true

networks:
  dive:
    driver: bridge

volumes:
  recordings:
  # DDS Security credentials (see the top of this file): the CAs' keys and public documents, and one
  # volume per enclave so that each container sees only its own identity.
  keystore-ca:
  keystore-plant:
  keystore-autopilot:
  keystore-watchdog:
  keystore-recorder:
  keystore-operator:
