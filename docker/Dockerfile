# Dive-plane autopilot services image: multi-stage build on debian:bookworm-slim.
#
#   docker build --network host -f docker/Dockerfile -t dive-autopilot:latest .     (from the repo root)
#
# Without a container registry, create the base image first: tools/build-base-image.sh (debootstrap + import).
# Works with both the legacy builder and BuildKit; no BuildKit-only features are used (and deliberately no
# "# syntax=" line: BuildKit would try to pull the dockerfile frontend image from a registry).

# ---------------------------------------------------------------------------------------------------------
# Build stage: compilers + -dev packages, configure/build the release preset, stage binaries in /opt/dive.
# ---------------------------------------------------------------------------------------------------------
FROM debian:bookworm-slim AS build
SHELL ["/bin/bash", "-o", "pipefail", "-c"]
ENV DEBIAN_FRONTEND=noninteractive

# The build subset of tools/install-deps.sh (keep in sync): no tests/bench/plots/docker tooling in the image.
# Extra packages: docker build --build-arg EXTRA_BUILD_PACKAGES="libfoo-dev" ...
ARG EXTRA_BUILD_PACKAGES=""
RUN apt-get update -qq \
 && apt-get install -y -qq --no-install-recommends \
      build-essential cmake ninja-build pkg-config git ca-certificates \
      cyclonedds-dev cyclonedds-tools libcycloneddsidl0 \
      libeigen3-dev libspdlog-dev libfmt-dev libcli11-dev libyaml-cpp-dev nlohmann-json3-dev \
      libssl-dev \
      ${EXTRA_BUILD_PACKAGES} \
 && rm -rf /var/lib/apt/lists/*

WORKDIR /src
# Only what the CMake build reads: copying "." would also drag in tests, docs and tools, and a host build/ tree
# (whose CMakeCache.txt breaks configure here) wherever .dockerignore does not exclude it. Add new top-level
# source dirs to this list.
COPY CMakeLists.txt CMakePresets.json ./
COPY common/ common/
COPY idl/ idl/
COPY services/ services/

ARG DIVE_CMAKE_ARGS=""
# --version's git revision: the context has no .git (.dockerignore), so whatever builds the image passes
# it in (docker-compose.yml from DIVE_GIT_REVISION; by hand:
#   docker build --build-arg DIVE_GIT_REVISION="$(git describe --always --dirty --abbrev=12 --exclude='*')" ...).
# Empty: the binaries say "(git unknown)". A new revision rebuilds the C++: it is compiled into every binary.
ARG DIVE_GIT_REVISION=""
RUN cmake --preset default -DDIVE_BUILD_TESTS=OFF -DDIVE_BUILD_BENCH=OFF -DDIVE_GIT_REVISION="${DIVE_GIT_REVISION}" \
          ${DIVE_CMAKE_ARGS} \
 && cmake --build --preset default

# Not read by the compile: copied after it, so editing config/ or docker/ does not rebuild the C++.
COPY config/ config/
COPY docker/cyclonedds.xml docker/cyclonedds.xml

# Stage: every built service binary that exists (dive-plant, dive-autopilot, dive-watchdog, divectl,
# dive-record, dive-soak, dive-sim, ...), project shared libs if any, config, and the list of Debian
# runtime packages the binaries actually link against (ldd -> dpkg -S), consumed by the runtime stage.
ARG DIVE_STRIP=1
RUN set -eu; \
    mkdir -p /opt/dive/bin /opt/dive/lib /opt/dive/share /opt/dive/etc; \
    mapfile -t bins < <(find build/default -type f -executable \( -name 'dive-*' -o -name divectl \) \
                          -not -path '*/CMakeFiles/*' | sort); \
    if ((${#bins[@]} == 0)); then echo "no service binaries found under build/default" >&2; exit 1; fi; \
    for b in "${bins[@]}"; do echo "install: $b"; install -m 0755 "$b" /opt/dive/bin/; done; \
    if [[ $DIVE_STRIP == 1 ]]; then strip --strip-unneeded /opt/dive/bin/*; fi; \
    : > /tmp/pkgs; \
    for b in /opt/dive/bin/*; do \
      if ldd "$b" | grep -q 'not found'; then ldd "$b" >&2; echo "unresolved libraries in $b" >&2; exit 1; fi; \
      ldd "$b" | awk '$2 == "=>" && $3 ~ /^\// { print $3 }' | while read -r lib; do \
        case "$lib" in \
          /src/*) cp -L "$lib" /opt/dive/lib/; continue ;; \
        esac; \
        alt="$lib"; case "$lib" in /usr/*) alt="${lib#/usr}" ;; *) alt="/usr$lib" ;; esac; \
        pkg="$( (dpkg -S "$lib" || dpkg -S "$alt" || dpkg -S "$(readlink -f "$lib")") 2>/dev/null | head -n1 || true)"; \
        if [[ -z $pkg ]]; then echo "no package owns $lib" >&2; exit 1; fi; \
        echo "${pkg%%[:,]*}" >> /tmp/pkgs; \
      done; \
    done; \
    sort -u /tmp/pkgs > /opt/dive/share/runtime-packages.txt; \
    echo "runtime packages:"; sed 's/^/  /' /opt/dive/share/runtime-packages.txt; \
    cp -a config/. /opt/dive/etc/; \
    cp docker/cyclonedds.xml /opt/dive/share/cyclonedds.default.xml; \
    if [[ ! -f /opt/dive/etc/cyclonedds.xml ]]; then \
      echo "config/cyclonedds.xml missing, using docker/cyclonedds.xml"; cp docker/cyclonedds.xml /opt/dive/etc/; \
    fi

# ---------------------------------------------------------------------------------------------------------
# Runtime stage: only the shared libraries found above, procps (healthchecks), optional Cyclone tools.
# ---------------------------------------------------------------------------------------------------------
FROM debian:bookworm-slim AS runtime
SHELL ["/bin/bash", "-o", "pipefail", "-c"]
ENV DEBIAN_FRONTEND=noninteractive

# openssl: tools/dive-keystore (the compose service `keystore` makes the DDS Security credentials with it;
# the services need only libcrypto, found by ldd above). The security plugins Cyclone dlopens
# (libdds_security_{auth,ac,crypto}.so) ship in libddsc0debian, which ldd finds as the owner of libddsc.
# cyclonedds-tools (~0.5 MB: ddsperf, idlc) helps debug discovery: `ddsperf pong` in one container and
# `ddsperf -D 5 ping` in another on the same network print round-trip times once they discover each other.
ARG WITH_DDS_TOOLS=1
COPY --from=build /opt/dive/share/runtime-packages.txt /tmp/runtime-packages.txt
RUN apt-get update -qq \
 && apt-get install -y -qq --no-install-recommends \
      $(cat /tmp/runtime-packages.txt) procps openssl \
      $( [[ $WITH_DDS_TOOLS == 1 ]] && echo cyclonedds-tools ) \
 && rm -rf /var/lib/apt/lists/* /tmp/runtime-packages.txt

RUN groupadd --gid 10001 dive \
 && useradd --uid 10001 --gid dive --no-log-init --home-dir /var/lib/dive --create-home --shell /usr/sbin/nologin dive \
 && install -d -o dive -g dive /var/lib/dive/runs \
 && install -d -o dive -g dive -m 0755 /var/lib/dive/keystore /var/lib/dive/keystore/enclaves \
      /var/lib/dive/keystore/enclaves/plant /var/lib/dive/keystore/enclaves/autopilot \
      /var/lib/dive/keystore/enclaves/watchdog /var/lib/dive/keystore/enclaves/recorder \
      /var/lib/dive/keystore/enclaves/operator
# /var/lib/dive/runs: recorder output (named volume in compose). /var/lib/dive/keystore and its enclave
# directories: the keystore volumes' mount points; an empty named volume takes the owner of the image's
# directory it is mounted on, so user dive can write the credentials and read them back.

COPY --from=build /opt/dive/bin/ /opt/dive/bin/
COPY --from=build /opt/dive/lib/ /opt/dive/lib/
COPY --from=build /opt/dive/share/ /opt/dive/share/
COPY --from=build /opt/dive/etc/ /etc/dive/
# bash + openssl only: copied from the context, nothing to build.
COPY tools/dive-keystore /opt/dive/bin/dive-keystore

ENV PATH=/opt/dive/bin:/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
    LD_LIBRARY_PATH=/opt/dive/lib \
    CYCLONEDDS_URI=file:///etc/dive/cyclonedds.xml \
    DIVE_DOMAIN=0 \
    DIVE_VEHICLE_ID=1

USER dive
WORKDIR /var/lib/dive
CMD ["divectl", "--help"]
