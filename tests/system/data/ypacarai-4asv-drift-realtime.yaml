# Moving pollution in real time (system test): scenarios/ypacarai-4asv-realtime.yaml with the
# drifting truth of scenarios/ypacarai-4asv-drift.yaml (0.1 m/s to the north-east) and the
# drift-aware learners; the mission clock is the wall clock here (x 400). Measured: lake MSE
# 0.0008-0.0014 against 0.0424 for its static twin (docs/benchmarks.md).
name: ypacarai-4asv-drift-realtime
map: ../../../scenarios/maps/ypacarai.geojson
cell_size_m: 100
vehicles: 4
planner: aquafel_federated
profile: improved
distances_km: {exploration: 10, total: 20}
truth:
  generate: {seed: 1000001, drift: {speed_mps: 0.1, heading_deg: 45}}
seed: 1
clock: {mode: realtime, time_scale: 400, speed_mps: 2.0, guidance_timeout_s: 120}
dds: {domain: 176, transport: localhost}
sensor: {range: [0, 1]}       # the simulated sensor reads the truth, normalised to [0, 1]
model: {drift: estimate}
