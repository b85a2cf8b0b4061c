#!/usr/bin/env bash
# Onboard vehicle agent, each case a real-time mission of one server and one vehicle process on
# 127.0.0.1 with its own DDS domain, bounded by --timeout:
#   failsafe: the server withholds guidance for a while (fault injection); the vehicle must hold
#             position, sample into its local store, and recover when guidance returns;
#   replay:   the water sensor replays a recorded log by mission time;
#   gpsd:     the position comes from gpsd fed by gpsfake with a recorded NMEA track;
#   autoid:   four vehicles claim ids; sigterm: every role stops cleanly on SIGTERM;
#   server-gone: vehicles and nodes give up by themselves when their server is gone.
# Usage: onboard_test.sh BUILD_DIR SOURCE_DIR CASE
set -euo pipefail
build=${1:?}; src=${2:?}; case=${3:?}
export SKIP_DEFAULT_XML_FILE=1
work=$(mktemp -d)
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; [ -n "${KEEP:-}" ] || rm -rf "$work"; }
trap cleanup EXIT
scenario="$src/tests/system/data/onboard-1asv.yaml"
# DDS Security is on by default: one fleet PKI for every case (the roles read $AQUAFEL_PKI).
"$build/tools/aquafel-pki" init "$work/pki" --vehicles 4 > /dev/null
export AQUAFEL_PKI="$work/pki"
fail() { echo "FAIL ($case): $*"; echo "--- server log"; cat "$work/server.log" || true; echo "--- vehicle log"; cat "$work/vehicle.log" || true; exit 1; }

run_mission() {  # $1 = domain, $2 = server extra args, $3 = vehicle extra args
  "$build/server/aquafel-server" --scenario "$scenario" --domain "$1" --timeout 40 --out "$work/server" $2 \
    > "$work/server.log" 2>&1 & local s=$!
  "$build/vehicle/aquafel-vehicle" --scenario "$scenario" --domain "$1" --id 0 --timeout 40 --out "$work/vehicle" $3 \
    > "$work/vehicle.log" 2>&1 & local v=$!
  pids+=("$s" "$v")
  wait "$s" || fail "server exited with $?"
  wait "$v" || fail "vehicle exited with $?"
}

case "$case" in
  failsafe)
    run_mission 182 "--pause-guidance 5:3" "--hold-sample 20"   # after the (secured) start-up
    grep -q "failsafe: guidance" "$work/vehicle.log" || fail "the failsafe did not trip"
    grep -q "failsafe cleared" "$work/vehicle.log" || fail "the failsafe did not clear"
    held=$(grep -c ",held$" "$work/vehicle/samples.csv" || true)
    [ "$held" -ge 1 ] || fail "no sample taken while holding"
    # A holding vehicle does not flood the model: at most one sample per cell while holding.
    cells=$(awk -F, '$11=="held" { c[int($5)","int($6)]=1 } END { print length(c) }' "$work/vehicle/samples.csv")
    [ "$cells" -eq "$held" ] || fail "$held samples held in only $cells cells"
    # Holding means not moving: every held sample at the same cell as the one before it.
    awk -F, 'NR>1 { if ($11=="held" && prev!="" && $5","$6!=prev) bad=1; prev=$5","$6 } END { exit bad }' \
      "$work/vehicle/samples.csv" || fail "the vehicle moved while holding"
    grep -q "every vehicle reached its budget" "$work/server.log" || fail "the mission did not finish"
    ;;
  replay)
    log="$work/sensor.csv"
    { echo "time_s,value"; for t in $(seq 0 20 2000); do echo "$t,0.$((1000 + t))"; done; } > "$log"
    # An autopilot bridge stand-in on 127.0.0.1 collects the waypoint lines, on a port the system
    # picks: a fixed range collided with the DDS ports of tests running alongside (7400 + 250 x
    # domain: domains 82-85 are 27900-28900).
    python3 -c "
import os, socket, sys
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM); s.bind(('127.0.0.1', 0)); s.settimeout(30)
open('$work/wport.tmp', 'w').write(str(s.getsockname()[1])); os.rename('$work/wport.tmp', '$work/wport')
with open('$work/waypoints.txt', 'w') as out:
    try:
        while True: out.write(s.recv(512).decode()); out.flush()
    except socket.timeout: pass
" & pids+=("$!")
    for _ in $(seq 50); do [ -s "$work/wport" ] && break; sleep 0.1; done
    wport=$(cat "$work/wport") || fail "the bridge stand-in did not start"
    run_mission 183 "" "--sensor replay:$log --waypoints udp:127.0.0.1:$wport"
    grep -qE '^\$AQWPT,[0-9]+,-25\.[0-9]+,-57\.[0-9]+,' "$work/waypoints.txt" || fail "no waypoint lines reached the bridge"
    # Every sample's value is the log's latest record at or before the sample's mission time.
    python3 - "$log" "$work/vehicle/samples.csv" <<'PY' || fail "replayed values do not match the log"
import csv, sys
rows = [(float(t), float(v)) for t, v in list(csv.reader(open(sys.argv[1])))[1:]]
n = 0
for s in csv.DictReader(open(sys.argv[2])):
    t = float(s["mission_s"]); want = [v for (rt, v) in rows if rt <= t][-1]
    assert abs(float(s["value"]) - want) < 1e-9, (t, s["value"], want)
    n += 1
assert n >= 3, n
print("replayed", n, "samples")
PY
    ;;
  multireplay)
    # A multiparameter probe: pH and turbidity read by name from AML-style lines, other fields
    # and units ignored; each sample stores both values.
    scenario="$src/tests/system/data/onboard-1asv-multiparam.yaml"
    log="$src/vehicle/examples/aml-replay.csv"
    run_mission 188 "" "--sensor replay:$log"
    python3 - "$log" "$work/vehicle/samples.csv" <<'PY' || fail "replayed values do not match the log"
import csv, re, sys
rows = []
for line in open(sys.argv[1]):
    if not line[0].isdigit(): continue
    f = line.strip().split(",")
    named = dict(re.match(r"\s*(\w+)=([-0-9.]+)", x).groups() for x in f[1:])
    rows.append((float(f[0]), float(named["pH"]), float(named["Turb"])))
n = 0
for s in csv.DictReader(open(sys.argv[2])):
    t = float(s["mission_s"]); want = [r for r in rows if r[0] <= t][-1]
    assert abs(float(s["value"]) - want[1]) < 1e-9, (t, s["value"], want)
    assert abs(float(s["turbidity"]) - want[2]) < 1e-9, (t, s["turbidity"], want)
    n += 1
assert n >= 3, n
print("replayed", n, "two-parameter samples")
PY
    grep -q "every vehicle reached its budget" "$work/server.log" || fail "the mission did not finish"
    ;;
  gpsd)
    command -v gpsfake >/dev/null || { echo "SKIP: gpsfake not installed"; exit 0; }
    track="$work/track.nmea"
    # A straight track across the lake between two of the map's inlets, one fix per 50 m.
    python3 - "$src/scenarios/maps/ypacarai.geojson" "$track" <<'PY'
import json, sys
pts = {f["properties"]["name"]: f["geometry"]["coordinates"] for f in json.load(open(sys.argv[1]))["features"]
       if f["geometry"]["type"] == "Point"}
(lon0, lat0), (lon1, lat1) = pts["Aregua"], pts["San Bernardino"]
def cs(s):
    c = 0
    for ch in s: c ^= ord(ch)
    return "%02X" % c
def dm(v, lat):
    h = ("N" if v >= 0 else "S") if lat else ("E" if v >= 0 else "W")
    v = abs(v); d = int(v); m = (v - d) * 60
    return ("%02d%07.4f" if lat else "%03d%07.4f") % (d, m), h
with open(sys.argv[2], "w") as out:
    n = 120
    for i in range(n + 1):
        lon = lon0 + (lon1 - lon0) * i / n; lat = lat0 + (lat1 - lat0) * i / n
        la, lh = dm(lat, True); lo, oh = dm(lon, False)
        t = "12%02d%02d.00" % (i // 60, i % 60)
        rmc = "GPRMC,%s,A,%s,%s,%s,%s,3.9,90.0,121226,,," % (t, la, lh, lo, oh)
        gga = "GPGGA,%s,%s,%s,%s,%s,1,08,0.9,63.0,M,0.0,M,," % (t, la, lh, lo, oh)
        out.write("$%s*%s\r\n$%s*%s\r\n" % (rmc, cs(rmc), gga, cs(gga)))
PY
    # A port the system has free now (a fixed range collided with tests' DDS ports).
    port=$(python3 -c "import socket; s = socket.socket(); s.bind(('127.0.0.1', 0)); print(s.getsockname()[1])")
    gpsfake -q -P "$port" -c 0.1 "$track" > "$work/gpsfake.log" 2>&1 & pids+=("$!")
    sleep 1.5
    run_mission 184 "" "--position gpsd:127.0.0.1:$port"
    grep -q "position from gpsd" "$work/vehicle.log" || fail "gpsd not used"
    # The vehicle's samples lie on the GPS track (within 150 m), not on its simulated course.
    python3 - "$track" "$work/vehicle/samples.csv" <<'PY' || fail "positions do not follow the GPS track"
import csv, math, sys
def deg(v, h):
    d = int(float(v) / 100); m = float(v) - 100 * d
    return (d + m / 60) * (-1 if h in "SW" else 1)
fixes = []
for line in open(sys.argv[1]):
    f = line.split(",")
    if f[0] == "$GPRMC": fixes.append((deg(f[3], f[4]), deg(f[5], f[6])))
(a_lat, a_lon), (b_lat, b_lon) = fixes[0], fixes[-1]
k = 111195.0; c = math.cos(math.radians(a_lat))
ax, ay, bx, by = a_lon * k * c, a_lat * k, b_lon * k * c, b_lat * k
n = 0
for s in csv.DictReader(open(sys.argv[2])):
    if n == 0: n += 1; continue  # the first sample is taken at the start, before the first fix
    px, py = float(s["lon"]) * k * c, float(s["lat"]) * k
    t = max(0, min(1, ((px - ax) * (bx - ax) + (py - ay) * (by - ay)) / ((bx - ax) ** 2 + (by - ay) ** 2)))
    d = math.hypot(px - (ax + t * (bx - ax)), py - (ay + t * (by - ay)))
    assert d < 150, (s, d)
    n += 1
assert n >= 3, n
print("samples on the track:", n - 1)
PY
    ;;
  autoid)
    # Four vehicles without ids join a lock-step mission, each with the PKI a field team exports
    # for one boat (aquafel-pki export): with DDS Security the id is the identity's (unsecured
    # scenarios claim one from the server); each of 0..3 once, and the mission finishes.
    scen="$src/scenarios/ypacarai-4asv-centralized.yaml"
    "$build/server/aquafel-server" --scenario "$scen" --domain 185 --timeout 40 > "$work/server.log" 2>&1 & s=$!
    pids+=("$s")
    for k in 0 1 2 3; do
      "$build/tools/aquafel-pki" export "$work/pki" "vehicle/$k" "$work/boat$k" > /dev/null
      "$build/vehicle/aquafel-vehicle" --scenario "$scen" --domain 185 --id auto --pki "$work/boat$k" --timeout 40 \
        > "$work/vehicle$k.log" 2>&1 &
      pids+=("$!")
    done
    wait "$s" || fail "server exited with $?"
    ids=$(grep -ho "as vehicle [0-9]" "$work"/vehicle*.log | sort | uniq | wc -l)
    [ "$ids" -eq 4 ] || fail "ids handed out: $(grep -h 'as vehicle' "$work"/vehicle*.log)"
    grep -q "mission finished" "$work/server.log" || fail "the mission did not finish"
    ;;
  sigterm)
    # systemctl stop: SIGTERM makes every role stop cleanly, write its counters and exit 0.
    scen="$src/scenarios/ypacarai-4asv-realtime.yaml"
    "$build/server/aquafel-server" --scenario "$scen" --domain 186 --timeout 40 --out "$work/server" \
      > "$work/server.log" 2>&1 & s=$!
    "$build/node/aquafel-node" --scenario "$scen" --domain 186 --id 0 --timeout 40 --out "$work/node" \
      > "$work/node.log" 2>&1 & n=$!
    "$build/vehicle/aquafel-vehicle" --scenario "$scen" --domain 186 --id 0 --timeout 40 --out "$work/vehicle" \
      > "$work/vehicle.log" 2>&1 & v=$!
    pids+=("$s" "$n" "$v")
    sleep 3
    kill -TERM "$v" "$n" "$s"
    for p in "$v" "$n" "$s"; do
      for i in $(seq 1 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
      kill -0 "$p" 2>/dev/null && fail "process $p still running 5 s after SIGTERM"
      wait "$p" || fail "process $p exited with $? after SIGTERM"
    done
    for r in server node vehicle; do [ -s "$work/$r/traffic.json" ] || fail "$r wrote no traffic.json"; done
    ;;
  server-gone)
    # Lifetimes: with the server gone for good, a vehicle and a node give up by themselves
    # within their timeout (here 6 s) instead of running forever.
    scen="$src/scenarios/ypacarai-4asv-federated.yaml"
    "$build/server/aquafel-server" --scenario "$scen" --domain 187 --timeout 6 > "$work/server.log" 2>&1 & s=$!
    "$build/node/aquafel-node" --scenario "$scen" --domain 187 --id 0 --timeout 6 > "$work/node.log" 2>&1 & n=$!
    "$build/vehicle/aquafel-vehicle" --scenario "$scen" --domain 187 --id 0 --timeout 6 > "$work/vehicle.log" 2>&1 & v=$!
    pids+=("$s" "$n" "$v")
    sleep 1
    kill -KILL "$s"
    for p in "$v" "$n"; do
      for i in $(seq 1 120); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
      kill -0 "$p" 2>/dev/null && fail "process $p still running 12 s after its server died"
    done
    grep -q "server has been silent" "$work/vehicle.log" || fail "the vehicle did not say why it stopped"
    ;;
  *) echo "unknown case $case"; exit 2 ;;
esac
echo "ok: $case"
