# The deployment the paper implies: each zone node runs on one of its zone's boats (issue 10.3).
# With --isolate, node K starts with the plan in the network namespace of the first vehicle
# assigned to zone K; they talk off the radio, and only that host's link carries the node's
# traffic with the server and its zone's other vehicles. Lock-step: the same mission, bit for
# bit, as ypacarai-4asv-federated.yaml (node-per-zone) and the in-process run.
name: ypacarai-4asv-node-on-vehicle
map: maps/ypacarai.geojson
cell_size_m: 100
vehicles: 4
planner: aquafel_federated
profile: reference
distances_km: {exploration: 10, total: 20}
truth:
  generate: {seed: 1000001}
seed: 1
clock: {mode: lockstep}
dds: {domain: 41, transport: localhost}
sensor: {range: [0, 1]}       # the simulated sensor reads the truth, normalised to [0, 1]
topology: {placement: node-on-vehicle}
