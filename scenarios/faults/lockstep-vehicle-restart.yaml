# Issue 8 B.3: a vehicle is SIGKILLed and restarted 2 s later with the same command line (lock-step).
name: lockstep-vehicle-restart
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
dds: {domain: 61, transport: localhost}
sensor: {range: [0, 1]}       # the simulated sensor reads the truth, normalised to [0, 1]
faults:
  - {at: 0.4, kill: vehicle/1, restart_after_s: 2}
