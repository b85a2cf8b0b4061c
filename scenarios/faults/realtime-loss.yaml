# Issue 8 B.6: 20 % random loss on every link for the whole run (real time at 400x; needs --isolate).
name: realtime-loss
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
dds: {domain: 66, transport: localhost}
# Zone nodes start with the mission, not with the plan (the real-time default): at 20 % loss a
# node's secured join took 3-20 s of wall time after the switch (four runs, 2026-12-25), which at
# 400x is 1200-8000 s of mission, up to the whole 10 km exploitation, and the server's stand-in
# guidance does not learn (its zone target stays the exploration model's). Lake MSE with the
# nodes at the plan 0.0028-0.0076 in 5 runs (one true peak's zone error 0.17-0.40: the later its
# node's guidance reached its vehicle, the worse), at the start 0.00053-0.00057, clean
# 0.00049-0.00052. This scenario checks loss, not join latency.
topology: {nodes: at-start}
sensor: {range: [0, 1]}       # the simulated sensor reads the truth, normalised to [0, 1]
faults:
  - {loss: 0.2}
