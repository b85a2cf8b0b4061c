#!/usr/bin/env bash
# Container images without a registry, and a private Docker engine to run them (issue 14).
#
#   tools/containers.sh dockerd-start   start the private engine (prints its DOCKER_HOST)
#   tools/containers.sh dockerd-stop    stop it by the PID it recorded, remove what it left
#   tools/containers.sh leaks           "L M": packets sent out of the network, IPv4 multicast heard
#   tools/containers.sh base            the base image local/debian:bookworm only (cached)
#   tools/containers.sh image [BUILD]   base + project image in that engine, cached (prints the name)
#
# The private engine: /usr/sbin/dockerd with its own data root (AQUAFEL_DOCKER_ROOT, default
# /var/lib/aquafel-docker: images survive a fresh clone, so they are the cache), its own exec root
# and socket (AQUAFEL_DOCKER_RUN, default /run/aquafel-docker), no default bridge, no iptables
# rules, no IP forwarding, no masquerade, an address pool of one private /24 (172.28.0.0/24, the
# compose network's) and a proxy that points nowhere, so a registry pull fails on the spot.
#
# The base image local/debian:bookworm is `debootstrap --variant=minbase bookworm` from the
# host's own Debian mirror with the runtime libraries included (setup.sh --runtime-packages) and
# `docker import`ed; it is rebuilt when that package list or the mirror changes (its rootfs tar
# is kept in AQUAFEL_CACHE, default /var/cache/aquafel); a new image must resolve every shared
# library of the binaries (ldd inside it, with no network). The project image local/aquafel:<hash>
# (docker/Dockerfile, BASE=local/debian:bookworm) copies in the binaries of BUILD (default build,
# from tools/setup.sh), installed with DESTDIR; <hash> is the installed tree's and the base's, so
# the image is rebuilt exactly when the binaries change. Needs root.
set -euo pipefail
src=$(cd "$(dirname "$0")/.." && pwd)
root=${AQUAFEL_DOCKER_ROOT:-/var/lib/aquafel-docker}
run=${AQUAFEL_DOCKER_RUN:-/run/aquafel-docker}
cache=${AQUAFEL_CACHE:-/var/cache/aquafel}
pool=172.28.0.0/24
base=local/debian:bookworm
# The Debian 20.10 client: it talks to the 20.10 engine and still has the classic builder.
docker=${AQUAFEL_DOCKER_CLI:-/usr/bin/docker}
export DOCKER_HOST=unix://$run/docker.sock DOCKER_BUILDKIT=0
log() { echo "containers: $*" >&2; }

mirror() {  # the host's Debian mirror (deb822 or one-line sources), never anything else
  local m
  m=$(grep -h -E '^URIs:' /etc/apt/sources.list.d/*.sources 2>/dev/null | awk '{print $2}' | grep -E '/debian/?$' | head -1 || true)
  [ -n "$m" ] || m=$(grep -h -E '^deb ' /etc/apt/sources.list /etc/apt/sources.list.d/*.list 2>/dev/null |
                     awk '$3 == "bookworm" {print $2}' | head -1 || true)
  [ -n "$m" ] || { log "no Debian bookworm mirror in /etc/apt/sources.list*"; return 1; }
  echo "$m"
}

dockerd_start() {
  [ "$(id -u)" -eq 0 ] || { log "the private engine needs root"; return 1; }
  command -v dockerd >/dev/null || { log "dockerd missing (apt-get install docker.io)"; return 1; }
  mkdir -p "$root" "$run"
  if [ -f "$run/dockerd.started" ] && tr '\0' ' ' < "/proc/$(cat "$run/dockerd.started")/cmdline" 2>/dev/null |
       grep -q -- "dockerd --data-root $root "; then
    log "a private engine already runs (PID $(cat "$run/dockerd.started")): another run is using $root"
    return 1
  fi
  # The pool must not overlap a route the host already has (a stale aqf-ctr0 is ours).
  local clash
  clash=$(ip -4 route show | grep -v -e '^default' -e ' dev aqf-ctr' | awk '{print $1}' |
          python3 -c 'import ipaddress, sys
pool = ipaddress.ip_network(sys.argv[1])
print(" ".join(r for r in sys.stdin.read().split() if ipaddress.ip_network(r, strict=False).overlaps(pool)))' "$pool")
  [ -z "$clash" ] || { log "the address pool $pool overlaps the host's routes: $clash"; return 1; }
  fence_up
  # A proxy that refuses: an accidental pull fails at once instead of reaching a registry.
  HTTP_PROXY=http://127.0.0.1:9 HTTPS_PROXY=http://127.0.0.1:9 NO_PROXY= \
    setsid dockerd --data-root "$root" --exec-root "$run/exec" --pidfile "$run/dockerd.pid" \
      --host "$DOCKER_HOST" --containerd-namespace aquafel --containerd-plugins-namespace aquafel-plugins \
      --bridge none --iptables=false --ip-forward=false --ip-masq=false --ipv6=false \
      --default-address-pool "base=$pool,size=24" --storage-driver overlay2 --log-level warn \
      > "$run/dockerd.log" 2>&1 < /dev/null &
  echo $! > "$run/dockerd.started"
  for _ in $(seq 1 100); do
    "$docker" version >/dev/null 2>&1 && { echo "$DOCKER_HOST"; return 0; }
    kill -0 "$(cat "$run/dockerd.started")" 2>/dev/null || break
    sleep 0.2
  done
  log "the private engine did not come up; its log:"
  tail -20 "$run/dockerd.log" >&2
  dockerd_stop
  return 1
}

dockerd_stop() {
  local pid=""
  [ -f "$run/dockerd.started" ] && pid=$(cat "$run/dockerd.started")
  # Only the engine this script started: the recorded PID, still a dockerd on this data root.
  if [ -n "$pid" ] && ! tr '\0' ' ' < "/proc/$pid/cmdline" 2>/dev/null | grep -q -- "dockerd --data-root $root "; then
    pid=""
  fi
  if [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null; then
    kill -TERM "$pid"
    for _ in $(seq 1 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
    kill -0 "$pid" 2>/dev/null && { log "dockerd $pid ignored SIGTERM: SIGKILL"; kill -KILL "$pid"; }
  fi
  rm -f "$run/dockerd.started" "$run/dockerd.pid"
  nft delete table inet aquafel_ctr 2>/dev/null || true
  # The compose bridge, if a run was cut short before `down` (dockerd leaves user bridges).
  for br in $(ip -o link show type bridge 2>/dev/null | awk -F': ' '{print $2}' | grep -E '^aqf-ctr' || true); do
    ip link del "$br" && log "removed bridge $br"
  done
  umount "$run/exec"/*/netns/* 2>/dev/null || true
}

# Docker makes an internal network's isolation with iptables, which this engine does not touch,
# and still gives the containers a default route to the bridge's address: so the host drops,
# in a table of its own, everything that reaches it from the compose bridge (aqf-ctr0), and
# counts as leaked what was addressed to the host's MAC, i.e. unicast to the host or through it
# (with IP forwarding off nothing is routed on in any case); IPv4 multicast the host hears on
# the bridge is counted apart (none expected: the DDS profile has no multicast locators), the
# rest (broadcast, IPv6 link-local) dropped uncounted. Bridged traffic between containers is untouched.
fence_up() {
  nft delete table inet aquafel_ctr 2>/dev/null || true
  nft -f - <<NFT
table inet aquafel_ctr {
  counter leaked { }
  counter multicast { }
  chain input {
    type filter hook input priority -5; policy accept;
    iifname "aqf-ctr0" meta pkttype host counter name leaked drop
    iifname "aqf-ctr0" drop
  }
  chain seen {
    type filter hook prerouting priority -300; policy accept;
    iifname "aqf-ctr0" ip daddr 224.0.0.0/4 counter name multicast
  }
}
NFT
}

leaks() {  # packets the containers sent to the host or beyond since the fence went up, and IPv4
           # multicast packets the host heard on the bridge (the DDS profile sends none)
  local c
  for c in leaked multicast; do
    nft list counter inet aquafel_ctr "$c" | awk '/packets/ {for (i = 1; i < NF; i++) if ($i == "packets") print $(i + 1)}'
  done | paste -sd' '
}

base_image() {
  local pkgs key mirror_url tar
  mirror_url=$(mirror)
  pkgs=$(bash "$src/tools/setup.sh" --runtime-packages | tr ' ' '\n' | sort | tr '\n' ',' | sed 's/,$//')
  key=$(printf '%s\n%s\n' "$mirror_url" "$pkgs" | sha256sum | cut -c1-16)
  if [ "$("$docker" image inspect -f '{{index .Config.Labels "org.aquafel.base-key"}}' "$base" 2>/dev/null)" = "$key" ]; then
    log "base $base is current (key $key)"
    return 0
  fi
  mkdir -p "$cache"
  tar="$cache/debian-bookworm-$key.tar"
  if [ ! -s "$tar" ]; then
    command -v debootstrap >/dev/null || { log "debootstrap missing (apt-get install debootstrap)"; return 1; }
    local rootfs
    rootfs=$(mktemp -d "$cache/rootfs.XXXXXX")
    log "debootstrap minbase bookworm from $mirror_url with $pkgs"
    local t0=$SECONDS
    if ! debootstrap --variant=minbase --include="$pkgs" bookworm "$rootfs" "$mirror_url" > "$cache/debootstrap.log" 2>&1; then
      tail -20 "$cache/debootstrap.log" >&2
      rm -rf "$rootfs"
      return 1
    fi
    rm -rf "$rootfs"/var/cache/apt/archives/*.deb "$rootfs"/var/lib/apt/lists/*
    tar -C "$rootfs" -cf "$tar.part" . && mv "$tar.part" "$tar"
    rm -rf "$rootfs"
    log "debootstrap took $((SECONDS - t0)) s"
  fi
  "$docker" import -c "LABEL org.aquafel.base-key=$key" -c 'CMD ["/bin/bash"]' "$tar" "$base" >/dev/null
  log "imported $base (key $key)"
  rm -f $(ls "$cache"/debian-bookworm-*.tar 2>/dev/null | grep -v "$key") 2>/dev/null || true
}

project_image() {
  local build=${1:-$src/build} ctx hash
  [ -x "$build/server/aquafel-server" ] || { log "no binaries in $build (run tools/setup.sh)"; return 1; }
  ctx=$(mktemp -d)
  # shellcheck disable=SC2064
  trap "rm -rf '$ctx'" RETURN
  DESTDIR="$ctx" cmake --install "$build" --prefix /opt/aquafel >/dev/null
  install -m 0755 "$src/docker/entry.sh" "$ctx/opt/aquafel/bin/aquafel-entry"
  cp "$src/docker/Dockerfile" "$src/tools/setup.sh" "$ctx/"
  hash=$( (cd "$ctx" && find . -type f -print0 | sort -z | xargs -0 sha256sum;
           "$docker" image inspect -f '{{.Id}}' "$base") | sha256sum | cut -c1-12)
  local image=local/aquafel:$hash
  if "$docker" image inspect "$image" >/dev/null 2>&1; then
    log "image $image is current"
  else
    local t0=$SECONDS
    "$docker" build -q --network none --build-arg "BASE=$base" -t "$image" "$ctx" >/dev/null
    check_runtime_packages "$image" || { "$docker" rmi "$image" >/dev/null; return 1; }
    log "built $image in $((SECONDS - t0)) s"
  fi
  "$docker" tag "$image" local/aquafel:latest
  # Older project images go (the base stays): the data root holds one of each.
  for old in $("$docker" images --format '{{.Repository}}:{{.Tag}}' local/aquafel | grep -v -e ":$hash\$" -e ':latest$'); do
    "$docker" rmi "$old" >/dev/null 2>&1 || true
  done
  "$docker" image prune -f >/dev/null 2>&1 || true
  echo "$image"
}

check_runtime_packages() {  # every shared library of the binaries resolves inside the image
  local image=$1 missing
  missing=$("$docker" run --rm --pull never --network none --entrypoint /bin/sh "$image" -c \
            'for f in /opt/aquafel/bin/aquafel-*; do ldd "$f" 2>/dev/null; done | grep "not found" | sort -u' 2>&1) || true
  [ -z "$missing" ] && return 0
  log "$image lacks runtime libraries (add their packages to setup.sh runtime_packages):"
  echo "$missing" >&2
  return 1
}

case "${1:-}" in
  dockerd-start) dockerd_start ;;
  dockerd-stop) dockerd_stop ;;
  base) base_image ;;
  leaks) leaks ;;
  image) base_image && project_image "${2:-}" ;;
  *) sed -n '2,8p' "$0"; exit 2 ;;
esac
