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
# Environment (shell or docker/.env): DIVE_DOMAIN (0), DIVE_VEHICLE_ID (1), DIVE_TIME_MULTIPLIER (1: the
# plant in real time; 5 runs the simulation 5x faster than the wall clock), DIVE_LOG_LEVEL (info),
# DIVE_IMAGE (dive-autopilot:latest), DIVE_CONFIG_DIR (../config, relative to this file: mounted on /etc/dive),
# DIVE_CYCLONEDDS_URI (see below).

version: "3.8"

x-dive-service: &dive-service
  image: ${DIVE_IMAGE:-dive-autopilot:latest}
  build:
    context: ..
    dockerfile: docker/Dockerfile
    network: host            # builds reach the apt mirror through the host network
  init: true                 # tini as PID 1: forwards SIGTERM, reaps children; exits when the service does
  networks:
    - dive
  volumes:
    - ${DIVE_CONFIG_DIR:-../config}:/etc/dive:ro
    - ./cyclonedds.compose.xml:/etc/dive-compose/cyclonedds.xml:ro
  environment:
    DIVE_DOMAIN: ${DIVE_DOMAIN:-0}
    DIVE_VEHICLE_ID: ${DIVE_VEHICLE_ID:-1}
    DIVE_CONFIG: /etc/dive   # every program's --config default; divectl's is "config", relative to its cwd
    DIVE_LOG_LEVEL: ${DIVE_LOG_LEVEL:-info}
    # config/cyclonedds.xml, then docker/cyclonedds.compose.xml on top: unicast discovery by service name, so a
    # container whose network is cut and restored (new interface) is found again; see that file. The first must
    # exist (the mount hides the image's copy). Without it, use the image's default:
    # DIVE_CYCLONEDDS_URI=file:///opt/dive/share/cyclonedds.default.xml,file:///etc/dive-compose/cyclonedds.xml
    CYCLONEDDS_URI: ${DIVE_CYCLONEDDS_URI:-file:///etc/dive/cyclonedds.xml,file:///etc/dive-compose/cyclonedds.xml}
  restart: unless-stopped
  stop_grace_period: 10s

# Healthy only while the service process exists and is runnable: `pgrep -r R,S,D` ignores a stopped (T,
# SIGSTOP) or zombie (Z) process. The process is PID 1's only child; when it exits, tini exits and so does
# the container. The restart policy brings a crashed service back (not one stopped with `docker stop`/`kill`).
x-healthcheck: &healthcheck
  interval: 3s
  timeout: 2s
  retries: 2
  start_period: 5s

services:
  plant:
    <<: *dive-service
    command: ["dive-plant", "--config", "/etc/dive", "--mode", "realtime",
              "--time-multiplier", "${DIVE_TIME_MULTIPLIER:-1}"]
    healthcheck:
      <<: *healthcheck
      test: ["CMD", "pgrep", "-x", "-r", "R,S,D", "dive-plant"]

  autopilot:
    <<: *dive-service
    command: ["dive-autopilot", "--config", "/etc/dive"]
    depends_on: [plant]
    healthcheck:
      <<: *healthcheck
      test: ["CMD", "pgrep", "-x", "-r", "R,S,D", "dive-autopilot"]

  watchdog:
    <<: *dive-service
    command: ["dive-watchdog", "--config", "/etc/dive"]
    depends_on: [plant, autopilot]
    healthcheck:
      <<: *healthcheck
      test: ["CMD", "pgrep", "-x", "-r", "R,S,D", "dive-watchdog"]

  # dive-record: CSV of every topic into the volume "recordings". Opt-in (profile), so a plain `up` and the e2e
  # test run without it:  docker-compose -p dive -f docker/docker-compose.yml --profile recorder up -d
  recorder:
    <<: *dive-service
    command: ["dive-record", "--config", "/etc/dive", "--out", "/var/lib/dive/runs"]
    profiles: ["recorder"]
    working_dir: /var/lib/dive/runs
    volumes:
      - ${DIVE_CONFIG_DIR:-../config}:/etc/dive:ro
      - ./cyclonedds.compose.xml:/etc/dive-compose/cyclonedds.xml:ro
      - recordings:/var/lib/dive/runs
    healthcheck:
      <<: *healthcheck
      test: ["CMD", "pgrep", "-x", "-r", "R,S,D", "dive-record"]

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
    healthcheck:
      disable: true

networks:
  dive:
    driver: bridge

volumes:
  recordings:
