#!/usr/bin/env bash
# Builds the Docker base image debian:bookworm-slim locally, for machines that cannot pull from a registry.
#
# docker/Dockerfile starts FROM debian:bookworm-slim. On a machine with a registry that image is pulled as
# usual and this script is not needed. Without a registry, this script makes an equivalent image:
#   1. If the image already exists locally: print that and exit 0 (idempotent; --force rebuilds it).
#   2. Install debootstrap with apt if it is missing.
#   3. Read the Debian mirror from the host's apt sources (/etc/apt/sources.list, sources.list.d/*.list
#      one-line format, sources.list.d/*.sources deb822 format) - the same mirror the host already uses.
#   4. debootstrap --variant=minbase bookworm into a temp dir under /var/tmp.
#   5. Point apt inside at that mirror (bookworm, plus bookworm-updates / bookworm-security when the host
#      uses them), trim it like the official slim image (no docs/man/locales, no apt caches or lists).
#   6. tar the rootfs into `docker import`, tag debian:bookworm-slim, delete the rootfs.
#
# Usage: tools/build-base-image.sh [--force]
# Environment overrides:
#   DIVE_BASE_IMAGE   image tag to produce             (default debian:bookworm-slim)
#   DIVE_SUITE        Debian suite                     (default bookworm)
#   DIVE_MIRROR       Debian mirror URL                (default: parsed from the host's apt sources)
#   DIVE_SECURITY_MIRROR  security mirror URL          (default: parsed; empty when the host has none)
#   TMPDIR            where the temp rootfs goes       (default /var/tmp)
set -euo pipefail

IMAGE="${DIVE_BASE_IMAGE:-debian:bookworm-slim}"
SUITE="${DIVE_SUITE:-bookworm}"
FORCE=0
for arg in "$@"; do
  case "$arg" in
    --force) FORCE=1 ;;
    -h|--help) sed -n '2,22p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "build-base-image: unknown argument: $arg" >&2; exit 2 ;;
  esac
done

log() { echo "build-base-image: $*"; }
die() { echo "build-base-image: ERROR: $*" >&2; exit 1; }

SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi

command -v docker >/dev/null || die "docker CLI not found"
docker info >/dev/null 2>&1 || die "cannot talk to the Docker daemon (running? permissions?)"

if [[ $FORCE -eq 0 ]] && docker image inspect "$IMAGE" >/dev/null 2>&1; then
  log "$IMAGE already present locally ($(docker image inspect -f '{{.Id}}' "$IMAGE" | cut -c1-19)), nothing to do (--force rebuilds)"
  exit 0
fi

start=$(date +%s)

# --- debootstrap ---------------------------------------------------------------------------------------
if ! command -v debootstrap >/dev/null && [[ ! -x /usr/sbin/debootstrap ]]; then
  log "installing debootstrap via apt"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends debootstrap
fi
DEBOOTSTRAP="$(command -v debootstrap || echo /usr/sbin/debootstrap)"

# --- mirror discovery ------------------------------------------------------------------------------------
# Prints "URI SUITE COMPONENTS..." for every enabled "deb" entry of the host's apt configuration.
host_apt_entries() {
  local f
  if [[ -f /etc/apt/sources.list ]]; then
    # one-line format: deb [options] uri suite comp...
    sed -e 's/#.*//' -e 's/\[[^]]*\]//' /etc/apt/sources.list | awk '$1 == "deb" && NF >= 3 { $1 = ""; print }'
  fi
  for f in /etc/apt/sources.list.d/*.list; do
    [[ -f $f ]] || continue
    sed -e 's/#.*//' -e 's/\[[^]]*\]//' "$f" | awk '$1 == "deb" && NF >= 3 { $1 = ""; print }'
  done
  for f in /etc/apt/sources.list.d/*.sources; do
    [[ -f $f ]] || continue
    # deb822: stanzas separated by blank lines; fields Types, URIs, Suites, Components, Enabled.
    awk '
      function flush(   nu, ns, u, s, us, ss) {
        if (types ~ /(^| )deb( |$)/ && tolower(enabled) != "no" && uris != "" && suites != "") {
          nu = split(uris, us, " "); ns = split(suites, ss, " ")
          for (u = 1; u <= nu; u++) for (s = 1; s <= ns; s++) print us[u], ss[s], comps
        }
        types = uris = suites = comps = ""; enabled = "yes"; last = ""
      }
      BEGIN { enabled = "yes" }
      /^[[:space:]]*#/ { next }
      /^[[:space:]]*$/ { flush(); next }
      /^[[:space:]]/ { # continuation line
        sub(/^[[:space:]]+/, "")
        if (last == "types") types = types " " $0
        else if (last == "uris") uris = uris " " $0
        else if (last == "suites") suites = suites " " $0
        else if (last == "components") comps = comps " " $0
        next
      }
      {
        key = tolower($0); sub(/:.*/, "", key)
        val = $0; sub(/^[^:]*:[[:space:]]*/, "", val); gsub(/[[:space:]]+/, " ", val); sub(/ $/, "", val)
        last = key
        if (key == "types") types = val
        else if (key == "uris") uris = val
        else if (key == "suites") suites = val
        else if (key == "components") comps = val
        else if (key == "enabled") enabled = val
      }
      END { flush() }
    ' "$f"
  done
}

entries="$(host_apt_entries | sed 's/^ *//' | sed 's|/ | |')"   # normalise "uri/ suite" -> "uri suite"
pick() { # $1 = suite -> "URI COMPONENTS..." of the first matching entry
  awk -v s="$1" '$2 == s { uri = $1; $1 = ""; $2 = ""; sub(/^ +/, ""); print uri, $0; exit }' <<<"$entries"
}
main_entry="$(pick "$SUITE")"
updates_entry="$(pick "$SUITE-updates")"
security_entry="$(pick "$SUITE-security")"

MIRROR="${DIVE_MIRROR:-${main_entry%% *}}"
[[ -n $MIRROR ]] || die "no 'deb <uri> $SUITE ...' entry in the host's apt sources; set DIVE_MIRROR=http://<mirror>/debian"
COMPONENTS="main"
if [[ -n $main_entry && $main_entry == *" "* ]]; then COMPONENTS="$(tr ' ' '\n' <<<"${main_entry#* }" | grep -v '^$' | paste -sd' ')"; fi
[[ -n $COMPONENTS ]] || COMPONENTS="main"
SECURITY_MIRROR="${DIVE_SECURITY_MIRROR-${security_entry%% *}}"

suites="$SUITE"
[[ -n $updates_entry ]] && suites="$suites $SUITE-updates"
log "host apt mirror: $MIRROR  suites: $suites  components: $COMPONENTS"
if [[ -n $SECURITY_MIRROR ]]; then log "host security mirror: $SECURITY_MIRROR  suite: $SUITE-security"; fi

# --- rootfs ----------------------------------------------------------------------------------------------
workdir="$(mktemp -d "${TMPDIR:-/var/tmp}/dive-base-image.XXXXXX")"
rootfs="$workdir/rootfs"
cleanup() {
  local m
  # debootstrap mounts /proc, /sys (and in containers /dev) inside the target; unmount before deleting.
  if [[ -d $rootfs ]]; then
    awk -v r="$rootfs" 'index($2, r) == 1 { print $2 }' /proc/mounts | sort -r | while read -r m; do
      $SUDO umount -l "$m" 2>/dev/null || true
    done
  fi
  $SUDO rm -rf --one-file-system "$workdir"
}
trap cleanup EXIT
log "rootfs in $rootfs"

include=""
if [[ $MIRROR == https:* || $SECURITY_MIRROR == https:* ]]; then include="--include=ca-certificates"; fi
keyring_opt=""
if [[ -f /usr/share/keyrings/debian-archive-keyring.gpg ]]; then keyring_opt="--keyring=/usr/share/keyrings/debian-archive-keyring.gpg"; fi

log "debootstrap --variant=minbase --components=${COMPONENTS// /,}${include:+ $include} $SUITE $rootfs $MIRROR"
t0=$(date +%s)
# shellcheck disable=SC2086
if ! $SUDO "$DEBOOTSTRAP" --variant=minbase --components="${COMPONENTS// /,}" $include $keyring_opt \
      "$SUITE" "$rootfs" "$MIRROR" >"$workdir/debootstrap.log" 2>&1; then
  tail -n 30 "$workdir/debootstrap.log" >&2
  [[ -f $rootfs/debootstrap/debootstrap.log ]] && tail -n 30 "$rootfs/debootstrap/debootstrap.log" >&2
  die "debootstrap failed"
fi
log "debootstrap done in $(( $(date +%s) - t0 ))s"

# apt sources inside the image: the same mirror as the host, in the deb822 file the official image uses.
$SUDO rm -f "$rootfs/etc/apt/sources.list"
{
  echo "Types: deb"
  echo "URIs: $MIRROR"
  echo "Suites: $suites"
  echo "Components: $COMPONENTS"
  echo "Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg"
  if [[ -n $SECURITY_MIRROR ]]; then
    echo
    echo "Types: deb"
    echo "URIs: $SECURITY_MIRROR"
    echo "Suites: $SUITE-security"
    echo "Components: $COMPONENTS"
    echo "Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg"
  fi
} | $SUDO tee "$rootfs/etc/apt/sources.list.d/debian.sources" >/dev/null
log "apt sources inside the image:"; sed 's/^/    /' "$rootfs/etc/apt/sources.list.d/debian.sources"

# Slim trimming, the same policy as the official debian:*-slim images (keeps copyright files).
$SUDO tee "$rootfs/etc/dpkg/dpkg.cfg.d/docker" >/dev/null <<'EOF'
# Drop docs, man pages and translations from packages installed later (as in the official slim image).
path-exclude /usr/share/doc/*
path-include /usr/share/doc/*/copyright
path-exclude /usr/share/man/*
path-exclude /usr/share/groff/*
path-exclude /usr/share/info/*
path-exclude /usr/share/lintian/*
path-exclude /usr/share/linda/*
path-exclude /usr/share/locale/*
path-include /usr/share/locale/locale.alias
EOF
$SUDO tee "$rootfs/etc/apt/apt.conf.d/docker-clean" >/dev/null <<'EOF'
DPkg::Post-Invoke { "rm -f /var/cache/apt/archives/*.deb /var/cache/apt/archives/partial/*.deb /var/cache/apt/*.bin || true"; };
APT::Update::Post-Invoke { "rm -f /var/cache/apt/archives/*.deb /var/cache/apt/archives/partial/*.deb /var/cache/apt/*.bin || true"; };
Dir::Cache::pkgcache "";
Dir::Cache::srcpkgcache "";
EOF
echo 'Acquire::Languages "none";' | $SUDO tee "$rootfs/etc/apt/apt.conf.d/docker-no-languages" >/dev/null
echo 'Acquire::GzipIndexes "true";' | $SUDO tee "$rootfs/etc/apt/apt.conf.d/docker-gzip-indexes" >/dev/null
printf 'APT::AutoRemove::SuggestsImportant "false";\n' | $SUDO tee "$rootfs/etc/apt/apt.conf.d/docker-autoremove-suggests" >/dev/null
# Keep apt from starting services while building images.
printf '#!/bin/sh\nexit 101\n' | $SUDO tee "$rootfs/usr/sbin/policy-rc.d" >/dev/null
$SUDO chmod 755 "$rootfs/usr/sbin/policy-rc.d"

log "cleaning apt caches, lists, docs, logs"
$SUDO chroot "$rootfs" apt-get clean
$SUDO find "$rootfs/usr/share/doc" -mindepth 1 -not -name copyright -not -type d -delete 2>/dev/null || true
$SUDO find "$rootfs/usr/share/doc" -mindepth 1 -type d -empty -delete 2>/dev/null || true
$SUDO rm -rf "$rootfs"/usr/share/man/* "$rootfs"/usr/share/info/* "$rootfs"/usr/share/groff/* \
  "$rootfs"/usr/share/lintian/* "$rootfs"/usr/share/linda/*
$SUDO find "$rootfs/usr/share/locale" -mindepth 1 -maxdepth 1 -not -name locale.alias -exec rm -rf {} + 2>/dev/null || true
$SUDO rm -rf "$rootfs"/var/lib/apt/lists/* "$rootfs"/var/cache/apt/* "$rootfs"/var/cache/debconf/*-old \
  "$rootfs"/var/lib/dpkg/*-old "$rootfs"/var/log/* "$rootfs"/tmp/* "$rootfs"/var/tmp/* "$rootfs"/debootstrap
$SUDO mkdir -p "$rootfs/var/lib/apt/lists/partial" "$rootfs/var/cache/apt/archives/partial"
# Docker provides these at run time.
$SUDO rm -f "$rootfs/etc/hostname" "$rootfs/etc/machine-id"
: | $SUDO tee "$rootfs/etc/resolv.conf" >/dev/null

# --- import ----------------------------------------------------------------------------------------------
log "importing rootfs ($($SUDO du -sh --one-file-system "$rootfs" | cut -f1)) as $IMAGE"
$SUDO tar --numeric-owner --one-file-system -C "$rootfs" --exclude='./dev/*' --exclude='./proc/*' --exclude='./sys/*' -c . |
  docker import \
    --change 'ENV PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin' \
    --change 'CMD ["bash"]' \
    --change "LABEL org.opencontainers.image.description=\"Local debootstrap build of $SUITE minbase (tools/build-base-image.sh), mirror $MIRROR\"" \
    --message "tools/build-base-image.sh: debootstrap --variant=minbase $SUITE $MIRROR" \
    - "$IMAGE" >/dev/null

log "smoke test: apt inside the image"
docker run --rm "$IMAGE" sh -c '. /etc/os-release && echo "    $PRETTY_NAME, apt $(apt-get --version | head -n1 | cut -d" " -f2)"'

log "built $IMAGE ($(docker image inspect -f '{{.Size}}' "$IMAGE" | awk '{ printf "%.1f MB", $1 / 1e6 }')) in $(( $(date +%s) - start ))s"
