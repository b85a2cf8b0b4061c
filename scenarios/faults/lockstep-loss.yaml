# Issue 8 B.6: 20 % random loss on every link for the whole run (lock-step; needs --isolate).
name: lockstep-loss
map: ../maps/ypacarai.geojson
cell_size_m: 100
vehicles: 4
planner: aquafel_federated
profile: reference
distances_km: {exploration: 10, total: 20}
truth:
  generate: {seed: 1000001}
seed: 1
clock: {mode: lockstep}
dds: {domain: 65, transport: localhost, heartbeat_ms: 10}   # a lossy link: repair at about its round trip
sensor: {range: [0, 1]}       # the simulated sensor reads the truth, normalised to [0, 1]
faults:
  - {loss: 0.2}
