# Issue 8 B.4: a zone node is SIGKILLed and restarted: it rebuilds from its journal (lock-step).
name: lockstep-node-restart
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
dds: {domain: 63, transport: localhost}
sensor: {range: [0, 1]}       # the simulated sensor reads the truth, normalised to [0, 1]
faults:
  - {at: 0.6, kill: node/1, restart_after_s: 2}
