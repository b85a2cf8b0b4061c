# Moving pollution (issue 12): the default federated mission on a truth whose peaks drift at
# 0.1 m/s towards the north-east (a wind-driven surface current), boats at 2 m/s, profile improved.
# The learners estimate the drift (model.drift: estimate; frozen-field advection, ML-II over a
# speed x heading grid, docs/architecture.md) and learn each sample where the current has carried
# it; the map is scored against the field at the mission's end. report.json has `drift`: the
# true and estimated current, lake-wide and per zone, with their errors in m/s.
#   aquafel-run scenarios/ypacarai-4asv-drift.yaml --out DIR       (drop model.drift for the static twin)
name: ypacarai-4asv-drift
map: maps/ypacarai.geojson
cell_size_m: 100
vehicles: 4
planner: aquafel_federated
profile: improved
distances_km: {exploration: 10, total: 20}
truth:
  generate: {seed: 1000001, drift: {speed_mps: 0.1, heading_deg: 45}}
seed: 1
clock: {mode: lockstep, speed_mps: 2}
dds: {domain: 42, transport: localhost}
sensor: {range: [0, 1]}
model: {drift: estimate}
