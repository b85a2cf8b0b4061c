# AquaFeL-PSO with federated learning, 2 ASVs, on the project's own Ypacarai outline;
# 10 km exploration + 10 km exploitation per vehicle; lock-step clock.
name: ypacarai-2asv-federated
map: maps/ypacarai.geojson
cell_size_m: 100
vehicles: 2
planner: aquafel_federated
profile: reference
distances_km: {exploration: 10, total: 20}
truth:
  generate: {seed: 1000001}
seed: 1
clock: {mode: lockstep}
dds: {domain: 22, transport: localhost}
sensor: {range: [0, 1]}       # the simulated sensor reads the truth, normalised to [0, 1]
