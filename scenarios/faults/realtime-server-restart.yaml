# Issue 8 B.5: the server is SIGKILLed in real time (400x) during the exploitation and restarted 3 s later: it resumes from its journal while the vehicles and nodes hold and buffer.
name: realtime-server-restart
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
dds: {domain: 72, transport: localhost}
faults:
  - {at: 0.65, kill: server, restart_after_s: 3}
