# One vehicle in real time with a multiparameter probe (Onboard.multireplay): the onboard-1asv
# mission measuring pH and turbidity, read by name from AML-style replay lines
# (vehicle/examples/aml-replay.csv).
name: onboard-1asv-multiparam
map: ../../../scenarios/maps/ypacarai.geojson
cell_size_m: 100
vehicles: 1
planner: egpso_explore
profile: reference
distances_km: {total: 1.5}
parameters:
  - {name: ph, field: pH, range: [6, 9], truth: {generate: {seed: 1000001}}}
  - {name: turbidity, field: Turb, range: [0, 10], truth: {generate: {seed: 2000003}}}
seed: 1
clock: {mode: realtime, time_scale: 100, speed_mps: 2.0, guidance_timeout_s: 20}
dds: {domain: 188, transport: localhost}
