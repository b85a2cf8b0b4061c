# The real-speed mission (ypacarai-8asv-realspeed.yaml) set up for 64 kbit/s radio links
# (docs/benchmarks.md, "64 kbit/s vehicle links"): each participant paces what it sends to each
# host to 30 kbit/s (a boat's link carries at most two such streams each way: the server's and
# its zone node's), handshakes go only to the hosts they are for, reliable writers heartbeat
# once a second, a zone node has 150 s after the plan to join over the radio, the server
# repeats its SHUTDOWN for up to 60 s, and a vehicle resends a sample its zone node has not
# acknowledged after 1, 2, 4, ... s, up to once a minute (a node that joins late gets every
# resend at once from the DDS history).
#   sudo aquafel-run scenarios/ypacarai-8asv-radio.yaml --isolate --fault '{rate_kbps: 64}' --out DIR --timeout 1000
name: ypacarai-8asv-radio
map: maps/ypacarai.geojson
cell_size_m: 100
vehicles: 8
planner: aquafel_federated
profile: reference
distances_km: {exploration: 0.3, total: 0.6}
truth:
  generate: {seed: 1000001}
seed: 1
clock: {mode: realtime, time_scale: 1, speed_mps: 2.0, guidance_timeout_s: 120}
dds: {domain: 47, transport: localhost, announcement_s: 120, pace_kbps: 30, heartbeat_ms: 1000}
protocol: {heartbeat_s: 15, lease_s: 45, join_lease_s: 150, bye_s: 60, resend_max_s: 60}
sensor: {range: [0, 1]}       # the simulated sensor reads the truth, normalised to [0, 1]
