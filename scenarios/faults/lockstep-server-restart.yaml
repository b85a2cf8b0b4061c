# Issue 8 B.5: the server is SIGKILLed and restarted 3 s later: it resumes from its journal (lock-step).
name: lockstep-server-restart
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
dds: {domain: 64, transport: localhost}
sensor: {range: [0, 1]}       # the simulated sensor reads the truth, normalised to [0, 1]
faults:
  - {at: 0.5, kill: server, restart_after_s: 3}
