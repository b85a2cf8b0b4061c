#!/usr/bin/env bash
# Installs what is missing (Debian 12 packages), configures and builds aquafel into ./build.
# Usage: bash tools/setup.sh            (run as root, or with sudo available, on Debian 12)
# Environment: AQUAFEL_BUILD_DIR (default build), AQUAFEL_JOBS (default 2).
set -euo pipefail
# Runtime libraries of the role executables (the container image; tools/containers.sh includes
# them in its debootstrap base and checks with ldd inside the image that nothing is missing).
runtime_packages=(libfastrtps2.9 libspdlog1.10 libyaml-cpp0.7 libcholmod3 libcairo2 libgps28 zlib1g libgdal32)
if [ "${1:-}" = "--runtime-packages" ]; then
  echo "${runtime_packages[*]}"
  exit 0
fi
if [ "${1:-}" = "--runtime" ]; then
  # Inside an image: install the runtime libraries the base lacks (none on the debootstrap base,
  # so that build needs no network; plain debian:12 gets them from its Debian mirror).
  missing=()
  for p in "${runtime_packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  ((${#missing[@]})) || exit 0
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  rm -rf /var/lib/apt/lists/*
  exit 0
fi
cd "$(dirname "$0")/.."
packages=(build-essential cmake pkg-config libeigen3-dev libsuitesparse-dev libspdlog-dev
          libgtest-dev libfastrtps-dev fastddsgen fastdds-tools libcairo2-dev libyaml-cpp-dev
          nlohmann-json3-dev zlib1g-dev libcli11-dev libgdal-dev gdal-bin libboost-math-dev iproute2 nftables tcpdump libssl-dev openssl docker-compose docker.io debootstrap libgps-dev gpsd gpsd-tools python3-gps)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  # docker.io's own engine is not started by the install (tools/containers.sh runs a private
  # one): a policy-rc.d that denies starts, for the length of the install, where none exists.
  policy=""
  if [ ! -e /usr/sbin/policy-rc.d ]; then
    policy=/usr/sbin/policy-rc.d
    printf '#!/bin/sh\n# tools/setup.sh: no service starts while it installs\nexit 101\n' | $SUDO tee "$policy" >/dev/null
    $SUDO chmod 0755 "$policy"
  fi
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null ||
    { [ -z "$policy" ] || $SUDO rm -f "$policy"; exit 1; }
  [ -z "$policy" ] || $SUDO rm -f "$policy"
fi
build="${AQUAFEL_BUILD_DIR:-build}"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j"${AQUAFEL_JOBS:-2}"
