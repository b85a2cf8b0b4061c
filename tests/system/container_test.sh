#!/usr/bin/env bash
# The fleet in real containers (issue 14): a private Docker engine (tools/containers.sh), the
# image built without a registry (cached), `docker-compose up` of docker/compose.yaml with 4
# nodes and 4 vehicles, one role per container over Fast DDS on the internal compose bridge.
#   mission: the default lock-step mission; its metrics must equal the in-process run's, every
#            container exits 0 and reports its eth0 bytes, nothing is sent out of the network;
#   kill:    `docker kill` of the vehicle-2 container at 40 % of the mission (progress.json): the
#            server must see it lost (lease, within 5 s of its last message) and finish the
#            mission with the rest, its map within the scripted fault's threshold.
# Everything is torn down at the end, also on failure: containers, network, volume, the engine
# and its bridge. Exit 77 (ctest: skipped) only when Docker cannot run here at all: not root,
# no dockerd / docker-compose / debootstrap, no overlay filesystem.
# Usage: container_test.sh BUILD_DIR SOURCE_DIR [mission|kill]      (KEEP=1 keeps the work dir)
set -euo pipefail
build=$(cd "${1:?usage: container_test.sh BUILD_DIR SOURCE_DIR [CASE]}" && pwd)
src=$(cd "${2:?}" && pwd)
case=${3:-mission}
skip() { echo "SKIP: $* (the container test needs Docker; nothing was run)"; exit 77; }
[ "$(id -u)" -eq 0 ] || skip "not root: a private dockerd needs root"
for t in dockerd docker-compose debootstrap; do
  command -v "$t" >/dev/null || skip "$t is not installed (tools/setup.sh installs docker.io, docker-compose, debootstrap)"
done
[ -x /usr/bin/docker ] || skip "/usr/bin/docker (docker.io's client) is missing"
grep -qw overlay /proc/filesystems || modprobe overlay 2>/dev/null || skip "the kernel has no overlay filesystem"

ctr="$src/tools/containers.sh"
docker=/usr/bin/docker
export DOCKER_HOST=unix://${AQUAFEL_DOCKER_RUN:-/run/aquafel-docker}/docker.sock
proj=aquafel-ci
scenario=scenarios/ypacarai-4asv-federated.yaml
[ "$case" = kill ] && scenario=scenarios/faults/lockstep-vehicle-lost.yaml
export AQUAFEL_SCENARIO=$scenario AQUAFEL_DOMAIN=$([ "$case" = kill ] && echo 158 || echo 157)
compose=(docker-compose -p "$proj" -f "$src/docker/compose.yaml")
work=$(mktemp -d)
# One engine on the data root at a time (two CI runs on one machine wait for each other).
exec 9> /run/lock/aquafel-containers.lock
flock -w 900 9 || { echo "FAIL: another container test held the engine for 15 min"; exit 1; }

engine=0
cleanup() {
  local rc=$?
  set +e
  if [ "$engine" = 1 ]; then
    timeout 60 "${compose[@]}" down -v --remove-orphans -t 5 > "$work/down.log" 2>&1
    left=$("$docker" ps -aq --filter "label=com.docker.compose.project=$proj"; "$docker" volume ls -q --filter "label=com.docker.compose.project=$proj"; "$docker" network ls -q --filter "label=com.docker.compose.project=$proj")
    [ -z "$left" ] || { echo "FAIL: compose left: $left"; rc=1; }
    bash "$ctr" dockerd-stop
  fi
  ip link show aqf-ctr0 >/dev/null 2>&1 && { echo "FAIL: the bridge aqf-ctr0 is still there"; rc=1; }
  nft list table inet aquafel_ctr >/dev/null 2>&1 && { echo "FAIL: the fence table is still there"; rc=1; }
  [ -n "${KEEP:-}" ] && echo "kept $work" || rm -rf "$work"
  exit $rc
}
trap cleanup EXIT
trap 'exit 143' TERM INT  # through cleanup
fail() { echo "FAIL ($case): $*"; tail -40 "$work/compose.log" 2>/dev/null; exit 1; }
now() { date +%s.%N; }
since() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.1f", b - a }'; }

t0=$(now)
# Holding the lock, an engine still recorded as running was left by a run that was killed
# before its cleanup (ctest's timeout): it serves nobody, so stop it (by its recorded PID).
bash "$ctr" dockerd-stop
bash "$ctr" dockerd-start > /dev/null || fail "the private dockerd did not start"
engine=1
t=$(now)
image=$(bash "$ctr" image "$build") || fail "the image did not build"
export AQUAFEL_IMAGE=$image
echo "image $image ready in $(since "$t") s"
results="${AQUAFEL_DOCKER_ROOT:-/var/lib/aquafel-docker}/volumes/${proj}_results/_data"

# DDS Security is on: a fresh fleet PKI for this run; each service mounts its own identity's
# export as its secret (docker/compose.yaml).
"$build/tools/aquafel-pki" init "$work/pki" --vehicles 4 --nodes 4 > "$work/pki.log" 2>&1 || fail "aquafel-pki init failed"
"$build/tools/aquafel-pki" export "$work/pki" all "$work/pki/export" >> "$work/pki.log" 2>&1 || fail "aquafel-pki export all failed"
export AQUAFEL_PKI_DIR=$work/pki

t=$(now)
if [ "$case" = mission ]; then
  timeout 300 "${compose[@]}" up --abort-on-container-exit \
    --exit-code-from server > "$work/compose.log" 2>&1 || fail "compose up exited with $?"
else
  timeout 60 "${compose[@]}" up -d > "$work/compose.log" 2>&1 ||
    fail "compose up -d exited with $?"
  # The victim is vehicle 2's container (service vehicle-2), as in the scenario's scripted fault
  # (`{at: 0.4, kill: vehicle/2}`, whose map threshold this case shares), killed at 40 % of the
  # mission (the leading vehicle's distance over the budget, the server's progress.json). The
  # lock-step mission takes about 2 s, so the poll uses shell builtins only: no process per
  # look on a loaded machine.
  victim=${proj}_vehicle-2_1
  # Each container holds its own identity only, and no CA key.
  for svc in server vehicle-1 node-3; do
    held=$("$docker" exec "${proj}_${svc}_1" sh -c 'ls /run/secrets/aquafel_pki/identities; ls /run/secrets/aquafel_pki/ca' 2>&1 | tr '\n' ' ') ||
      fail "cannot list the secret of $svc: $held"
    [ "$held" = "$svc identity_ca.pem permissions_ca.pem " ] || fail "$svc holds: $held"
  done
  echo "each container holds its own identity only (checked: server, vehicle-1, node-3)"
  exec {nap}<> <(:)
  p="$results/roles/server/progress.json" f="" reached=""
  for _ in $(seq 1 60000); do
    if [ -s "$p" ] && { read -r -d '' doc < "$p" || true; } && [[ $doc == *'"fraction": '* ]]; then
      f=${doc#*\"fraction\": }
      f=${f%%,*}
      [[ $f =~ ^(0\.[4-9]|[1-9]) && $f != *e-* ]] && reached=1 && break
    fi
    read -r -t 0.005 -u "$nap" || true
  done
  [ -n "$reached" ] || fail "the mission did not reach 40 % (last progress: ${f:-none})"
  killed_at=$(now)
  "$docker" kill "$victim" > /dev/null ||
    fail "docker kill $victim at mission fraction $f failed: the kill came after the vehicle had finished"
  echo "docker kill $victim (vehicle 2) at mission fraction $f"
  code=$(timeout 120 "$docker" wait ${proj}_server_1) || fail "the server did not finish within 120 s"
  "${compose[@]}" logs --no-color > "$work/compose.log" 2>&1 || true
  [ "$code" = 0 ] || fail "the server exited with $code"
fi
compose_s=$(since "$t")
echo "compose run ($case) took $compose_s s"
# The results volume, read through the engine (not the host path) so the check is what a user gets.
mkdir -p "$work/ctr"
"$docker" run --rm --pull never --network none -v "${proj}_results:/results:ro" "$image" \
  tar -C /results -c roles | tar -x -C "$work/ctr" || fail "cannot read the results volume"
read -r leaked multicast <<< "$(bash "$ctr" leaks)"
run="$build/tools/aquafel-run"
"$run" "$src/$scenario" --collect --no-figures --out "$work/ctr" > "$work/collect.log" 2>&1 ||
  { cat "$work/collect.log"; fail "aquafel-run --collect failed"; }
python3 - "$work/ctr/report.json" "$case" "$leaked" "${killed_at:-0}" "$multicast" <<'EOF' || fail "report check"
import json, sys
r = json.load(open(sys.argv[1])); case = sys.argv[2]; leaked = int(sys.argv[3]); killed_at = float(sys.argv[4])
multicast = int(sys.argv[5])
def on_failure(kind, value, tb):
    sys.__excepthook__(kind, value, tb)
    print("processes:", json.dumps(r["processes"]), "\nevents:", json.dumps(r.get("events")),
          "\ndelivery:", json.dumps(r.get("delivery")), "\nmetrics:", json.dumps(r.get("metrics")))
sys.excepthook = on_failure
procs = r["processes"]
bad = [p for p in procs if not p["killed"] and p["exit_code"] != 0]
killed = [p["tag"] for p in procs if p["killed"]]
assert len(procs) == 9, f"{len(procs)} role folders, expected 9"
assert not bad, f"containers that did not exit 0: {bad}"
ifs = r["traffic"]["interfaces"]
assert all(c["tx_bytes"] > 0 and c["rx_bytes"] > 0 for c in ifs.values()), ifs
assert leaked == 0, f"{leaked} packets sent out of the compose network"
assert multicast == 0, f"{multicast} IPv4 multicast packets on the compose bridge"
tx = sum(c["tx_bytes"] for c in ifs.values())
print(f"containers: {len(ifs)} report eth0 counters, {tx / 1e6:.2f} MB sent in all; server "
      f"{ifs['server']['tx_bytes'] / 1e6:.2f} MB tx / {ifs['server']['rx_bytes'] / 1e6:.2f} MB rx; 0 packets out, 0 multicast")
if case == "mission":
    assert not killed, killed
else:
    assert len(killed) == 1 and killed[0].startswith("vehicle-"), killed
    lost = [e for e in r["events"] if e["peer"].startswith("vehicle") and e["what"] == "lost"]
    assert len(lost) == 1 and lost[0]["peer"] == "vehicle/2", r["events"]
    e = lost[0]
    after = e["detected_s"] - killed_at
    print(f"kill: {killed[0]} killed; server saw {e['peer']} lost {after:.2f} s after the kill "
          f"(last heard {e['detected_s'] - e['last_heard_s']:.2f} s before); delivery {r['delivery']}; "
          f"MSE lake {r['metrics']['mse_lake']:.6f}")
    # The lease: silent for 4 s is lost, decided within 5 s of the last message. After the kill:
    # that plus however long before the kill the vehicle was last heard (a heartbeat is 0.5 s;
    # up to 1.4 s measured on a loaded 2-core machine), so a wider bound.
    assert e["detected_s"] - e["last_heard_s"] <= 5.0, e
    assert after <= 8.0, f"detected {after:.2f} s after the kill"
    # Every sample reaches its learner but, at most, the one the killed vehicle logged in its own
    # store in the instant before the kill and had not yet sent: it dies with the outbox.
    assert r["delivery"]["lost"] <= 1, r["delivery"]
    assert r["metrics"]["mse_lake"] <= 0.004, r["metrics"]
EOF
if [ "$case" = mission ]; then
  "$run" "$src/$scenario" --in-process --no-figures --out "$work/ip" > "$work/ip.log" 2>&1 || fail "in-process run"
  python3 - "$work/ctr/report.json" "$work/ip/report.json" <<'EOF' || fail "metrics differ from the in-process run"
import json, sys
c, p = (json.load(open(f)) for f in sys.argv[1:3])
for k in ("mse_lake", "peak_error", "mse_zones", "peak_error_per_zone", "mse_zones_per_zone"):
    assert c["metrics"][k] == p["metrics"][k], (k, c["metrics"][k], p["metrics"][k])
for k in ("samples", "fits"):
    assert c[k] == p[k], (k, c[k], p[k])
print(f"metrics equal to in-process: mse_lake {c['metrics']['mse_lake']}, samples {c['samples']}")
EOF
fi
echo "container test ($case) ok in $(since "$t0") s (image $image, compose $compose_s s)"
