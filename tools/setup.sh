#!/usr/bin/env bash
# Installs what is missing (Debian 12 packages), configures and builds aquafel into ./build.
# Usage: bash tools/setup.sh            (run as root, or with sudo available, on Debian 12)
# Environment: AQUAFEL_BUILD_DIR (default build), AQUAFEL_JOBS (default 2).
set -euo pipefail
if [ "${1:-}" = "--runtime" ]; then
  # Runtime libraries only (the container image's second stage).
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends libfastrtps2.9 fastdds-tools libspdlog1.10 libyaml-cpp0.7 libcholmod3 \
    libcairo2 libgps28 iproute2 >/dev/null
  rm -rf /var/lib/apt/lists/*
  exit 0
fi
cd "$(dirname "$0")/.."
packages=(build-essential cmake pkg-config libeigen3-dev libsuitesparse-dev libspdlog-dev
          libgtest-dev libfastrtps-dev fastddsgen fastdds-tools libcairo2-dev libyaml-cpp-dev
          nlohmann-json3-dev iproute2 nftables tcpdump libssl-dev openssl docker-compose libgps-dev gpsd gpsd-tools python3-gps)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
build="${AQUAFEL_BUILD_DIR:-build}"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j"${AQUAFEL_JOBS:-2}"
