# Issue 8 B.7: one vehicle is cut off for 30 s (real time at 50x, 3 + 3 km; needs --isolate).
name: realtime-partition-vehicle
map: ../maps/ypacarai.geojson
cell_size_m: 100
vehicles: 4
planner: aquafel_federated
profile: reference
distances_km: {exploration: 3, total: 6}
truth:
  generate: {seed: 1000001}
seed: 1
clock: {mode: realtime, time_scale: 50, speed_mps: 2.0, guidance_timeout_s: 60}
dds: {domain: 69, transport: localhost}
sensor: {range: [0, 1]}       # the simulated sensor reads the truth, normalised to [0, 1]
faults:
  - {at: 0.3, partition: vehicle/1, for_s: 30}
