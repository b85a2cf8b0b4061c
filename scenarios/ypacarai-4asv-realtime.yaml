# Real-time mode: every vehicle moves at 2 m/s on the wall clock (scaled 400x, so the 20 km
# mission takes about 25 s), samples by its own rule and plans with the latest guidance it has.
name: ypacarai-4asv-realtime
map: maps/ypacarai.geojson
cell_size_m: 100
vehicles: 4
planner: aquafel_federated
profile: reference
distances_km: {exploration: 10, total: 20}
truth:
  generate: {seed: 1000001}
seed: 1
clock: {mode: realtime, time_scale: 400, speed_mps: 2.0, guidance_timeout_s: 120}
dds: {domain: 40, transport: localhost}
sensor: {range: [0, 1]}       # the simulated sensor reads the truth, normalised to [0, 1]
