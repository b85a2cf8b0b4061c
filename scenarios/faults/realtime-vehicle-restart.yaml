# Issue 8 B.3: a vehicle is SIGKILLed in real time (400x) and restarted 2 s later with a new boot id: it rejoins with its odometry, zone and guidance.
name: realtime-vehicle-restart
map: ../maps/ypacarai.geojson
cell_size_m: 100
vehicles: 4
planner: aquafel_federated
profile: reference
distances_km: {exploration: 10, total: 20}
truth:
  generate: {seed: 1000001}
seed: 1
clock: {mode: realtime, time_scale: 400, speed_mps: 2.0, guidance_timeout_s: 120}
dds: {domain: 71, transport: localhost}
faults:
  - {at: 0.4, kill: vehicle/1, restart_after_s: 2}
