# Real speed: 8 ASVs at 2 m/s on the wall clock (time scale 1), 0.3 km exploration + 0.3 km
# exploitation each: about 5 minutes. Liveliness comes from heartbeats, not from moving: a PSO
# step of a few 100 m cells takes minutes at this speed.
name: ypacarai-8asv-realspeed
map: maps/ypacarai.geojson
cell_size_m: 100
vehicles: 8
planner: aquafel_federated
profile: reference
distances_km: {exploration: 0.3, total: 0.6}
truth:
  generate: {seed: 1000001}
seed: 1
clock: {mode: realtime, time_scale: 1, speed_mps: 2.0, guidance_timeout_s: 120}
# Radio budget (docs/benchmarks.md, "Wire economy"): participants announce every 120 s after
# their start-up burst, roles send a heartbeat every 15 s, and a peer silent for 45 s is lost
# (at 2 m/s: 90 m travelled).
dds: {domain: 44, transport: localhost, announcement_s: 120}
protocol: {heartbeat_s: 15, lease_s: 45}
sensor: {range: [0, 1]}       # the simulated sensor reads the truth, normalised to [0, 1]
