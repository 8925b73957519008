# Real-time mode for plant, watchdog and autopilot (issue 12, docs/realtime.md): layered on the stack,
#
#   docker-compose -p dive -f docker/docker-compose.yml -f docker/docker-compose.realtime.yml up -d
#
# each of them runs its loop thread SCHED_FIFO at services.yaml realtime.<service>.priority with its memory
# locked. The services run as the image's user dive (not root), so what lets them is the two limits: an rtprio
# limit at or above the priority (SCHED_FIFO without privilege up to it) and an unlimited memlock (mlockall).
# cap_add grants the same to a root user (--user 0, or an image without USER): CAP_SYS_NICE for SCHED_FIFO,
# CAP_IPC_LOCK for mlockall. With cgroup v1 and RT group scheduling the container also needs RT time
# (docker run --cpu-rt-runtime); cgroup v2 hosts (Debian 12) do not. Without this file, DIVE_REALTIME=1 is
# refused: the service exits 2 naming what is missing, and is not left running without real time.
version: "3.8"

x-realtime: &realtime
  cap_add: [SYS_NICE, IPC_LOCK]
  ulimits:
    rtprio: 99               # >= every services.yaml realtime.*.priority (at most 99)
    memlock: -1              # unlimited: mlockall(MCL_CURRENT | MCL_FUTURE) locks the whole process

services:
  plant:
    <<: *realtime
    environment:
      DIVE_REALTIME: "1"
  watchdog:
    <<: *realtime
    environment:
      DIVE_REALTIME: "1"
  autopilot:
    <<: *realtime
    environment:
      DIVE_REALTIME: "1"
