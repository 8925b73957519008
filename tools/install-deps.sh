#!/usr/bin/env bash
# Installs every Debian package the project needs (build, test, bench, plots, docker base image).
# Idempotent: packages already present are skipped, apt is not touched when nothing is missing.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  cyclonedds-dev cyclonedds-tools libcycloneddsidl0
  libeigen3-dev libspdlog-dev libfmt-dev libcli11-dev libyaml-cpp-dev nlohmann-json3-dev
  libssl-dev openssl
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  python3 python3-matplotlib python3-numpy python3-yaml python3-pytest
  python3-venv  # the foreign-client tests make their own venvs (Debian's python3 needs it for -m venv)
  python3-dev  # Python.h: tests/security/foreign_client_test.py builds cyclonedds-python 0.10.2 from its sdist
  debootstrap iproute2 procps
  rt-tests  # cyclictest: the machine's own wake-up latency beside the fleet test (tests/fleet)
)

missing=()
for pkg in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$pkg")
  fi
done

if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
