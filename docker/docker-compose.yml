# Dive-plane autopilot stack: plant simulator, autopilot, watchdog, recorder, and an on-demand divectl.
#
#   docker-compose -f docker/docker-compose.yml up -d --build      # Debian's docker-compose 1.29
#   docker compose -f docker/docker-compose.yml up -d --build      # Compose v2, same file
#   docker-compose -f docker/docker-compose.yml run --rm cli depth 30 --wait
#
# Format "3.8" (+ profiles) is read by both docker-compose 1.29 and Compose v2 (v2 only warns that
# "version" is obsolete). Without a registry, build the base image first: tools/build-base-image.sh.
#
# DDS discovery: all services join the user-defined bridge network "dive". Cyclone DDS uses the container's
# eth0 and the default SPDP multicast discovery (239.255.0.1); a Docker bridge is a plain Linux bridge that
# floods multicast between its ports, so the containers discover each other without peer lists. Multicast
# does NOT cross hosts or overlay networks: there, list peers in config/cyclonedds.xml (<Peers>) instead.
# DIVE_DOMAIN must be equal for all services; change it (e.g. DIVE_DOMAIN=7 docker-compose up) to run two
# stacks side by side on the same bridge without cross-talk.

version: "3.8"

x-dive-service: &dive-service
  image: ${DIVE_IMAGE:-dive-autopilot:latest}
  build:
    context: ..
    dockerfile: docker/Dockerfile
    network: host            # builds reach the apt mirror through the host network
  init: true                 # tini as PID 1: forwards SIGTERM, reaps children
  networks:
    - dive
  volumes:
    - ../config:/etc/dive:ro
  environment:
    DIVE_DOMAIN: ${DIVE_DOMAIN:-0}
    DIVE_VEHICLE_ID: ${DIVE_VEHICLE_ID:-1}
    # ../config/cyclonedds.xml must exist (the mount hides the image's copy). Without it, fall back to the
    # image's default: DIVE_CYCLONEDDS_URI=file:///opt/dive/share/cyclonedds.default.xml
    CYCLONEDDS_URI: ${DIVE_CYCLONEDDS_URI:-file:///etc/dive/cyclonedds.xml}
  restart: unless-stopped
  stop_grace_period: 10s

# Placeholder healthcheck: true while the service process runs (pgrep from procps, installed in the image).
# Replace with e.g. `divectl status --once --quiet` once divectl has such a command.
x-healthcheck: &healthcheck
  interval: 10s
  timeout: 3s
  retries: 3
  start_period: 10s

services:
  plant:
    <<: *dive-service
    command: ["dive-plant", "--config", "/etc/dive"]
    healthcheck:
      <<: *healthcheck
      test: ["CMD", "pgrep", "-x", "dive-plant"]

  autopilot:
    <<: *dive-service
    command: ["dive-autopilot", "--config", "/etc/dive"]
    depends_on: [plant]
    healthcheck:
      <<: *healthcheck
      test: ["CMD", "pgrep", "-x", "dive-autopilot"]

  watchdog:
    <<: *dive-service
    command: ["dive-watchdog", "--config", "/etc/dive"]
    depends_on: [plant, autopilot]
    healthcheck:
      <<: *healthcheck
      test: ["CMD", "pgrep", "-x", "dive-watchdog"]

  recorder:
    <<: *dive-service
    command: ["dive-record", "--config", "/etc/dive"]
    working_dir: /var/lib/dive/runs
    volumes:
      - ../config:/etc/dive:ro
      - recordings:/var/lib/dive/runs
    healthcheck:
      <<: *healthcheck
      test: ["CMD", "pgrep", "-x", "dive-record"]

  # On demand only (profile "cli" keeps it out of `up`):  docker-compose run --rm cli depth 30 --wait
  cli:
    <<: *dive-service
    entrypoint: ["divectl"]
    command: ["--help"]
    profiles: ["cli"]
    restart: "no"
    healthcheck:
      disable: true

networks:
  dive:
    driver: bridge

volumes:
  recordings:
